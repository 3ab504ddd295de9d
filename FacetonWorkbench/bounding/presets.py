"""Predefined faceton groups (section 4.1): generators that return a :class:`~.groups.Group`.

Every generator builds its facetons in a *local frame*, then places them with ``pose``
(:class:`~.transform.Pose`, local -> scene). The facetons are named ``<name>.<k>``,
k = 0, 1, ...; the kernel is a designated member (below). Normals point out of the
feature's solid, into the room. Parameters:

``scale``
    the feature's nominal size in mm: one number, or three (local x, y, z). It places the
    faceton points at the middle of the feature's faces (the planes themselves are
    infinite; the room around the feature bounds them).
``radius``
    the cylinder's radius (mm); for the other kinds, the radius of the facetons' disks,
    which the FreeCAD layer draws and the bounding ignores.
``segments``, ``sweep``
    cylinder only: how many facetons approximate it (3 ... 256) and the angle (degrees,
    0 < sweep <= 360) they cover, centred on local +x.

Kinds, in their local frames
----------------------------
``dual``           two-sided beam along local x: faces z = 0 (bottom, normal -z; kernel, .0)
                   and y = 0 (side, normal -y, .1); the solid lies in y > 0, z > 0. Pose it at
                   the exposed edge of a beam under a ceiling along a wall.
``triple_beam``    three-sided beam along local x hanging from a ceiling: bottom z = 0
                   (normal -z; kernel, .0), sides y = -sy/2 (.1) and y = +sy/2 (.2); solid
                   above the bottom between the sides.
``triple_corner``  a corner block: faces z = 0 (.0, kernel), x = 0 (.1), y = 0 (.2), normals
                   -z, -x, -y; solid in the positive octant. Pose it into a room corner
                   (e.g. turned over for a corner table).
``quad_pillar``    four-sided pillar along local z: faces y = -sy/2 (.0, kernel), x = +sx/2
                   (.1), y = +sy/2 (.2), x = -sx/2 (.3); pose origin at the base centre,
                   points at half the nominal height sz.
``cylinder``       ``segments`` tangent planes of the cylinder of ``radius`` about local z,
                   at angles -sweep/2 + (k + 1/2) sweep/segments from local +x; kernel the
                   middle one (k = segments // 2); points at half the nominal length sz.

Errors (unknown kind, bad parameter) are ValueError naming the preset and the parameter.
"""

from __future__ import annotations

import math
from typing import Dict, Optional

import numpy as np

from .faceton import Faceton
from .groups import Group
from .transform import Pose, pose_to_dict

KINDS = ("dual", "triple_beam", "triple_corner", "quad_pillar", "cylinder")
DEFAULTS = {"scale": 300.0, "radius": 100.0, "segments": 12, "sweep": 360.0}
CYLINDER_RADIUS = 500.0
PARAMETERS = {
    "dual": ("scale", "radius"),
    "triple_beam": ("scale", "radius"),
    "triple_corner": ("scale", "radius"),
    "quad_pillar": ("scale", "radius"),
    "cylinder": ("scale", "radius", "segments", "sweep"),
}


def _scale(value, where):
    if isinstance(value, bool):
        raise ValueError(f"{where}: scale must be a positive number or three, got {value!r}")
    if isinstance(value, (int, float)):
        vals = [float(value)] * 3
    elif isinstance(value, (list, tuple)) and len(value) == 3 and not any(isinstance(c, bool) for c in value):
        try:
            vals = [float(c) for c in value]
        except (TypeError, ValueError):
            raise ValueError(f"{where}: scale must be a positive number or three, got {value!r}") from None
    else:
        raise ValueError(f"{where}: scale must be a positive number or three, got {value!r}")
    if not all(math.isfinite(c) and c > 0 for c in vals):
        raise ValueError(f"{where}: scale must be positive and finite, got {value!r}")
    return np.array(vals)


def _positive(value, what, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value <= 0:
        raise ValueError(f"{where}: {what} must be a positive number, got {value!r}")
    return float(value)


def _local(kind, s, radius, segments, sweep):
    """(point, normal) per faceton in the local frame, and the kernel's index."""
    sx, sy, sz = s
    if kind == "dual":
        return [((0, sy / 2, 0), (0, 0, -1)), ((0, 0, sz / 2), (0, -1, 0))], 0
    if kind == "triple_beam":
        return [((0, 0, 0), (0, 0, -1)), ((0, -sy / 2, sz / 2), (0, -1, 0)),
                ((0, sy / 2, sz / 2), (0, 1, 0))], 0
    if kind == "triple_corner":
        return [((sx / 2, sy / 2, 0), (0, 0, -1)), ((0, sy / 2, sz / 2), (-1, 0, 0)),
                ((sx / 2, 0, sz / 2), (0, -1, 0))], 0
    if kind == "quad_pillar":
        h = sz / 2
        return [((0, -sy / 2, h), (0, -1, 0)), ((sx / 2, 0, h), (1, 0, 0)),
                ((0, sy / 2, h), (0, 1, 0)), ((-sx / 2, 0, h), (-1, 0, 0))], 0
    if kind == "cylinder":
        out = []
        step = math.radians(sweep) / segments
        start = -math.radians(sweep) / 2
        for k in range(segments):
            t = start + (k + 0.5) * step
            c, si = math.cos(t), math.sin(t)
            out.append(((radius * c, radius * si, sz / 2), (c, si, 0.0)))
        return out, segments // 2
    raise ValueError(f"unknown preset kind {kind!r} (known: {', '.join(KINDS)})")


def make_preset(kind: str, name: str, pose: Optional[Pose] = None, **params) -> Group:
    """A predefined group of ``kind`` (one of :data:`KINDS`) called ``name``.

    ``params``: ``scale``, ``radius`` and, for the cylinder, ``segments`` and ``sweep``; see
    the module docstring. The Group's ``preset`` field records kind, pose and parameters so
    that the group can be regenerated (the FreeCAD layer does when a parameter changes)."""
    where = f"preset {name!r}"
    if not isinstance(name, str) or not name:
        raise ValueError(f"preset name must be a non-empty string, got {name!r}")
    if kind not in KINDS:
        raise ValueError(f"{where}: unknown kind {kind!r} (known: {', '.join(KINDS)})")
    allowed = PARAMETERS[kind]
    bad = sorted(set(params) - set(allowed))
    if bad:
        raise ValueError(f"{where}: unknown parameter {bad[0]!r} for {kind} (known: {', '.join(allowed)})")
    pose = Pose.identity() if pose is None else pose
    if not isinstance(pose, Pose):
        raise ValueError(f"{where}: pose must be a Pose, got {pose!r}")
    s = _scale(params.get("scale", DEFAULTS["scale"]), f"{where}")
    default_r = CYLINDER_RADIUS if kind == "cylinder" else DEFAULTS["radius"]
    radius = _positive(params.get("radius", default_r), "radius", where)
    segments = params.get("segments", DEFAULTS["segments"])
    sweep = params.get("sweep", DEFAULTS["sweep"])
    if kind == "cylinder":
        if isinstance(segments, bool) or not isinstance(segments, int) or not 3 <= segments <= 256:
            raise ValueError(f"{where}: segments must be an integer from 3 to 256, got {segments!r}")
        sweep = _positive(sweep, "sweep", where)
        if sweep > 360:
            raise ValueError(f"{where}: sweep must be at most 360 degrees, got {sweep!r}")
    local, kernel = _local(kind, s, radius, segments, sweep)
    facetons = tuple(Faceton(f"{name}.{k}", pose.point(p), pose.direction(n))
                     for k, (p, n) in enumerate(local))
    record: Dict = {"kind": kind, "pose": pose_to_dict(pose),
                    "parameters": {k: params[k] for k in allowed if k in params}}
    return Group(name, facetons, f"{name}.{kernel}", preset=record)


def dual(name: str, pose: Optional[Pose] = None, **params) -> Group:
    """Two perpendicular facetons: a two-sided beam (figure 5b)."""
    return make_preset("dual", name, pose, **params)


def triple_beam(name: str, pose: Optional[Pose] = None, **params) -> Group:
    """Three facetons: a three-sided beam (figure 5c)."""
    return make_preset("triple_beam", name, pose, **params)


def triple_corner(name: str, pose: Optional[Pose] = None, **params) -> Group:
    """Three mutually perpendicular facetons: a corner (figure 5d)."""
    return make_preset("triple_corner", name, pose, **params)


def quad_pillar(name: str, pose: Optional[Pose] = None, **params) -> Group:
    """Four facetons: a four-sided pillar (figure 5e)."""
    return make_preset("quad_pillar", name, pose, **params)


def cylinder(name: str, pose: Optional[Pose] = None, **params) -> Group:
    """``segments`` facetons approximating a cylindrical surface (figures 2e and 5f)."""
    return make_preset("cylinder", name, pose, **params)


def preset_from_dict(data, where: str = "preset") -> Group:
    """A preset from its scene-file form ``{"kind", "name", "pose", "parameters"}``."""
    from .transform import pose_from_dict
    if not isinstance(data, dict):
        raise ValueError(f"{where}: must be an object with kind, name, pose and parameters")
    extra = sorted(set(data) - {"kind", "name", "pose", "parameters"})
    if extra:
        raise ValueError(f"{where}.{extra[0]}: unknown field")
    for key in ("kind", "name"):
        if key not in data:
            raise ValueError(f"{where}.{key}: is missing")
    name = data["name"]
    if not isinstance(name, str) or not name:
        raise ValueError(f"{where}.name: must be a non-empty string, got {name!r}")
    kind = data["kind"]
    if kind not in KINDS:
        raise ValueError(f"{where}.kind: unknown kind {kind!r} (known: {', '.join(KINDS)})")
    pose = pose_from_dict(data["pose"], f"{where}.pose") if "pose" in data else Pose.identity()
    params = data.get("parameters", {})
    if not isinstance(params, dict):
        raise ValueError(f"{where}.parameters: must be an object")
    try:
        return make_preset(kind, name, pose, **params)
    except ValueError as e:
        raise ValueError(f"{where}.parameters: {e}") from None
