"""Document <-> scene file, both ways.

A scene file (``FacetonWorkbench.bounding.scene``) holds facetons by name with points and
normals in document coordinates. Loading it makes one FacetonModel with one Faceton per entry
(the scene's name becomes the faceton's ``Label``; FreeCAD picks the object ``Name``), in one
undo transaction; a bad scene raises :class:`SceneError` before any object is made.
Exporting walks the model's tree and writes every faceton at its document-coordinate pose,
named by its Label (made unique if two Labels collide).
"""

from __future__ import annotations

import os
from typing import Optional

import FreeCAD

from .bounding.scene import Scene, SceneError, load_scene, save_scene
from .make import make_faceton, make_model, transaction
from .objects.common import is_faceton, is_group, is_model
from .objects.faceton import point_normal

__all__ = ["model_from_scene", "scene_from_model", "open_scene", "export_scene", "SceneError"]


def model_from_scene(scene: Scene, doc=None, name: str = "Building", where: str = "scene"):
    """Build a FacetonModel holding the scene's facetons; returns the model (not recomputed)."""
    if scene.groups or scene.presets:
        # The scene format's groups belong to the groups issue; until the document layer
        # maps them, refuse rather than silently dropping part of the building.
        field_ = "groups" if scene.groups else "presets"
        raise SceneError(f"{where}: {field_}: not supported by this version of the "
                         f"document layer (facetons only)")
    doc = doc or FreeCAD.ActiveDocument or FreeCAD.newDocument(name)
    with transaction(doc, "Load faceton scene"):
        model = make_model(name=name, ground=scene.ground, doc=doc)
        for f in scene.facetons:
            make_faceton(f.point, f.normal, parent=model, label=f.name)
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


def facetons_of(obj):
    """Every faceton object below ``obj`` (depth first, in tree order)."""
    out = []
    for child in obj.Group:
        if is_faceton(child):
            out.append(child)
        elif is_group(child):
            out.extend(facetons_of(child))
    return out


def scene_from_model(model) -> Scene:
    """The model's facetons as a :class:`Scene` (document coordinates, Labels as names)."""
    from .bounding import Faceton

    if not is_model(model):
        raise TypeError(f"{model.Name!r} is not a faceton model")
    used = set()
    facetons = []
    for obj in facetons_of(model):
        name = obj.Label or obj.Name
        if name in used:
            name = f"{name}#{obj.Name}"
        used.add(name)
        p, n = point_normal(obj)
        facetons.append(Faceton(name, _round(p), _round(n)))
    return Scene(facetons=facetons, ground=float(model.Ground), units="mm")


def _round(v, digits: int = 9):
    """Drop the last bits of rotation round-off (e.g. 6.1e-17 for 0) so files diff cleanly."""
    return tuple(0.0 if abs(c) < 1e-12 else round(c, digits) for c in v)


def export_scene(model, path: str) -> Scene:
    """Write the model as a scene file (atomically); returns the scene written."""
    scene = scene_from_model(model)
    save_scene(scene, path)
    return scene
