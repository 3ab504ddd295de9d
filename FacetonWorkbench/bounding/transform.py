"""Rigid motions for groups and presets: poses as a rotation matrix plus a translation.

Pure numpy. A :class:`Pose` maps local coordinates to scene coordinates,
``x_scene = R @ x_local + t``; normals map by ``R`` alone. Rotations are built from an
axis and an angle in degrees (FreeCAD's ``Rotation(axis, angle)``), from a quaternion in
FreeCAD's order ``(x, y, z, w)`` (``Rotation.Q``), or from a 3x3 matrix. Every
constructor validates its input and raises ValueError naming what is wrong.

Scene files write a pose as ``{"position": [x, y, z], "rotation": ROT}`` where ROT is
``{"axis": [ax, ay, az], "angle": degrees}`` or ``{"quaternion": [x, y, z, w]}``; a missing
rotation is the identity (see :func:`pose_from_dict`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _finite3(value, what):
    try:
        v = np.asarray([float(c) for c in value], dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be three numbers, got {value!r}") from None
    if v.shape != (3,) or not np.isfinite(v).all():
        raise ValueError(f"{what} must be three finite numbers, got {value!r}")
    return v


def rotation_axis_angle(axis, degrees) -> np.ndarray:
    """Rotation matrix of ``degrees`` about ``axis`` (right-handed, like FreeCAD)."""
    a = _finite3(axis, "rotation axis")
    n = float(np.linalg.norm(a))
    if n == 0.0:
        raise ValueError("rotation axis is zero")
    try:
        ang = math.radians(float(degrees))
    except (TypeError, ValueError):
        raise ValueError(f"rotation angle must be a number, got {degrees!r}") from None
    if not math.isfinite(ang):
        raise ValueError(f"rotation angle must be finite, got {degrees!r}")
    x, y, z = a / n
    c, s = math.cos(ang), math.sin(ang)
    C = 1.0 - c
    return np.array([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                     [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                     [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


def rotation_quaternion(q) -> np.ndarray:
    """Rotation matrix of the quaternion ``(x, y, z, w)`` (FreeCAD's order); normalised."""
    try:
        x, y, z, w = (float(c) for c in q)
    except (TypeError, ValueError):
        raise ValueError(f"quaternion must be four numbers (x, y, z, w), got {q!r}") from None
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(n) or n == 0.0:
        raise ValueError(f"quaternion must be finite and non-zero, got {q!r}")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def check_rotation(R) -> np.ndarray:
    """``R`` as a float (3, 3) array; ValueError unless it is a proper rotation."""
    try:
        M = np.asarray(R, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"rotation must be a 3x3 matrix, got {R!r}") from None
    if M.shape != (3, 3) or not np.isfinite(M).all():
        raise ValueError(f"rotation must be a finite 3x3 matrix, got shape {M.shape}")
    if np.abs(M @ M.T - np.eye(3)).max() > 1e-9 or np.linalg.det(M) < 0:
        raise ValueError("rotation matrix is not orthonormal with determinant +1")
    return M


@dataclass(frozen=True, eq=False)
class Pose:
    """A rigid motion: ``x -> rotation @ x + position`` (lengths in mm)."""

    position: np.ndarray
    rotation: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "position", _finite3(self.position, "pose position"))
        object.__setattr__(self, "rotation", check_rotation(self.rotation))

    @staticmethod
    def identity() -> "Pose":
        return Pose(np.zeros(3), np.eye(3))

    @staticmethod
    def at(position, axis=(0.0, 0.0, 1.0), angle: float = 0.0) -> "Pose":
        """The pose at ``position`` rotated by ``angle`` degrees about ``axis``."""
        return Pose(position, rotation_axis_angle(axis, angle))

    def point(self, x) -> tuple:
        return tuple(float(c) for c in self.rotation @ np.asarray(x, float) + self.position)

    def direction(self, v) -> tuple:
        return tuple(float(c) for c in self.rotation @ np.asarray(v, float))

    def compose(self, inner: "Pose") -> "Pose":
        """``self`` after ``inner``: x -> self(inner(x))."""
        return Pose(self.rotation @ inner.position + self.position, self.rotation @ inner.rotation)

    def inverse(self) -> "Pose":
        return Pose(-(self.rotation.T @ self.position), self.rotation.T)

    def about(self, centre) -> "Pose":
        """This motion's rotation applied about ``centre``, then its translation:
        ``x -> centre + R (x - centre) + t``."""
        c = _finite3(centre, "rotation centre")
        return Pose(c - self.rotation @ c + self.position, self.rotation)


def pose_from_dict(data, where: str = "pose") -> Pose:
    """A :class:`Pose` from its scene-file form; ValueError naming ``where`` otherwise."""
    if not isinstance(data, dict):
        raise ValueError(f"{where}: must be an object with position and rotation")
    extra = sorted(set(data) - {"position", "rotation"})
    if extra:
        raise ValueError(f"{where}.{extra[0]}: unknown field")
    if "position" not in data:
        raise ValueError(f"{where}.position: is missing")
    try:
        pos = _finite3(_numbers(data["position"], 3), "position")
    except ValueError as e:
        raise ValueError(f"{where}.position: {e}") from None
    rot = data.get("rotation")
    if rot is None:
        return Pose(pos, np.eye(3))
    if not isinstance(rot, dict):
        raise ValueError(f"{where}.rotation: must be {{'axis', 'angle'}} or {{'quaternion'}}")
    keys = set(rot)
    try:
        if keys == {"axis", "angle"}:
            ang = rot["angle"]
            if isinstance(ang, bool) or not isinstance(ang, (int, float)):
                raise ValueError(f"angle must be a number, got {ang!r}")
            R = rotation_axis_angle(_numbers(rot["axis"], 3), ang)
        elif keys == {"quaternion"}:
            R = rotation_quaternion(_numbers(rot["quaternion"], 4))
        else:
            raise ValueError("must have exactly 'axis' and 'angle', or 'quaternion'")
    except ValueError as e:
        raise ValueError(f"{where}.rotation: {e}") from None
    return Pose(pos, R)


def pose_to_dict(pose: Pose) -> dict:
    """The scene-file form of ``pose`` (rotation as a FreeCAD-order quaternion)."""
    R = pose.rotation
    w = math.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2.0
    if w > 1e-6:
        x = (R[2, 1] - R[1, 2]) / (4 * w)
        y = (R[0, 2] - R[2, 0]) / (4 * w)
        z = (R[1, 0] - R[0, 1]) / (4 * w)
    else:  # 180 degrees: axis from the largest diagonal entry
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        q = [0.0, 0.0, 0.0]
        q[i] = math.sqrt(max(0.0, 1.0 + R[i, i] - R[j, j] - R[k, k])) / 2.0
        q[j] = (R[j, i] + R[i, j]) / (4 * q[i])
        q[k] = (R[k, i] + R[i, k]) / (4 * q[i])
        w = (R[k, j] - R[j, k]) / (4 * q[i])
        x, y, z = q
    return {"position": [float(c) for c in pose.position],
            "rotation": {"quaternion": [float(x), float(y), float(z), float(w)]}}


def _numbers(value, n):
    if not isinstance(value, (list, tuple)) or len(value) != n or any(
            isinstance(c, bool) or not isinstance(c, (int, float)) for c in value):
        raise ValueError(f"must be a list of {n} numbers, got {value!r}")
    return value
