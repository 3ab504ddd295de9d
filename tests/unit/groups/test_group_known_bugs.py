"""Known bugs, kept as strict xfail tests until they are fixed (then drop the mark).

Found by the fuzz suite (hypothesis) and older than the speed work on groups.py (the code
before it gives the same face); see docs/groups.md, "Not done".
"""

import pytest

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


@pytest.mark.xfail(strict=True, raises=AssertionError, reason="non-convex face of g1.0.f0 (nearly horizontal tilted plane)")
def test_nearly_horizontal_tilt_gives_convex_faces():
    root = tree()
    check_group_mesh(bound(root, ground=0.0), root.facetons(), points=False)
