"""Scene files: JSON documents holding facetons (and, with groups, a tree), validated.

Format, version 1::

    {"format": "faceton-scene", "version": 1, "units": "mm", "ground": 0,
     "facetons": [{"name": "A", "point": [0, 1500, 1250], "normal": [1, 0, 0]}]}

Every error is a :class:`SceneError` (a ValueError) whose message names the file and the
field, e.g. ``house.json: facetons[2].normal: is zero``. Writing is atomic: the file is
written next to its destination and renamed, so a failed save never leaves half a file.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass, field
from typing import Any, List

from .faceton import Faceton

FORMAT = "faceton-scene"
VERSION = 1
UNITS = {"mm": 1.0, "cm": 10.0, "m": 1000.0}


class SceneError(ValueError):
    """A scene file is malformed; the message names the file and the field."""


@dataclass
class Scene:
    facetons: List[Faceton] = field(default_factory=list)
    ground: float = 0.0
    units: str = "mm"
    #: the raw ``groups`` and ``presets`` entries, validated by the groups layer
    groups: List[dict] = field(default_factory=list)
    presets: List[dict] = field(default_factory=list)


def _fail(where: str, field_: str, msg: str):
    raise SceneError(f"{where}: {field_}: {msg}" if field_ else f"{where}: {msg}")


def _number(value: Any, where: str, field_: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _fail(where, field_, f"must be a number, got {json.dumps(value)}")
    if not math.isfinite(value):
        _fail(where, field_, f"must be finite, got {value}")
    return float(value)


def _vec(value: Any, where: str, field_: str):
    if not isinstance(value, list) or len(value) != 3:
        _fail(where, field_, f"must be a list of three numbers, got {json.dumps(value)}")
    return tuple(_number(c, where, f"{field_}[{k}]") for k, c in enumerate(value))


def scene_from_dict(data: Any, where: str = "scene") -> Scene:
    """Validate a decoded JSON document and build a :class:`Scene` (lengths in mm)."""
    if not isinstance(data, dict):
        _fail(where, "", "top level must be a JSON object")
    if data.get("format") != FORMAT:
        _fail(where, "format", f"must be {FORMAT!r}, got {json.dumps(data.get('format'))}")
    version = data.get("version")
    if version != VERSION:
        _fail(where, "version", f"unsupported version {json.dumps(version)} (this reader knows {VERSION})")
    units = data.get("units", "mm")
    if units not in UNITS:
        _fail(where, "units", f"must be one of {sorted(UNITS)}, got {json.dumps(units)}")
    k = UNITS[units]
    ground = _number(data.get("ground", 0), where, "ground") * k
    raw = data.get("facetons", [])
    if not isinstance(raw, list):
        _fail(where, "facetons", "must be a list")
    known = {"format", "version", "units", "ground", "facetons", "groups", "presets"}
    extra = sorted(set(data) - known)
    if extra:
        _fail(where, extra[0], "unknown field")
    facetons: List[Faceton] = []
    seen = {}
    for i, item in enumerate(raw):
        f = f"facetons[{i}]"
        if not isinstance(item, dict):
            _fail(where, f, "must be an object with name, point and normal")
        for key in ("name", "point", "normal"):
            if key not in item:
                _fail(where, f"{f}.{key}", "is missing")
        bad = sorted(set(item) - {"name", "point", "normal"})
        if bad:
            _fail(where, f"{f}.{bad[0]}", "unknown field")
        name = item["name"]
        if not isinstance(name, str) or not name:
            _fail(where, f"{f}.name", f"must be a non-empty string, got {json.dumps(name)}")
        if name in seen:
            _fail(where, f"{f}.name", f"duplicate name {name!r} (also facetons[{seen[name]}])")
        seen[name] = i
        point = tuple(c * k for c in _vec(item["point"], where, f"{f}.point"))
        normal = _vec(item["normal"], where, f"{f}.normal")
        if math.sqrt(sum(c * c for c in normal)) == 0.0:
            _fail(where, f"{f}.normal", "is zero")
        facetons.append(Faceton(name, point, normal))
    groups = data.get("groups", [])
    presets = data.get("presets", [])
    if not isinstance(groups, list):
        _fail(where, "groups", "must be a list")
    if not isinstance(presets, list):
        _fail(where, "presets", "must be a list")
    return Scene(facetons, ground, "mm", list(groups), list(presets))


def scene_to_dict(scene: Scene) -> dict:
    out = {"format": FORMAT, "version": VERSION, "units": "mm", "ground": scene.ground,
           "facetons": [{"name": f.name, "point": list(f.point), "normal": list(f.normal)}
                        for f in scene.facetons]}
    if scene.groups:
        out["groups"] = scene.groups
    if scene.presets:
        out["presets"] = scene.presets
    return out


def load_scene(path: str) -> Scene:
    """Read and validate a scene file; raise :class:`SceneError` naming file and field."""
    where = os.path.basename(path)
    try:
        with open(path, "r", encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        raise SceneError(f"{where}: no such file") from None
    except json.JSONDecodeError as e:
        raise SceneError(f"{where}: line {e.lineno} column {e.colno}: invalid JSON: {e.msg}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(f"{where}: cannot read: {e}") from None
    return scene_from_dict(data, where)


def write_atomic(path: str, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def save_scene(scene: Scene, path: str) -> None:
    write_atomic(path, json.dumps(scene_to_dict(scene), indent=1) + "\n")
