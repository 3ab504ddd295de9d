"""Scene files: JSON documents holding facetons (and, with groups, a tree), validated.

Format, version 1::

    {"format": "faceton-scene", "version": 1, "units": "mm", "ground": 0,
     "facetons": [{"name": "A", "point": [0, 1500, 1250], "normal": [1, 0, 0]}]}

With groups (section 5.2), two more lists::

     "presets": [{"kind": "quad_pillar", "name": "P", "pose": {"position": [1500, 1200, 0],
                  "rotation": {"axis": [0, 0, 1], "angle": 0}},
                  "parameters": {"scale": [400, 400, 3000]}}],
     "groups":  [{"name": "G", "kernel": "A", "members": ["A", "B", "P"]}]

A member is a faceton, a preset or a group, by name; groups nest; each item belongs to at
most one group; the kernel is a faceton of the group's subtree (a preset's facetons are
``<preset>.<k>``). Names are unique across facetons, presets, preset facetons and groups.
Items in no group are the children of the root (``Scene.tree()``), in file order.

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

    def tree(self, name: str = "scene"):
        """The scene as a :class:`~.groups.Group` tree (root without kernel), validated."""
        return build_tree(self.facetons, self.groups, self.presets, "scene", name)


def _fail(where: str, field_: str, msg: str):
    raise SceneError(f"{where}: {field_}: {msg}" if field_ else f"{where}: {msg}")


def _number(value: Any, where: str, field_: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _fail(where, field_, f"must be a number, got {json.dumps(value)}")
    if not math.isfinite(value):
        _fail(where, field_, f"must be finite, got {value}")
    return float(value)


def _entry(item: Any, where: str, path: str, fields) -> None:
    """An object with exactly ``fields``: the error names the first missing or unknown one."""
    if not isinstance(item, dict):
        _fail(where, path, "must be an object with " + ", ".join(fields))
    for key in fields:
        if key not in item:
            _fail(where, f"{path}.{key}", "is missing")
    bad = sorted(set(item) - set(fields))
    if bad:
        _fail(where, f"{path}.{bad[0]}", "unknown field")


def _name(value: Any, where: str, path: str) -> str:
    if not isinstance(value, str) or not value:
        _fail(where, path, f"must be a non-empty string, got {json.dumps(value)}")
    return value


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
        _entry(item, where, f, ("name", "point", "normal"))
        name = _name(item["name"], where, f"{f}.name")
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
    if groups or presets:
        # positions of presets are lengths too: scale them with the units
        if k != 1.0:
            presets = [_scaled_preset(p, k) for p in presets]
        build_tree(facetons, groups, presets, where)
    return Scene(facetons, ground, "mm", list(groups), list(presets))


def _scaled_preset(p, k):
    if not isinstance(p, dict):
        return p
    out = dict(p)
    pose = p.get("pose")
    if isinstance(pose, dict) and isinstance(pose.get("position"), list):
        pose = dict(pose)
        pose["position"] = [c * k if isinstance(c, (int, float)) and not isinstance(c, bool) else c
                            for c in pose["position"]]
        out["pose"] = pose
    params = p.get("parameters")
    if isinstance(params, dict):
        params = dict(params)
        for key in ("scale", "radius"):
            v = params.get(key)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                params[key] = v * k
            elif isinstance(v, list):
                params[key] = [c * k if isinstance(c, (int, float)) and not isinstance(c, bool) else c
                               for c in v]
        out["parameters"] = params
    return out


def build_tree(facetons, groups, presets, where: str = "scene", root_name: str = "scene"):
    """Validate ``groups``/``presets`` entries against the facetons and build the tree.

    Raises :class:`SceneError` naming the entry and field: unknown member, an item in two
    groups, a cycle, a kernel outside its group, a bad preset kind or parameter, a name
    used twice."""
    from .groups import Group
    from .presets import preset_from_dict

    owner_of = {}          # name -> "facetons[i]" / "presets[i]" / "groups[i]"
    for i, f in enumerate(facetons):
        owner_of[f.name] = f"facetons[{i}]"
    preset_groups = {}
    for i, p in enumerate(presets):
        w = f"presets[{i}]"
        try:
            g = preset_from_dict(p, w)
        except ValueError as e:
            raise SceneError(f"{where}: {e}") from None
        for name in [g.name] + [f.name for f in g.children]:
            if name in owner_of:
                _fail(where, f"{w}.name", f"name {name!r} is already used by {owner_of[name]}")
            owner_of[name] = w
        preset_groups[g.name] = g
    entries = {}
    for i, g in enumerate(groups):
        w = f"groups[{i}]"
        _entry(g, where, w, ("name", "kernel", "members"))
        name = _name(g["name"], where, f"{w}.name")
        if name in owner_of:
            _fail(where, f"{w}.name", f"name {name!r} is already used by {owner_of[name]}")
        owner_of[name] = w
        members = g["members"]
        if not isinstance(members, list) or not members:
            _fail(where, f"{w}.members", "must be a non-empty list of names")
        if not isinstance(g["kernel"], str):
            _fail(where, f"{w}.kernel", f"must be a faceton name, got {json.dumps(g['kernel'])}")
        entries[name] = (i, g)
    parent = {}
    for name, (i, g) in entries.items():
        for j, m in enumerate(g["members"]):
            f = f"groups[{i}].members[{j}]"
            if not isinstance(m, str):
                _fail(where, f, f"must be a name, got {json.dumps(m)}")
            if m not in owner_of or owner_of[m].startswith("presets") and m not in preset_groups:
                hint = " (a preset's facetons belong to their preset)" if m in owner_of else ""
                _fail(where, f, f"unknown member {m!r}{hint}")
            if m == name:
                _fail(where, f, f"group {name!r} cannot contain itself")
            if m in parent:
                _fail(where, f, f"{m!r} is already a member of group {parent[m]!r}; "
                                f"an item belongs to at most one group")
            parent[m] = name
    # cycles: follow parents upwards from every group
    for name in entries:
        seen = [name]
        cur = name
        while cur in parent:
            cur = parent[cur]
            if cur in seen:
                i = entries[name][0]
                _fail(where, f"groups[{i}]", "cycle: " + " -> ".join(seen[seen.index(cur):] + [cur]))
            seen.append(cur)
    by_name = {f.name: f for f in facetons}
    built = {}

    def build(name):
        if name in built:
            return built[name]
        i, g = entries[name]
        kids = []
        for m in g["members"]:
            if m in entries:
                kids.append(build(m))
            elif m in preset_groups:
                kids.append(preset_groups[m])
            else:
                kids.append(by_name[m])
        try:
            node = Group(name, tuple(kids), g["kernel"])
        except ValueError as e:
            _fail(where, f"groups[{i}].kernel", str(e))
        built[name] = node
        return node

    top = []
    for f in facetons:
        if f.name not in parent:
            top.append(f)
    for p in presets:
        if p["name"] not in parent:
            top.append(preset_groups[p["name"]])
    for name in entries:
        if name not in parent:
            top.append(build(name))
    try:
        return Group(root_name, tuple(top), None)
    except ValueError as e:
        raise SceneError(f"{where}: {e}") from None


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
