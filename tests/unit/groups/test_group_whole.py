"""G6a: a component that keeps every piece, which the other unit never reaches, is left
whole (unsplit).

A two-sided beam along the north wall of room a reaches, as every group is bounded in the
whole scene box (G1), through room b next door. Room b keeps all its pieces and the beam
never arrives at its walls, so b is left exactly as it was: six rectangles, not faces
chopped along the beam's planes and patched with collinear vertices (which the group
assembly could not merge away). Room a, where the beam is, is trimmed as before.
"""

import math

from FacetonWorkbench.bounding import Group, bound
from FacetonWorkbench.bounding.presets import dual
from FacetonWorkbench.bounding.transform import Pose

from group_checks import check_group_mesh
from scenes import box


def _scene():
    a = box("a", (0, 0, 0), (4000, 5000, 3000))
    b = box("b", (5000, 0, 0), (9000, 5000, 3000))  # east of a, in line with the beam
    beam = dual("beam", Pose.at((2000, 4750, 2750)), scale=250)
    return Group("house", tuple(a) + tuple(b) + (beam,))


def test_room_far_from_the_beam_is_left_whole():
    tree = _scene()
    m = bound(tree)
    check_group_mesh(m, tree.facetons(), points=False)
    b_faces = [f for f, o in zip(m.faces, m.owners) if o[:2] in ("bx", "by", "bz")]
    assert len(b_faces) == 6 and all(len(f) == 4 for f in b_faces)
    # both rooms closed: a less the beam's 250 x 250 section along its 4 m, b whole
    vols = sorted(round(s.volume) for s in m.shells if s.closed)
    assert len(vols) == 2 == len(m.shells)
    assert math.isclose(vols[0], 4000 * 5000 * 3000 - 250 * 250 * 4000, rel_tol=1e-9)
    assert math.isclose(vols[1], 4000 * 5000 * 3000, rel_tol=1e-9)


def test_the_beams_room_is_trimmed():
    m = bound(_scene())
    owners = set(m.owners)
    assert {"beam.0", "beam.1"} <= owners
    # the beam ends on a's east and west walls: 4 m long, nothing of it in b
    for f, o in zip(m.faces, m.owners):
        if o.startswith("beam"):
            xs = [m.vertices[i][0] for i in f]
            assert math.isclose(min(xs), 0.0, abs_tol=1e-6) and math.isclose(max(xs), 4000.0, abs_tol=1e-6)
