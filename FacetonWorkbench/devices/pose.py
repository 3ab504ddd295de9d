"""Poses, button events and the small amount of quaternion algebra the devices need.

Conventions (the same everywhere in ``devices/``):

* positions are millimetres in FreeCAD's world frame: right-handed, Z up;
* rotations are unit quaternions ``(w, x, y, z)``, Hamilton convention, active
  (``rotate(q, v)`` turns the vector ``v`` by ``q``); ``q`` and ``-q`` are the same
  rotation, and every quaternion leaving this package is normalised;
* ``timestamp`` is ``time.monotonic()`` seconds on the machine that received the
  sample, taken as soon as its bytes were read (not a device clock, which would drift).

Pure Python on purpose: a pose is seven floats, and tuple arithmetic on seven floats is
faster than building numpy arrays for them.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Optional

Vec3 = tuple  # (x, y, z)
Quat = tuple  # (w, x, y, z)

IDENTITY: Quat = (1.0, 0.0, 0.0, 0.0)
ORIGIN: Vec3 = (0.0, 0.0, 0.0)


class Pose(NamedTuple):
    """A 6-DoF pose: ``position`` in mm, ``rotation`` as a unit quaternion (w, x, y, z).

    ``buttons`` is the device's button bitmask at the time of the sample (bit i set while
    button i is held), ``source`` the name of the source that produced it. A named tuple:
    immutable, compared by value, and cheap to make (a reader makes one per sample).
    """

    position: Vec3 = ORIGIN
    rotation: Quat = IDENTITY
    timestamp: float = 0.0
    buttons: int = 0
    source: str = ""

    def replace(self, **changes) -> "Pose":
        return self._replace(**changes)

    def matrix(self):
        """The pose as a row-major 4x4 matrix (nested tuples), translation in the last column."""
        r = quat_to_matrix(self.rotation)
        x, y, z = self.position
        return ((r[0][0], r[0][1], r[0][2], x),
                (r[1][0], r[1][1], r[1][2], y),
                (r[2][0], r[2][1], r[2][2], z),
                (0.0, 0.0, 0.0, 1.0))

    def normal(self) -> Vec3:
        """The rotated +Z axis: a faceton's normal when this pose is its Placement."""
        return rotate(self.rotation, (0.0, 0.0, 1.0))


class ButtonEvent(NamedTuple):
    """A button changed state. ``button`` counts from 0; ``action`` is what the stream's
    button map made of it (``"grab"``, ``"release"``, ``"place"``, ``"hold"``, ``"toggle"``
    or ``""`` when the button is not mapped). ``pose``: set by ``PoseStream``, the newest
    pose it had delivered when the event came (what a consumer should have applied before
    the event), or None."""

    button: int
    pressed: bool
    timestamp: float
    source: str = ""
    action: str = ""
    pose: Optional[Pose] = None


def button_events(old: int, new: int, timestamp: float, source: str = "") -> list:
    """The press/release events that turn bitmask ``old`` into ``new``, lowest button first."""
    changed = old ^ new
    events = []
    i = 0
    while changed:
        if changed & 1:
            events.append(ButtonEvent(i, bool((new >> i) & 1), timestamp, source))
        changed >>= 1
        i += 1
    return events


# --- quaternions -------------------------------------------------------------------------

def qnormalize(q, where: str = "quaternion") -> Quat:
    """``q`` scaled to unit length; ``ValueError`` naming ``where`` if it is zero or not finite."""
    w, x, y, z = (float(c) for c in q)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if not (n > 1e-12) or not math.isfinite(n):
        raise ValueError(f"{where}: {tuple(q)!r} has no direction (norm {n!r})")
    return (w / n, x / n, y / n, z / n)


def qmul(a, b) -> Quat:
    """Hamilton product ``a * b`` (apply ``b`` first, then ``a``)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def qconj(q) -> Quat:
    """Conjugate, the inverse of a unit quaternion."""
    return (q[0], -q[1], -q[2], -q[3])


def rotate(q, v) -> Vec3:
    """Vector ``v`` rotated by unit quaternion ``q``."""
    w, x, y, z = q
    vx, vy, vz = v
    # t = 2 * cross(q.xyz, v); v' = v + w t + cross(q.xyz, t)
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty),
            vy + w * ty + (z * tx - x * tz),
            vz + w * tz + (x * ty - y * tx))


def qangle(a, b) -> float:
    """The angle in radians of the rotation taking ``a`` to ``b`` (0 .. pi)."""
    d = abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])
    return 2.0 * math.acos(min(1.0, d))


def quat_from_axis_angle(axis, angle: float) -> Quat:
    """Rotation by ``angle`` radians about ``axis`` (any length but zero)."""
    ax, ay, az = axis
    n = math.sqrt(ax * ax + ay * ay + az * az)
    if n == 0.0:
        return IDENTITY
    s = math.sin(angle / 2.0) / n
    return (math.cos(angle / 2.0), ax * s, ay * s, az * s)


def quat_from_rotvec(rx: float, ry: float, rz: float) -> Quat:
    """Rotation for the rotation vector (axis times angle in radians)."""
    angle = math.sqrt(rx * rx + ry * ry + rz * rz)
    if angle < 1e-12:
        # second-order accurate and stays unit after normalisation
        return qnormalize((1.0, rx / 2.0, ry / 2.0, rz / 2.0))
    return quat_from_axis_angle((rx, ry, rz), angle)


def quat_from_euler_zyx(yaw: float, pitch: float, roll: float) -> Quat:
    """Intrinsic Z-Y'-X'' (yaw, pitch, roll) in radians: ``Rz(yaw) * Ry(pitch) * Rx(roll)``."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    return (cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy)


def quat_to_matrix(q):
    """Row-major 3x3 rotation matrix (nested tuples) of unit quaternion ``q``."""
    w, x, y, z = q
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))


def quat_from_matrix(m) -> Quat:
    """Unit quaternion of a row-major 3x3 rotation matrix (Shepperd's method, w >= 0)."""
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = m
    tr = m00 + m11 + m22
    if tr > 0.0:
        s = math.sqrt(tr + 1.0) * 2.0
        q = (0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s)
    elif m00 > m11 and m00 > m22:
        s = math.sqrt(1.0 + m00 - m11 - m22) * 2.0
        q = ((m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s)
    elif m11 > m22:
        s = math.sqrt(1.0 + m11 - m00 - m22) * 2.0
        q = ((m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s)
    else:
        s = math.sqrt(1.0 + m22 - m00 - m11) * 2.0
        q = ((m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s)
    q = qnormalize(q, "rotation matrix")
    return q if q[0] >= 0.0 else (-q[0], -q[1], -q[2], -q[3])


def qslerp(a, b, t: float) -> Quat:
    """Spherical interpolation from ``a`` (t=0) to ``b`` (t=1) along the short arc."""
    d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    if d < 0.0:
        b = (-b[0], -b[1], -b[2], -b[3])
        d = -d
    if d > 0.9995:
        return qnormalize(tuple(a[i] + t * (b[i] - a[i]) for i in range(4)))
    th = math.acos(d)
    s = math.sin(th)
    fa = math.sin((1 - t) * th) / s
    fb = math.sin(t * th) / s
    return tuple(fa * a[i] + fb * b[i] for i in range(4))


# Frames. Many trackers report in an aerospace frame: x forward, y right, z down ("NED").
# FreeCAD is Z up. The change of frame is a half turn about X: (x, y, z) -> (x, -y, -z),
# a proper rotation, so it maps rotations by conjugation: q_zup = C q_ned C^-1.
_HALF_TURN_X: Quat = (0.0, 1.0, 0.0, 0.0)


def ned_to_zup_position(p) -> Vec3:
    return (p[0], -p[1], -p[2])


def ned_to_zup_rotation(q) -> Quat:
    # C q C^-1 with C = (0,1,0,0) flips the sign of the y and z components.
    return (q[0], q[1], -q[2], -q[3])


FRAMES = ("zup", "ned")
