"""Regression tests for bugs found by the fuzz suite (hypothesis), once strict xfails.

Nearly horizontal tilt (fixed): faceton ``g1.0.f0`` is tilted 2.4e-7 rad from -z and cut
by ``gf2`` (z = 1000). Splitting classifies vertices by their distance to the cutting
*plane* (``eps``); for planes this close to parallel, vertices within ``eps`` of the
plane (and vertices off their own plane by up to ``merge``, which the assembly allows) lie
up to ``merge / sin(angle)``, here about 200 mm, away from the cut *line* in the face, so
a piece's edges labelled with one cut were not collinear. ``_insert_breaks`` put a vertex
made on one of those edges into another edge with the same label by its position along
the line alone, and made a non-convex piece. A break vertex is now inserted only into an
edge it lies on (within ``merge`` of the edge's line).

Folded union (fixed): two coplanar faces of ``g0.f1`` (a tilted plane) were merged into a
face with a notch spread over edges of about 0.01 mm between near-coincident vertices:
each corner turned by next to nothing, so the corner test passed. A later cut (the plane
y = 0) crossed the folded face four times and the root's mesh had a face with a vertex
twice. A union is now also refused when a vertex lies outside an edge's line by more than
``merge``, and a T-junction vertex goes into one edge of a face only.
"""

from FacetonWorkbench.bounding import Faceton, Group, bound
from FacetonWorkbench.bounding.presets import make_preset
from FacetonWorkbench.bounding.transform import Pose, rotation_axis_angle
from group_checks import check_group_mesh


def tree():
    dual0 = make_preset("dual", "g1.0.0.p", Pose((0.0, 0.0, 0.0), rotation_axis_angle((0, 0, 1), 30)),
                        scale=300.0)
    dual1 = make_preset("dual", "g1.0.p", Pose((0.0, 0.0, 0.0), rotation_axis_angle((0, 0, 1), 15)),
                        scale=300.0)
    pillar = make_preset("quad_pillar", "g0.p", Pose.at((0.0, 0.0, 0.0)), scale=300.0)
    g100 = Group("g1.0.0", (Faceton("g1.0.0.f0", (0.0, 0.0, 1000.0), (0.0, 0.0, 1.0)), dual0), "g1.0.0.f0")
    g10 = Group("g1.0", (Faceton("g1.0.f0", (0.0, 0.0, 1000.0), (0.0, 2.3841857556272004e-07, -0.9999999999999716)),
                         g100, dual1), "g1.0.f0")
    g1 = Group("g1", (Faceton("g1.f0", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), g10), "g1.f0")
    g0 = Group("g0", (Faceton("g0.f0", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), pillar), "g0.f0")
    return Group("root", (Faceton("gf0", (0.0, 0.0, 0.0), (-1.0, 0.0, 0.0)),
                          Faceton("gf1", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
                          Faceton("gf2", (0.0, 0.0, 1000.0), (0.0, 0.0, 1.0)), g0, g1))


def test_nearly_horizontal_tilt_gives_convex_faces():
    root = tree()
    check_group_mesh(bound(root, ground=0.0), root.facetons(), points=False)


def folded_tree():
    dual = make_preset("dual", "g0.0.0.p", Pose.at((0.0, 2000.0, 0.0)), scale=300.0)
    corner = make_preset("triple_corner", "g0.p", Pose((1000.0, 1500.0, 0.0), rotation_axis_angle((0, 0, 1), 45)),
                         scale=300.0)
    g000 = Group("g0.0.0", (Faceton("g0.0.0.f0", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
                            Faceton("g0.0.0.f1", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)), dual), "g0.0.0.f0")
    g00 = Group("g0.0", (Faceton("g0.0.f0", (3000.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
                         Faceton("g0.0.f1", (-3000.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
                         Faceton("g0.0.f2", (0.0, 0.0, 3000.0), (0.0, 0.0, 1.0)), g000), "g0.0.f0")
    g0 = Group("g0", (Faceton("g0.f0", (0.0, -2000.0, 0.0), (0.0, 0.0, 1.0)),
                      Faceton("g0.f1", (0.0, 1500.0, 2500.0), (0.3333348146216034, 0.6666696292432068, 0.6666629634274777)),
                      g00, corner), "g0.f0")
    return Group("root", (Faceton("gf0", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
                          Faceton("gf1", (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)), g0))


def test_no_folded_face_from_a_union_of_near_coincident_corners():
    root = folded_tree()
    check_group_mesh(bound(root, ground=0.0), root.facetons(), points=False)
