"""Quaternion algebra and frame changes, checked against their definitions."""

import math

from hypothesis import given, settings, strategies as st

from FacetonWorkbench.devices.pose import (Pose, button_events, ned_to_zup_position,
                                           ned_to_zup_rotation, qconj, qmul, qnormalize,
                                           qslerp, quat_from_axis_angle, quat_from_euler_zyx,
                                           quat_from_matrix, quat_to_matrix, rotate)
from device_helpers import approx_tuple, same_rotation

finite = st.floats(-1.0, 1.0, allow_nan=False)
quats = st.tuples(finite, finite, finite, finite).filter(
    lambda q: sum(c * c for c in q) > 1e-3).map(qnormalize)
vecs = st.tuples(*(st.floats(-1e4, 1e4, allow_nan=False),) * 3)


def matvec(m, v):
    return tuple(sum(m[i][k] * v[k] for k in range(3)) for i in range(3))


@settings(max_examples=200, deadline=None)
@given(quats, vecs)
def test_rotate_agrees_with_matrix_and_sandwich(q, v):
    r = rotate(q, v)
    assert approx_tuple(r, matvec(quat_to_matrix(q), v), 1e-6 * (1 + max(map(abs, v))))
    s = qmul(qmul(q, (0.0,) + v), qconj(q))
    assert approx_tuple(r, s[1:], 1e-6 * (1 + max(map(abs, v))))


@settings(max_examples=200, deadline=None)
@given(quats)
def test_matrix_round_trip(q):
    assert same_rotation(quat_from_matrix(quat_to_matrix(q)), q, 1e-9)


def test_axis_angle_right_handed():
    q = quat_from_axis_angle((0, 0, 1), math.pi / 2)
    assert approx_tuple(rotate(q, (1, 0, 0)), (0, 1, 0))


def test_euler_zyx_is_yaw_then_pitch_then_roll():
    y, p, r = 0.3, -0.4, 1.1
    q = quat_from_euler_zyx(y, p, r)
    expect = qmul(qmul(quat_from_axis_angle((0, 0, 1), y), quat_from_axis_angle((0, 1, 0), p)),
                  quat_from_axis_angle((1, 0, 0), r))
    assert same_rotation(q, expect)


@settings(max_examples=100, deadline=None)
@given(quats, vecs)
def test_ned_to_zup_is_a_consistent_change_of_frame(q, v):
    # rotating in NED then converting == converting then rotating with the converted quat
    a = ned_to_zup_position(rotate(q, v))
    b = rotate(ned_to_zup_rotation(q), ned_to_zup_position(v))
    assert approx_tuple(a, b, 1e-6 * (1 + max(map(abs, v))))


def test_ned_yaw_turns_clockwise_seen_from_above():
    # NED yaw +90 deg turns the nose from north (x) to east (NED +y) = FreeCAD -Y
    q = ned_to_zup_rotation(quat_from_euler_zyx(math.pi / 2, 0, 0))
    assert approx_tuple(rotate(q, (1, 0, 0)), (0, -1, 0))


def test_slerp_short_way_and_unit():
    a = quat_from_axis_angle((0, 0, 1), 0.0)
    b = tuple(-c for c in quat_from_axis_angle((0, 0, 1), 0.2))   # same rotation as +0.2, flipped
    m = qslerp(a, b, 0.5)
    assert same_rotation(m, quat_from_axis_angle((0, 0, 1), 0.1))
    assert abs(sum(c * c for c in m) - 1) < 1e-12


def test_normalize_rejects_zero_with_location():
    try:
        qnormalize((0, 0, 0, 0), "line 3")
    except ValueError as e:
        assert "line 3" in str(e)
    else:
        raise AssertionError("zero quaternion accepted")


def test_button_events_from_masks():
    evs = button_events(0b0101, 0b0110, 1.0, "s")
    assert [(e.button, e.pressed) for e in evs] == [(0, False), (1, True)]
    assert button_events(3, 3, 0.0) == []


def test_pose_matrix_and_normal():
    q = quat_from_axis_angle((1, 0, 0), math.pi / 2)
    p = Pose((1, 2, 3), q)
    m = p.matrix()
    assert approx_tuple([m[i][3] for i in range(3)], (1, 2, 3))
    assert approx_tuple(p.normal(), (0, -1, 0))
