"""Line formats (serial, also usable over UDP) and datagram formats (UDP), with their parsers.

A parser takes one record (a line without its line ending, or one datagram) and returns
``(position, rotation, buttons)`` in the device's own frame and units, ``None`` for a record
that is valid but carries no pose (a comment, a status line), or raises ``FormatError``
saying what is wrong. Position may be ``None`` (orientation-only IMUs); buttons may be
``None`` (the format has none). ``Decoder`` then applies the format's units and frame and
builds the ``Pose``. The exact layouts are documented in ``docs/devices.md``; keep the two
in step.

Decisions:

* Quaternions must have a norm within ``QUAT_TOLERANCE`` of 1 and are then normalised.
  Real devices print four or five decimals, so their norms are within 1e-3 of 1; a norm far
  from 1 means the record is garbage that happens to look like numbers (a spliced partial
  line), and it is dropped rather than "repaired".
* Every number must be finite: ``nan`` and ``inf`` are rejected with their field name.
* Parsers use one precompiled regular expression per format and ``float()``; no
  ``split()``-and-guess. Fastrak's fixed-width fields can touch (``-12.34-105.67``), which a
  regex that requires the decimal point separates and ``split()`` does not.
"""

from __future__ import annotations

import json
import math
import re
import struct
from dataclasses import dataclass
from typing import Callable, Optional

from .errors import ConfigError, FormatError
from .pose import (Pose, ned_to_zup_position, ned_to_zup_rotation, quat_from_euler_zyx,
                   quat_from_matrix)

QUAT_TOLERANCE = 0.05
MAX_LINE = 512          # bytes; a longer "line" is garbage and is dropped
MAX_DATAGRAM = 8192     # bytes

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_SPLIT = re.compile(r"\s*,\s*|\s+")


def _finite(values, names, where):
    for v, n in zip(values, names):
        if not math.isfinite(v):
            raise FormatError(f"{n} is {v!r}, not a finite number", where)


def _unit_quat(w, x, y, z, where):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if not math.isfinite(n):
        raise FormatError("quaternion has a component that is not a finite number", where)
    if abs(n - 1.0) > QUAT_TOLERANCE:
        raise FormatError(f"quaternion ({w:g}, {x:g}, {y:g}, {z:g}) has norm {n:.4g}, "
                          f"not 1 (tolerance {QUAT_TOLERANCE})", where)
    return (w / n, x / n, y / n, z / n)


# --- "pose": the project's own ASCII line protocol ------------------------------------

def nmea_checksum(text: str) -> str:
    """XOR of the bytes of ``text``, as two upper-case hex digits (NMEA style).

    Folds the bytes as one big integer (high half onto low half) instead of looping over
    them in Python: the same XOR, five times faster for a 60-byte line.
    """
    b = text.encode("ascii", "replace")
    x = int.from_bytes(b, "little")
    n = len(b)
    while n > 1:
        h = (n + 1) // 2
        x = (x >> (8 * h)) ^ (x & ((1 << (8 * h)) - 1))
        n = h
    return f"{x:02X}"


_POSE_FIELDS = {"POSE": ("x", "y", "z", "qw", "qx", "qy", "qz"), "QUAT": ("qw", "qx", "qy", "qz")}


def parse_pose_line(line: str, where: str = ""):
    """``POSE x y z qw qx qy qz [Bn] [*hh]`` or ``QUAT qw qx qy qz [Bn] [*hh]``.

    Fields are separated by commas and/or spaces; ``Bn`` is the button bitmask in decimal;
    ``*hh`` an optional NMEA checksum over everything before the ``*``. Blank lines and
    lines starting with ``#`` carry no pose.
    """
    s = line.strip()
    if not s or s[0] == "#":
        return None
    star = s.find("*")
    if star >= 0:
        check = s[star + 1:].strip()
        s = s[:star]
        want = nmea_checksum(s)
        if want != check.upper():
            raise FormatError(f"checksum *{check} does not match the line (computed *{want})",
                              where)
    fields = s.replace(",", " ").split()
    names = _POSE_FIELDS.get(fields[0]) if fields else None
    if names is None:
        raise FormatError(f"not a pose line: {_clip(line.strip())!r} (expected "
                          "'POSE x y z qw qx qy qz' or 'QUAT qw qx qy qz')", where)
    nums = fields[1:]
    b = None
    need = len(names)
    if len(nums) == need + 1 and nums[-1][:1] == "B":
        tag = nums.pop()[1:]
        if not tag.isdigit() or len(tag) > 10 or int(tag) >= 1 << 32:
            raise FormatError(f"button mask B{tag} is not a 32-bit decimal number", where)
        b = int(tag)
    if len(nums) != need:
        raise FormatError(f"{fields[0]} needs {need} numbers, got {len(nums)} fields", where)
    try:
        v = [float(f) for f in nums]
    except ValueError:
        bad = next(f for f in nums if not _is_float(f))
        raise FormatError(f"{fields[0]} field {bad!r} is not a number", where) from None
    if not math.isfinite(sum(v)):     # one test for all: any nan or inf makes the sum so
        _finite(v, names, where)
    if need == 7:
        return (v[0], v[1], v[2]), _unit_quat(v[3], v[4], v[5], v[6], where), b
    return None, _unit_quat(v[0], v[1], v[2], v[3], where), b


def _is_float(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def format_pose_line(pose: Pose, checksum: bool = True) -> str:
    """The ``pose`` line for ``pose`` (what a home-built tracker should print)."""
    (x, y, z), (w, qx, qy, qz) = pose.position, pose.rotation
    body = f"POSE {x:.3f} {y:.3f} {z:.3f} {w:.6f} {qx:.6f} {qy:.6f} {qz:.6f}"
    if pose.buttons:
        body += f" B{pose.buttons}"
    return f"{body}*{nmea_checksum(body)}" if checksum else body


# --- Polhemus Fastrak ASCII, output list 2 (position) + 11 (quaternion) ---------------

_FASTRAK_RE = re.compile(r"^0([1-4])(.)(.*)$")
_FASTRAK_NUM = re.compile(r"[-+]?\d*\.\d+(?:[eE][-+]?\d+)?")


def make_fastrak_parser(station: int = 1):
    """Fastrak continuous ASCII records with output list ``O<st>,2,11,1``.

    Record: ``0`` (record type), the station digit, the system error character (a space
    when all is well), then x y z (format ``Sxxx.xx``) and w x y z (``Sx.xxxx``). Fields
    are fixed-width and may touch when signed; numbers are recognised by their decimal
    point. Records from other stations carry no pose for this source.
    """
    want = str(station)

    def parse_fastrak(line: str, where: str = ""):
        s = line.rstrip()
        if not s.strip():
            return None
        m = _FASTRAK_RE.match(s)
        if m is None:
            raise FormatError(f"not a Fastrak record: {_clip(s)!r} (expected '0' + station + "
                              "error code, then x y z w x y z)", where)
        st, err, rest = m.groups()
        if st != want:
            return None
        if err != " ":
            raise FormatError(f"Fastrak station {st} reports system error {err!r}", where)
        nums = _FASTRAK_NUM.findall(rest)
        if len(nums) != 7:
            raise FormatError(f"Fastrak record has {len(nums)} numbers, expected 7 "
                              "(position x y z, quaternion w x y z: output list 2,11)", where)
        v = [float(n) for n in nums]
        return (v[0], v[1], v[2]), _unit_quat(v[3], v[4], v[5], v[6], where), None

    return parse_fastrak


# --- Adafruit BNO055 sketches: "Quaternion: w, x, y, z" -------------------------------

_BNO_LABEL = re.compile(r"^\s*([A-Za-z][A-Za-z _]*?)\s*:")


def parse_bno055_line(line: str, where: str = ""):
    """``Quaternion: w, x, y, z`` (commas and/or spaces). Other labelled lines of the
    Adafruit sketches (``Orientation:``, ``Calibration:``, ``Temperature:`` ...) and blank
    lines carry no pose; anything unlabelled is malformed."""
    s = line.strip()
    if not s:
        return None
    lm = _BNO_LABEL.match(s)
    if lm is None:
        raise FormatError(f"not a BNO055 line: {_clip(s)!r} (expected 'Quaternion: w, x, y, z')",
                          where)
    if lm.group(1).lower() != "quaternion":
        return None
    rest = s[lm.end():]
    parts = [p for p in _SPLIT.split(rest.strip()) if p]
    if len(parts) != 4:
        raise FormatError(f"Quaternion line has {len(parts)} fields, expected 4 (w, x, y, z)",
                          where)
    try:
        w, x, y, z = (float(p) for p in parts)
    except ValueError:
        raise FormatError(f"Quaternion line has a field that is not a number: {_clip(s)!r}",
                          where) from None
    return (None, _unit_quat(w, x, y, z, where), None)


# --- Razor AHRS text output: "#YPR=yaw,pitch,roll" (degrees) --------------------------

_RAZOR_RE = re.compile(r"^#YPR=(" + _NUM + r"),(" + _NUM + r"),(" + _NUM + r")\s*$")
_D2R = math.pi / 180.0


def parse_razor_line(line: str, where: str = ""):
    """``#YPR=yaw,pitch,roll`` in degrees, aerospace Z-Y-X order in the Razor's x-forward,
    y-right, z-down frame. Other ``#`` lines (``#SYNCH..``) carry no pose."""
    s = line.strip()
    if not s:
        return None
    m = _RAZOR_RE.match(s)
    if m is None:
        if s.startswith("#") and not s.startswith("#YPR"):
            return None
        raise FormatError(f"not a Razor AHRS line: {_clip(s)!r} (expected '#YPR=yaw,pitch,roll')",
                          where)
    y, p, r = (float(g) for g in m.groups())
    _finite((y, p, r), ("yaw", "pitch", "roll"), where)
    return (None, quat_from_euler_zyx(y * _D2R, p * _D2R, r * _D2R), None)


# --- datagram formats ------------------------------------------------------------------

def _numbers(value, n, name, where):
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise FormatError(f"'{name}' must be a list of {n} numbers", where)
    out = []
    for i, v in enumerate(value):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise FormatError(f"'{name}'[{i}] is {v!r}, not a number", where)
        v = float(v)
        if not math.isfinite(v):
            raise FormatError(f"'{name}'[{i}] is not finite", where)
        out.append(v)
    return out


def parse_json_datagram(data: bytes, where: str = ""):
    """``{"p": [x, y, z], "q": [w, x, y, z], "b": buttons}``; ``p`` and ``b`` optional,
    long names ``position`` / ``rotation`` / ``buttons`` accepted; other keys ignored."""
    try:
        obj = json.loads(data)
    except (ValueError, UnicodeDecodeError) as e:
        raise FormatError(f"not JSON ({e})", where) from None
    except RecursionError:
        raise FormatError("JSON nested too deeply", where) from None
    if not isinstance(obj, dict):
        raise FormatError(f"JSON pose must be an object, got {type(obj).__name__}", where)
    q = obj.get("q", obj.get("rotation"))
    if q is None:
        raise FormatError("JSON pose has no 'q' (rotation, [w, x, y, z])", where)
    qv = _numbers(q, 4, "q", where)
    p = obj.get("p", obj.get("position"))
    pv = None if p is None else tuple(_numbers(p, 3, "p", where))
    b = obj.get("b", obj.get("buttons"))
    if b is not None and (isinstance(b, bool) or not isinstance(b, int) or not 0 <= b < 1 << 32):
        raise FormatError(f"'b' is {b!r}, not a 32-bit button mask", where)
    return pv, _unit_quat(*qv, where), b


def _from_matrix16(v, where):
    if not math.isfinite(sum(v)):
        _finite(v, [f"m{i // 4}{i % 4}" for i in range(16)], where)
    if max(abs(v[12]), abs(v[13]), abs(v[14]), abs(v[15] - 1.0)) > 1e-6:
        raise FormatError(f"last row is ({v[12]:g}, {v[13]:g}, {v[14]:g}, {v[15]:g}), "
                          "not (0, 0, 0, 1)", where)
    a0, a1, a2, _, b0, b1, b2, _, c0, c1, c2 = v[:11]
    # orthonormal rows (R R^T = I) within float32 precision, written out: this runs per sample
    err = max(abs(a0 * a0 + a1 * a1 + a2 * a2 - 1.0), abs(b0 * b0 + b1 * b1 + b2 * b2 - 1.0),
              abs(c0 * c0 + c1 * c1 + c2 * c2 - 1.0), abs(a0 * b0 + a1 * b1 + a2 * b2),
              abs(a0 * c0 + a1 * c1 + a2 * c2), abs(b0 * c0 + b1 * c1 + b2 * c2))
    if err > 1e-3:
        raise FormatError(f"rotation part is not orthonormal (R R^T differs from I by {err:.3g}); "
                          "scale or shear?", where)
    det = a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0)
    if det < 0:
        raise FormatError("rotation part is a reflection (determinant -1); "
                          "is the bridge left-handed?", where)
    return (v[3], v[7], v[11]), quat_from_matrix(((a0, a1, a2), (b0, b1, b2), (c0, c1, c2))), None


def parse_matrix_datagram(data: bytes, where: str = ""):
    """16 ASCII numbers, row-major 4x4, translation in the last column, separated by
    commas and/or whitespace."""
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise FormatError("matrix datagram is not ASCII text (binary? use format=matrixf)",
                          where) from None
    parts = [p for p in _SPLIT.split(text.strip()) if p]
    if len(parts) != 16:
        raise FormatError(f"matrix has {len(parts)} numbers, expected 16 (row-major 4x4)", where)
    try:
        v = [float(p) for p in parts]
    except ValueError:
        raise FormatError(f"matrix has a field that is not a number: {_clip(text)!r}",
                          where) from None
    return _from_matrix16(v, where)


_F32x16 = struct.Struct("<16f")


def parse_matrixf_datagram(data: bytes, where: str = ""):
    """64 bytes: 16 little-endian float32, row-major 4x4, translation in the last column."""
    if len(data) != _F32x16.size:
        raise FormatError(f"matrixf datagram has {len(data)} bytes, expected 64 "
                          "(16 little-endian float32)", where)
    return _from_matrix16(_F32x16.unpack(data), where)


def _clip(s: str, n: int = 60) -> str:
    return s if len(s) <= n else s[:n] + "..."


# --- registry ----------------------------------------------------------------------------

@dataclass(frozen=True)
class FormatSpec:
    """A named format: its parser, whether it is line- or datagram-based, and the units
    (``scale``: device units -> mm) and frame its device reports in by default."""

    name: str
    kind: str                   # "line" or "datagram"
    make_parser: Callable       # (**options) -> parse(record, where)
    scale: float = 1.0
    frame: str = "zup"
    options: tuple = ()         # format-specific option names for make_parser
    summary: str = ""


LINE_FORMATS = {
    "pose": FormatSpec("pose", "line", lambda: parse_pose_line, 1.0, "zup", (),
                       "POSE x y z qw qx qy qz [Bn] [*hh] / QUAT qw qx qy qz (mm)"),
    "fastrak": FormatSpec("fastrak", "line", make_fastrak_parser, 25.4, "ned", ("station",),
                          "Polhemus Fastrak ASCII, output list 2,11 (inches by default)"),
    "bno055": FormatSpec("bno055", "line", lambda: parse_bno055_line, 1.0, "zup", (),
                         "Adafruit BNO055 'Quaternion: w, x, y, z'"),
    "razor": FormatSpec("razor", "line", lambda: parse_razor_line, 1.0, "ned", (),
                        "Razor AHRS '#YPR=yaw,pitch,roll' (degrees)"),
}

DATAGRAM_FORMATS = {
    "json": FormatSpec("json", "datagram", lambda: parse_json_datagram, 1.0, "zup", (),
                       '{"p": [x, y, z], "q": [w, x, y, z], "b": n}'),
    "matrix": FormatSpec("matrix", "datagram", lambda: parse_matrix_datagram, 1.0, "zup", (),
                         "16 ASCII numbers, row-major 4x4"),
    "matrixf": FormatSpec("matrixf", "datagram", lambda: parse_matrixf_datagram, 1.0, "zup", (),
                          "16 little-endian float32, row-major 4x4"),
}

UNITS = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}


class Decoder:
    """A parser plus the unit scale and frame change that turn its output into a ``Pose``.

    Orientation-only formats give ``position == (0, 0, 0)``; formats without buttons keep
    the source's current button mask (``buttons`` in the result is ``None``).
    """

    __slots__ = ("parse", "scale", "ned", "spec")

    def __init__(self, spec: FormatSpec, scale: Optional[float] = None,
                 frame: Optional[str] = None, **options):
        unknown = set(options) - set(spec.options)
        if unknown:
            raise ConfigError(f"format={spec.name} has no option {sorted(unknown)[0]!r}")
        self.spec = spec
        self.parse = spec.make_parser(**options)
        self.scale = spec.scale if scale is None else float(scale)
        frame = spec.frame if frame is None else frame
        if frame not in ("zup", "ned"):
            raise ConfigError(f"frame={frame!r}: expected 'zup' or 'ned'")
        self.ned = frame == "ned"

    def decode(self, record, timestamp: float, where: str = "", source: str = "",
               buttons: int = 0):
        """``(pose, buttons_or_None)`` for a record, ``None`` for a pose-less record;
        raises ``FormatError``."""
        r = self.parse(record, where)
        if r is None:
            return None
        p, q, b = r
        if p is None:
            p = (0.0, 0.0, 0.0)
        elif self.scale != 1.0:
            s = self.scale
            p = (p[0] * s, p[1] * s, p[2] * s)
        if self.ned:
            p = ned_to_zup_position(p)
            q = ned_to_zup_rotation(q)
        return Pose(p, q, timestamp, buttons if b is None else b, source), b


def format_spec(name: str, kinds=("line", "datagram")) -> FormatSpec:
    table = {}
    if "line" in kinds:
        table.update(LINE_FORMATS)
    if "datagram" in kinds:
        table.update(DATAGRAM_FORMATS)
    try:
        return table[name]
    except KeyError:
        raise ConfigError(f"unknown format={name!r}; known: {', '.join(sorted(table))}") from None
