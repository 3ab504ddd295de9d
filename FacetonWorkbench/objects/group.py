"""FacetonGroup and FacetonModel: the tree of facetons, and its shells.

Both are ``Part::FeaturePython`` objects with FreeCAD's GeoFeatureGroup extension, like
``App::Part``: their ``Group`` holds facetons and groups, and a member's placement is relative
to the group's, so moving a group moves its members. The model is the root (the building);
groups nest inside it and inside each other.

Recompute (``execute``) hands the subtree to the bounding kernel and stores the result:

- ``Shape``: the Part shell of the mesh (one shell per connected component; a compound when
  there are several), in the object's own frame, so FreeCAD places it with ``Placement``;
- ``FaceFacetons``: per face of ``Shape`` (``Face1`` is index 0) the ``Name`` of the
  faceton that owns it. This is the face -> faceton map; it is a saved property, so it
  survives save and reopen (:func:`faceton_of_face` resolves it);
- ``OpenEdges``, ``BoxFaces``, ``Closed``, ``Volume``: diagnostics of the mesh.

FreeCAD's dependency graph does the rest: a moved faceton touches itself, and every group
above it recomputes. ``execute`` creates no objects and calls no ``recompute``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

import FreeCAD
import Part  # noqa: F401  (loads the Part module: the proxies are Part::FeaturePython objects)

from .. import bounding
from .. import shapes
from .common import GROUP, MODEL, add_property, global_placement, is_faceton, is_group, root_model
from .faceton import point_normal


@dataclass
class Node:
    """The kernel's view of a group: its name, its children (facetons or nodes), its kernel."""

    name: str
    children: list = field(default_factory=list)
    kernel: Optional[str] = None


PRESET_PARAMETERS = ("Scale", "Radius", "Segments", "Sweep")


def preset_parameters(obj) -> dict:
    """The generator parameters of a predefined group, from its properties."""
    from ..bounding import presets

    kind = obj.Preset
    out = {}
    for prop in presets.PARAMETERS[kind]:
        name = prop.capitalize()
        if name not in obj.PropertiesList:
            continue
        value = getattr(obj, name)
        if name == "Scale":
            out["scale"] = [float(value.x), float(value.y), float(value.z)]
        elif name == "Segments":
            out["segments"] = int(value)
        else:
            out[prop] = float(value)
    return out


def preset_local(obj):
    """The predefined group's facetons in the group's own frame: (points, normals, kernel k)."""
    from ..bounding import presets

    g = presets.make_preset(obj.Preset, obj.Name, None, **preset_parameters(obj))
    k = int(g.kernel.rsplit(".", 1)[1])
    return [f.point for f in g.children], [f.normal for f in g.children], k


def _preset_node(obj) -> Node:
    """A predefined group's node: its facetons generated from its parameters.

    The parameters are the truth: the member Faceton objects are the handles that
    ``make.update_preset`` keeps in step with them, and they lend their Names to the
    generated facetons (so the face map points at them) while their number matches.
    """
    points, normals, k = preset_local(obj)
    pl = global_placement(obj)
    members = [c for c in obj.Group if is_faceton(c)]
    if len(members) == len(points):
        names = [m.Name for m in members]
    else:
        names = [f"{obj.Name}.{i}" for i in range(len(points))]
    children = []
    for name, p, n in zip(names, points, normals):
        gp = pl.multVec(FreeCAD.Vector(*p))
        gn = pl.Rotation.multVec(FreeCAD.Vector(*n))
        children.append(bounding.Faceton(name, (gp.x, gp.y, gp.z), (gn.x, gn.y, gn.z)))
    return Node(obj.Name, children, names[k])


def is_preset(obj) -> bool:
    return bool(getattr(obj, "Preset", ""))


_Z = FreeCAD.Vector(0, 0, 1)


def _placement_chain(obj) -> list:
    """The Placements that take a member of ``obj`` into document coordinates, innermost
    first: ``obj``'s own, then those of the GeoFeatureGroups above it (the walk of
    :func:`.common.global_placement`)."""
    chain = [obj.Placement]
    seen = {obj.Name}
    parent = obj.getParentGeoFeatureGroup()
    while parent is not None and parent.Name not in seen:
        seen.add(parent.Name)
        chain.append(parent.Placement)
        parent = parent.getParentGeoFeatureGroup()
    return chain


def tree_of(obj, _chain=None) -> Node:
    """The subtree under a group or model, with facetons in document coordinates.

    Called every frame of a drag preview, so the placements of the groups above are read
    once per group (``_chain``, innermost first), not walked again for every faceton; the
    products are taken in :func:`.common.global_placement`'s order, so the points and
    normals are bit for bit those of :func:`.faceton.point_normal`."""
    if is_preset(obj):
        return _preset_node(obj)
    chain = _placement_chain(obj) if _chain is None else _chain
    children = []
    for child in obj.Group:
        if is_faceton(child):
            if child.getParentGeoFeatureGroup() is obj:
                pl = child.Placement
                for outer in chain:
                    pl = outer.multiply(pl)
                b = pl.Base
                n = pl.Rotation.multVec(_Z)
                children.append(bounding.Faceton(child.Name, (b.x, b.y, b.z), (n.x, n.y, n.z)))
            else:   # not placed by obj (never for a sane document): the general walk
                p, n = point_normal(child)
                children.append(bounding.Faceton(child.Name, p, n))
        elif is_group(child):
            sub = [child.Placement] + chain if child.getParentGeoFeatureGroup() is obj else None
            children.append(tree_of(child, sub))
    kernel = obj.Kernel.Name if getattr(obj, "Kernel", None) is not None else None
    return Node(obj.Name, children, kernel)


def flatten(node) -> List["bounding.Faceton"]:
    out = []
    for c in node.children:
        out.extend(flatten(c) if isinstance(c, Node) else [c])
    return out


def _first_faceton(node: Node) -> Optional[str]:
    for c in node.children:
        name = _first_faceton(c) if isinstance(c, Node) else c.name
        if name:
            return name
    return None


def kernel_tree(node: Node, root: bool = True):
    """``node`` as the kernel's :class:`bounding.Group` (None for an empty subgroup).

    A subgroup without a Kernel link (cleared by the user) takes the first faceton of its
    subtree, in tree order, as its kernel; empty subgroups are left out.
    """
    children = []
    for c in node.children:
        if isinstance(c, Node):
            sub = kernel_tree(c, root=False)
            if sub is not None:
                children.append(sub)
        else:
            children.append(c)
    if not children and not root:
        return None
    kernel = node.kernel
    if not root and kernel is None:
        kernel = _first_faceton(node)
    return bounding.Group(node.name, tuple(children), kernel)


def bound_tree(node: Node, ground: float, margin: float | None = None) -> "bounding.Mesh":
    """The one place where the document's tree is handed to the kernel (paper 5.2).

    ``margin``: how far the scene box reaches beyond the faceton points (mm); None or 0
    lets the kernel choose (the points' bounding-box diagonal)."""
    return bounding.bound(kernel_tree(node), ground=ground, margin=margin or None)


def _local_mesh(mesh, placement):
    """``mesh`` with its vertices expressed in the frame of ``placement``."""
    if placement.isIdentity():
        return mesh
    m = placement.inverse().toMatrix()
    a = np.array([[m.A11, m.A12, m.A13, m.A14], [m.A21, m.A22, m.A23, m.A24],
                  [m.A31, m.A32, m.A33, m.A34]])
    v = mesh.vertices @ a[:, :3].T + a[:, 3]
    return bounding.Mesh(v, mesh.faces, mesh.owners, mesh.box_faces, mesh.edge_sources,
                         mesh.empty)


class FacetonGroup:
    """Proxy of faceton groups (custom groups; predefined groups add their parameters)."""

    Type = GROUP

    def __init__(self, obj):
        obj.Proxy = self
        self.Type = self.__class__.Type
        obj.addExtension("App::GeoFeatureGroupExtensionPython")
        self.set_properties(obj)

    def set_properties(self, obj):
        add_property(obj, "App::PropertyLinkChild", "Kernel", "Group",
                     "The member faceton that is the group's handle (the paper's kernel)")
        add_property(obj, "App::PropertyString", "Preset", "Group",
                     "Kind of predefined group (dual, triple_beam, triple_corner, quad_pillar, "
                     "cylinder); empty for a custom group", read_only=True)
        if getattr(obj, "Preset", ""):
            self.set_preset_properties(obj)
        add_property(obj, "App::PropertyStringList", "FaceFacetons", "Result",
                     "Per face of Shape (Face1 first): Name of the faceton that owns it",
                     read_only=True)
        add_property(obj, "App::PropertyInteger", "OpenEdges", "Result",
                     "Edges of the mesh used by one face only", read_only=True)
        add_property(obj, "App::PropertyInteger", "BoxFaces", "Result",
                     "Faces still reaching the scene box (not bounded yet)", read_only=True)
        add_property(obj, "App::PropertyBool", "Closed", "Result",
                     "Every shell of the mesh is closed", read_only=True)
        add_property(obj, "App::PropertyFloat", "Volume", "Result",
                     "Total volume of the closed shells, mm^3", read_only=True)

    def set_preset_properties(self, obj):
        """The generator's parameters, for predefined groups only (see bounding.presets)."""
        from ..bounding import presets

        kind = obj.Preset
        allowed = presets.PARAMETERS[kind]
        s = presets.DEFAULTS["scale"]
        add_property(obj, "App::PropertyVector", "Scale", "Preset",
                     "Nominal size of the feature along local x, y, z (mm)",
                     FreeCAD.Vector(s, s, s))
        add_property(obj, "App::PropertyLength", "Radius", "Preset",
                     "Cylinder radius; for other kinds the radius of the member disks (mm)",
                     presets.CYLINDER_RADIUS if kind == "cylinder" else presets.DEFAULTS["radius"])
        add_property(obj, "App::PropertyInteger", "Segments", "Preset",
                     "Number of facetons approximating the cylinder (3 to 256)",
                     presets.DEFAULTS["segments"])
        if "segments" not in allowed:
            obj.setEditorMode("Segments", 1)
        if "sweep" in allowed:
            add_property(obj, "App::PropertyAngle", "Sweep", "Preset",
                         "Angle the cylinder's facetons cover, centred on local +x (degrees)",
                         presets.DEFAULTS["sweep"])

    def onDocumentRestored(self, obj):
        self.Type = self.__class__.Type
        self.set_properties(obj)

    def ground(self, obj) -> float:
        model = root_model(obj)
        return float(model.Ground) if model is not None else 0.0

    def margin(self, obj) -> float | None:
        model = root_model(obj)
        return model.Proxy.margin(model) if model is not None and model is not obj else None

    def execute(self, obj):
        t0 = time.perf_counter()
        mesh = bound_tree(tree_of(obj), self.ground(obj), self.margin(obj))
        t1 = time.perf_counter()
        built = shapes.mesh_to_shape(_local_mesh(mesh, global_placement(obj)))
        t2 = time.perf_counter()
        # transient (not saved): the mesh in document coordinates and the last timings
        self.mesh = mesh
        self.timings_ms = {"kernel": 1000 * (t1 - t0), "shapes": 1000 * (t2 - t1)}
        obj.Shape = built.shape
        obj.FaceFacetons = built.owners
        obj.OpenEdges = int(len(mesh.open_edges))
        obj.BoxFaces = int(len(mesh.box_faces))
        shells = mesh.shells
        obj.Closed = bool(shells) and all(s.closed for s in shells)
        obj.Volume = float(sum(s.volume for s in shells if s.closed))

    def onChanged(self, obj, prop):
        pass

    def dumps(self):
        return {"Type": self.Type}

    def loads(self, state):
        if isinstance(state, dict) and state.get("Type"):
            self.Type = state["Type"]
        return None

    __getstate__ = dumps

    def __setstate__(self, state):
        self.loads(state)


class FacetonModel(FacetonGroup):
    """Proxy of the root object: the building. Its Shape is the model's shell."""

    Type = MODEL

    def set_properties(self, obj):
        super().set_properties(obj)
        add_property(obj, "App::PropertyDistance", "Ground", "Model",
                     "Height of the ground plane (mm); faces are clipped to z >= Ground", 0.0)
        add_property(obj, "App::PropertyDistance", "Margin", "Model",
                     "How far the scene box reaches beyond the faceton points (mm); "
                     "0 = automatic (the diagonal of the points' bounding box)", 0.0)

    def ground(self, obj) -> float:
        return float(obj.Ground)

    def margin(self, obj) -> float | None:
        value = float(getattr(obj, "Margin", 0.0))
        return value if value > 0 else None


def mesh_of(obj) -> "bounding.Mesh":
    """The mesh of a group or model in document coordinates, as its Shape shows it.

    Uses the mesh of the last recompute when the document has nothing touched; otherwise
    (or after reopening a file, when the proxies hold no mesh) bounds the tree afresh,
    without touching the document.
    """
    proxy = obj.Proxy
    mesh = getattr(proxy, "mesh", None)
    # getStatusString(), not State: a Faceton's own "State" property hides FreeCAD's list
    stale = any(not o.isValid() or o.getStatusString() == "Touched"
                for o in obj.Document.Objects)
    if mesh is None or stale:
        mesh = bound_tree(tree_of(obj), proxy.ground(obj), proxy.margin(obj))
    return mesh


def faceton_of_face(obj, face):
    """The faceton object owning ``face`` of ``obj.Shape`` ("Face3", or the index 2)."""
    if isinstance(face, str):
        if not face.startswith("Face"):
            raise ValueError(f"{obj.Name}: {face!r} is not a face name")
        index = int(face[4:]) - 1
    else:
        index = int(face)
    names = obj.FaceFacetons
    if not 0 <= index < len(names):
        raise IndexError(f"{obj.Name}: no face {index + 1} (the shape has {len(names)})")
    return obj.Document.getObject(names[index])
