"""Document <-> scene file, both ways.

Loading (:func:`model_from_scene`) validates the whole scene first (``Scene.tree()``: every
faceton, preset and group, with a :class:`SceneError` naming the file and field), then makes,
in one undo transaction, a FacetonModel with

- one Faceton per scene faceton (the scene's name becomes its ``Label``; FreeCAD picks the
  object ``Name``, which the face map and the kernel use);
- one predefined FacetonGroup per preset (``make_preset``: its parameters as properties, its
  members labelled ``<preset>.<k>`` as in the scene format);
- one custom FacetonGroup per group (``make_group``), nested as in the file, with its kernel.

Exporting (:func:`scene_from_model`) walks the model's tree and writes facetons at their
document-coordinate poses, presets with their pose and parameters, and groups with their
members and kernel, all named by Label (made unique when two Labels collide).
"""

from __future__ import annotations

import os
from typing import Dict, List

import FreeCAD

from .bounding.scene import Scene, SceneError, load_scene, save_scene
from .make import make_faceton, make_group, make_model, make_preset, transaction
from .objects.common import global_placement, is_faceton, is_group, is_model
from .objects.faceton import point_normal
from .objects.group import is_preset, preset_parameters

__all__ = ["model_from_scene", "scene_from_model", "open_scene", "export_scene", "SceneError"]


def _placement_of_pose(pose) -> "FreeCAD.Placement":
    R, t = pose.rotation, pose.position
    m = FreeCAD.Matrix(R[0][0], R[0][1], R[0][2], t[0],
                       R[1][0], R[1][1], R[1][2], t[1],
                       R[2][0], R[2][1], R[2][2], t[2],
                       0, 0, 0, 1)
    return FreeCAD.Placement(m)


def model_from_scene(scene: Scene, doc=None, name: str = "Building", where: str = "scene"):
    """Build a FacetonModel holding the scene's tree; returns the model (not recomputed)."""
    from .bounding import Faceton
    from .bounding.transform import pose_from_dict

    try:
        tree = scene.tree(name)
    except SceneError as e:
        msg = str(e)
        raise SceneError(msg.replace("scene: ", f"{where}: ", 1) if msg.startswith("scene: ")
                         else msg) from None
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument(name)
    raw_presets = {p["name"]: p for p in scene.presets}
    with transaction(doc, "Load faceton scene"):
        model = make_model(name=name, ground=scene.ground, doc=doc)
        facetons: Dict[str, object] = {}  # scene faceton name -> object

        def build(node, parent):
            if isinstance(node, Faceton):
                obj = make_faceton(node.point, node.normal, parent=parent, label=node.name)
                facetons[node.name] = obj
                return obj
            if node.preset is not None:
                raw = raw_presets[node.name]
                pose = pose_from_dict(raw["pose"]) if "pose" in raw else None
                params = dict(raw.get("parameters", {}))
                obj = make_preset(node.preset["kind"], None, None, parent=parent,
                                  placement=_placement_of_pose(pose) if pose else
                                  FreeCAD.Placement(), label=node.name, **params)
                for m in obj.Group:
                    facetons[m.Label] = m
                return obj
            members = [build(c, parent) for c in node.children]
            return make_group(members, kernel=facetons[node.kernel], parent=parent,
                              label=node.name)

        for child in tree.children:
            build(child, model)
    return model


def open_scene(path: str, doc=None):
    """Load a scene file into ``doc`` (default: a new document named after the file)."""
    scene = load_scene(path)
    stem = os.path.splitext(os.path.basename(path))[0]
    if doc is None:
        doc = FreeCAD.newDocument(_doc_name(stem))
    return model_from_scene(scene, doc, where=os.path.basename(path))


def _doc_name(stem: str) -> str:
    clean = "".join(c if c.isalnum() else "_" for c in stem) or "Scene"
    return clean if not clean[0].isdigit() else "_" + clean


def facetons_of(obj) -> List:
    """Every faceton object below ``obj`` (depth first, in tree order)."""
    out = []
    for child in obj.Group:
        if is_faceton(child):
            out.append(child)
        elif is_group(child):
            out.extend(facetons_of(child))
    return out


def _round(v, digits: int = 9):
    """Drop the last bits of rotation round-off (e.g. 6.1e-17 for 0) so files diff cleanly."""
    return tuple(0.0 if abs(c) < 1e-12 else round(c, digits) for c in v)


def scene_from_model(model) -> Scene:
    """The model's tree as a :class:`Scene` (document coordinates, Labels as names)."""
    from .bounding import Faceton

    if not is_model(model):
        raise TypeError(f"{model.Name!r} is not a faceton model")
    used = set()
    names: Dict[str, str] = {}

    def name_of(obj):
        if obj.Name not in names:
            n = obj.Label or obj.Name
            if n in used:
                n = f"{n}#{obj.Name}"
            used.add(n)
            names[obj.Name] = n
        return names[obj.Name]

    facetons, presets, groups = [], [], []

    def walk(obj) -> str:
        if is_faceton(obj):
            p, n = point_normal(obj)
            facetons.append(Faceton(name_of(obj), _round(p), _round(n)))
            return name_of(obj)
        if is_preset(obj):
            pl = global_placement(obj)
            q = pl.Rotation.Q
            pname = name_of(obj)
            for i, m in enumerate(c for c in obj.Group if is_faceton(c)):
                names[m.Name] = f"{pname}.{i}"
            params = preset_parameters(obj)
            if "scale" in params and len(set(params["scale"])) == 1:
                params["scale"] = params["scale"][0]
            presets.append({"kind": obj.Preset, "name": pname,
                            "pose": {"position": list(_round(pl.Base)),
                                     "rotation": {"quaternion": list(_round(q))}},
                            "parameters": params})
            return pname
        members = [walk(c) for c in obj.Group if is_faceton(c) or is_group(c)]
        if is_model(obj):
            return obj.Name
        if not members:
            return ""
        kernel = obj.Kernel
        entry = {"name": name_of(obj), "kernel": names.get(kernel.Name, "") if kernel else "",
                 "members": [m for m in members if m]}
        if not entry["kernel"]:
            entry["kernel"] = next(n for n in _facetons_named(obj, names))
        groups.append(entry)
        return entry["name"]

    walk(model)
    return Scene(facetons=facetons, ground=float(model.Ground), units="mm",
                 groups=groups, presets=presets)


def _facetons_named(obj, names):
    for f in facetons_of(obj):
        if f.Name in names:
            yield names[f.Name]


def export_scene(model, path: str) -> Scene:
    """Write the model as a scene file (atomically); returns the scene written."""
    scene = scene_from_model(model)
    save_scene(scene, path)
    return scene
