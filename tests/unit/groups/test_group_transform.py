"""Poses: rotations from axis/angle, quaternions (FreeCAD's x, y, z, w), scene-file form."""

import numpy as np
import pytest

from FacetonWorkbench.bounding.transform import (Pose, pose_from_dict, pose_to_dict,
                                                 rotation_axis_angle, rotation_quaternion)


def test_axis_angle_is_right_handed():
    R = rotation_axis_angle((0, 0, 1), 90)
    assert np.allclose(R @ (1, 0, 0), (0, 1, 0))
    assert np.allclose(rotation_axis_angle((0, 0, 2), 90), R)  # axis length does not matter


@pytest.mark.parametrize("axis, angle", [((1, 2, 3), 37), ((0, 1, 0), -90), ((1, 0, 1), 180),
                                         ((0, 0, 1), 180), ((1, 0, 0), 179.9999), ((3, -1, 2), 0)])
def test_quaternion_round_trip(axis, angle):
    p = Pose((1, -2, 3), rotation_axis_angle(axis, angle))
    q = pose_from_dict(pose_to_dict(p))
    assert np.allclose(q.rotation, p.rotation, atol=1e-12) and np.allclose(q.position, p.position)
    x, y, z, w = pose_to_dict(p)["rotation"]["quaternion"]
    assert np.allclose(rotation_quaternion((x, y, z, w)), p.rotation, atol=1e-12)


def test_compose_inverse_about():
    a = Pose((1, 2, 3), rotation_axis_angle((1, 1, 0), 30))
    b = Pose((-4, 0, 5), rotation_axis_angle((0, 0, 1), 70))
    x = np.array([0.3, -7.0, 2.0])
    assert np.allclose(a.compose(b).point(x), a.point(b.point(x)))
    assert np.allclose(a.inverse().point(a.point(x)), x)
    c = np.array([10.0, 0.0, 0.0])
    turn = Pose((0, 0, 0), rotation_axis_angle((0, 0, 1), 90)).about(c)
    assert np.allclose(turn.point(c), c)  # the centre stays


@pytest.mark.parametrize("data, message", [
    ([1, 2, 3], "must be an object"),
    ({"rotation": {"axis": [0, 0, 1], "angle": 1}}, "position: is missing"),
    ({"position": [0, 0, "x"]}, "position: must be a list of 3 numbers"),
    ({"position": [0, 0, 0], "rotation": {"axis": [0, 0, 1]}}, "exactly 'axis' and 'angle'"),
    ({"position": [0, 0, 0], "rotation": {"quaternion": [0, 0, 0, 0]}}, "non-zero"),
    ({"position": [0, 0, 0], "rotation": {"axis": [0, 0, 1], "angle": True}}, "angle must be a number"),
    ({"position": [0, 0, 0], "scale": 2}, "pose.scale: unknown field"),
])
def test_bad_poses(data, message):
    with pytest.raises(ValueError, match=message):
        pose_from_dict(data)
