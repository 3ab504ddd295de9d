"""Solids, BIM objects and exchange files: solids -> Arch -> IFC, and STEP.

- :func:`make_solids`: one ``Part::Feature`` solid per closed shell of a model, in one undo
  transaction; an open model raises :class:`~FacetonWorkbench.shapes.OpenShellError` naming
  the facetons with open edges, before anything is created.
- :func:`make_bim`: those solids as Arch components of the chosen IfcType (default
  "Building Element Proxy") inside a Site / Building / Building Storey hierarchy.
- :func:`export_ifc` (FreeCAD's own exporter, ifcopenshell underneath) and :func:`export_step`
  write through a temporary file in the destination folder and a rename, so a failed export
  never leaves a partial file.
- :func:`read_ifc` and :func:`read_step` read the files back (ifcopenshell's geometry
  engine, FreeCAD's STEP reader) for checks: element classes, names and volumes in mm^3.

Arch and importIFC are imported when first needed: they are heavy, and the core objects
must not depend on them.
"""

from __future__ import annotations

import os
import tempfile
from typing import Iterable, List, Optional, Sequence

import FreeCAD
import Part

from . import shapes
from .make import transaction
from .objects.common import is_model
from .objects.group import mesh_of

DEFAULT_IFC_TYPE = "Building Element Proxy"

__all__ = ["make_solids", "make_bim", "export_ifc", "export_step", "read_ifc", "read_step",
           "ifc_types", "DEFAULT_IFC_TYPE"]


def ifc_types() -> List[str]:
    """The IfcType names Arch accepts (e.g. "Building Element Proxy", "Wall", "Roof")."""
    import ArchIFC
    return list(ArchIFC.IfcTypes)


def model_solids(model) -> List["Part.Solid"]:
    """Solids of the model's closed shells (no document change); raises OpenShellError."""
    if not is_model(model):
        raise TypeError(f"{model.Name!r} is not a faceton model")
    return shapes.mesh_to_solids(mesh_of(model))


def make_solids(model, name: str = "Solid") -> list:
    """One ``Part::Feature`` per closed shell of ``model``, in one transaction."""
    solids = model_solids(model)  # raises before anything is created
    doc = model.Document
    out = []
    with transaction(doc, "Faceton model to solids"):
        for i, solid in enumerate(solids):
            obj = doc.addObject("Part::Feature", name)
            obj.Label = f"{model.Label} {name} {i + 1}" if len(solids) > 1 else f"{model.Label} {name}"
            obj.Shape = solid
            out.append(obj)
    return out


def make_bim(model, ifc_type: str = DEFAULT_IFC_TYPE, site: str = "Site",
             building: Optional[str] = None, storey: str = "Ground floor") -> "FreeCAD.DocumentObject":
    """Arch components of ``model``'s solids inside Site/Building/Storey; returns the site.

    ``ifc_type`` is one of :func:`ifc_types`; a wrong one raises ValueError before anything
    is created, as does an open model (OpenShellError).
    """
    import Arch

    if ifc_type not in ifc_types():
        close = [t for t in ifc_types() if ifc_type.lower() in t.lower()][:5]
        hint = f" (did you mean {', '.join(close)}?)" if close else ""
        raise ValueError(f"unknown IfcType {ifc_type!r}{hint}")
    solids = model_solids(model)
    doc = model.Document
    FreeCAD.setActiveDocument(doc.Name)
    with transaction(doc, "Faceton model to BIM"):
        parts = []
        for i, solid in enumerate(solids):
            base = doc.addObject("Part::Feature", "Mass")
            base.Shape = solid
            label = model.Label if len(solids) == 1 else f"{model.Label} {i + 1}"
            comp = Arch.makeComponent(base, name=label)
            comp.IfcType = ifc_type
            parts.append(comp)
        floor = Arch.makeFloor(parts, name=storey)
        bld = Arch.makeBuilding([floor], name=building or model.Label)
        st = Arch.makeSite([bld], name=site)
        doc.recompute()
    return st


def _atomic(path: str, write, suffix: str):
    """Run ``write(tmp)`` on a temporary file next to ``path`` and rename it into place."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=suffix, dir=folder)
    os.close(fd)
    try:
        write(tmp)
        if not os.path.getsize(tmp):
            raise RuntimeError(f"{os.path.basename(path)}: exporter wrote nothing")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def export_ifc(objects: Sequence, path: str) -> None:
    """Write ``objects`` (e.g. the site from :func:`make_bim`) to ``path`` with FreeCAD's
    IFC exporter."""
    import exportIFC

    _atomic(path, lambda tmp: exportIFC.export(list(objects), tmp), ".ifc")


def export_step(shapes_or_objects: Iterable, path: str) -> None:
    """Write solids (Part shapes or objects with a Shape) to a STEP file."""
    items = [s if isinstance(s, Part.Shape) else s.Shape for s in shapes_or_objects]
    if not items:
        raise ValueError(f"{os.path.basename(path)}: nothing to export")
    compound = items[0] if len(items) == 1 else Part.Compound(items)
    _atomic(path, compound.exportStep, ".step")


def read_ifc(path: str) -> List[dict]:
    """The building elements of an IFC file: ``{"class", "name", "volume"}`` (volume mm^3).

    Geometry comes from ifcopenshell's own engine (``ifcopenshell.geom``), which converts the
    file's length unit to metres; the volume is that of the closed triangulation.
    """
    import numpy as np
    import ifcopenshell
    import ifcopenshell.geom

    f = ifcopenshell.open(path)
    settings = ifcopenshell.geom.settings()
    out = []
    for e in f.by_type("IfcElement"):
        if e.is_a("IfcOpeningElement") or e.Representation is None:
            continue
        geom = ifcopenshell.geom.create_shape(settings, e).geometry
        v = np.asarray(geom.verts, dtype=float).reshape(-1, 3)
        t = np.asarray(geom.faces, dtype=np.int64).reshape(-1, 3)
        vol_m3 = float(np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum()) / 6
        out.append({"class": e.is_a(), "name": e.Name, "volume": abs(vol_m3) * 1e9})
    return out


def read_step(path: str) -> List[float]:
    """Volumes (mm^3) of the solids in a STEP file, read back by FreeCAD."""
    shape = Part.read(path)
    return [s.Volume for s in shape.Solids]
