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
