"""The scripting API: GUI-free ``make_*`` functions, as Draft's ``draftmake``.

Every function is one undo transaction (joined into the caller's when one is already open)
and leaves nothing behind when it fails: the transaction is aborted and any object it made
is removed. Points and normals are in document coordinates; a new object goes into
``parent`` (a FacetonModel or FacetonGroup), or, when ``parent`` is None, into the
document's model if it has exactly one, else to the top level of the document.

Under the GUI, each new object is handed to ``FacetonWorkbench.gui.attach_viewprovider``
(the seam for the GUI layer; absent until that layer exists).
"""

from __future__ import annotations

import contextlib
from typing import Iterable, Optional

import FreeCAD

from .objects.common import (adopt, global_placement, is_faceton, is_group, is_model,
                             parent_of)
from .objects.faceton import Faceton, placement_for
from .objects.group import FacetonGroup, FacetonModel

__all__ = ["make_model", "make_faceton", "make_group", "transaction", "models"]


_depth = {}  # document name -> nesting depth of transaction() blocks


@contextlib.contextmanager
def transaction(doc, name: str):
    """One undo step named ``name``; aborted (and its new objects removed) on error.

    Nested blocks (``make_faceton`` inside a scene load, say) join the outermost one, and so
    does a block run while the caller (a task panel, a device gesture) has a transaction
    open: ``FreeCAD.getActiveTransaction()`` reports it as soon as it is opened, whereas
    ``doc.HasPendingTransaction`` only turns true after its first change.
    """
    depth = _depth.get(doc.Name, 0)
    own = depth == 0 and FreeCAD.getActiveTransaction() is None
    before = {o.Name for o in doc.Objects}
    if own:
        doc.openTransaction(name)
    _depth[doc.Name] = depth + 1
    try:
        yield
    except BaseException:
        _depth[doc.Name] = depth
        if own:
            doc.abortTransaction()
        # With undo disabled (UndoMode 0, FreeCADCmd's default) abort restores nothing:
        # remove what this step created so that no half-made object stays.
        for n in [o.Name for o in doc.Objects if o.Name not in before]:
            if doc.getObject(n) is not None:
                doc.removeObject(n)
        raise
    else:
        _depth[doc.Name] = depth
        if own:
            doc.commitTransaction()


def _doc(doc=None, parent=None):
    if parent is not None:
        return parent.Document
    doc = doc or FreeCAD.ActiveDocument
    if doc is None:
        doc = FreeCAD.newDocument()
    return doc


def _attach_view(obj):
    if FreeCAD.GuiUp:
        try:
            from .gui import attach_viewprovider
        except ImportError:
            return
        attach_viewprovider(obj)


def models(doc):
    return [o for o in doc.Objects if is_model(o)]


def _default_parent(doc, parent):
    if parent is not None:
        if not is_group(parent):
            raise TypeError(f"parent {parent.Name!r} is not a faceton model or group")
        return parent
    found = models(doc)
    return found[0] if len(found) == 1 else None


def _subtree_facetons(items):
    out = []
    for m in items:
        if is_faceton(m):
            out.append(m)
        elif is_group(m):
            out.extend(_subtree_facetons(m.Group))
    return out


def make_model(name: str = "Building", ground: float = 0.0, doc=None):
    """The root object (the building) in ``doc`` (default: the active or a new document)."""
    doc = _doc(doc)
    with transaction(doc, "Make faceton model"):
        obj = doc.addObject("Part::FeaturePython", name)
        FacetonModel(obj)
        obj.Ground = ground
    _attach_view(obj)
    return obj


def make_faceton(point, normal, parent=None, name: str = "Faceton", label: Optional[str] = None,
                 radius: Optional[float] = None, doc=None):
    """A faceton at ``point`` facing ``normal`` (document coordinates), inside ``parent``."""
    doc = _doc(doc, parent)
    placement = placement_for(point, normal)
    with transaction(doc, "Make faceton"):
        parent = _default_parent(doc, parent)
        obj = doc.addObject("Part::FeaturePython", name)
        Faceton(obj)
        if label:
            obj.Label = label
        if radius is not None:
            obj.Radius = radius
        obj.Placement = placement
        adopt(parent, obj)
    _attach_view(obj)
    return obj


def make_group(members: Iterable, kernel=None, parent=None, name: str = "Group",
               label: Optional[str] = None, doc=None):
    """A custom group of existing facetons/groups, with ``kernel`` (a member faceton) as handle.

    ``kernel`` (a faceton among the members or inside a member group) defaults to the first
    faceton among ``members``. The group's Placement is the
    kernel's pose, so moving or rotating the group moves its members about the kernel, as the
    paper's users did with the kernel as a handle; members keep their place in the document.
    """
    members = list(members)
    if not members:
        raise ValueError("make_group: no members given")
    for m in members:
        if not (is_faceton(m) or (is_group(m) and not is_model(m))):
            raise TypeError(f"make_group: {m.Name!r} is neither a faceton nor a group")
    if kernel is None:
        kernel = next((m for m in members if is_faceton(m)), None)
    if kernel is not None and kernel not in _subtree_facetons(members):
        raise ValueError(f"make_group: kernel {kernel.Name!r} is not a faceton of the members")
    doc = _doc(doc, members[0])
    with transaction(doc, "Make faceton group"):
        if parent is None:
            parent = parent_of(members[0]) or _default_parent(doc, None)
        elif not is_group(parent):
            raise TypeError(f"parent {parent.Name!r} is not a faceton model or group")
        if any(m == parent for m in members):
            raise ValueError("make_group: a group cannot contain its parent")
        obj = doc.addObject("Part::FeaturePython", name)
        FacetonGroup(obj)
        if label:
            obj.Label = label
        adopt(parent, obj)
        if kernel is not None:
            pose = global_placement(kernel)
            obj.Placement = (global_placement(parent).inverse().multiply(pose)
                             if parent is not None else pose)
        for m in members:
            adopt(obj, m)
        obj.Kernel = kernel
    _attach_view(obj)
    return obj


# --------------------------------------------------------------------------------------
# predefined groups (paper 4.1)

_PRESET_LABELS = {"dual": "Dual", "triple_beam": "TripleBeam", "triple_corner": "TripleCorner",
                  "quad_pillar": "QuadPillar", "cylinder": "Cylinder"}


def _preset_kwargs(kind, scale=None, radius=None, segments=None, sweep=None):
    from .bounding import presets

    # Every kind takes scale and radius; segments and sweep shape the cylinder only and are
    # ignored for the other kinds (a panel may offer all parameters for every kind).
    given = {"scale": scale, "radius": radius, "segments": segments, "sweep": sweep}
    allowed = presets.PARAMETERS[kind]
    out = {k: v for k, v in given.items() if v is not None and k in allowed}
    if "scale" in out and not isinstance(out["scale"], (int, float)):
        out["scale"] = [float(c) for c in out["scale"]]
    return out


def _sync_preset_members(group):
    """Make the member facetons match the group's parameters (create, move or remove)."""
    from .objects.group import preset_local

    points, normals, k = preset_local(group)
    doc = group.Document
    members = [c for c in group.Group if is_faceton(c)]
    for extra in members[len(points):]:
        group.removeObject(extra)
        doc.removeObject(extra.Name)
    members = members[:len(points)]
    disk = float(group.Radius) if group.Preset != "cylinder" else None
    for i, (p, n) in enumerate(zip(points, normals)):
        if i < len(members):
            m = members[i]
        else:
            m = doc.addObject("Part::FeaturePython", "Faceton")
            Faceton(m)
            group.addObject(m)
            members.append(m)
            _attach_view(m)
        m.Label = f"{group.Label}.{i}"
        m.Placement = placement_for(p, n)  # in the group's frame
        if disk is not None:
            m.Radius = disk
    group.Kernel = members[k]
    return members


def make_preset(kind: str, point, normal, parent=None, scale=None, radius=None, segments=None,
                sweep=None, placement=None, label: Optional[str] = None, doc=None):
    """A predefined group (``dual``, ``triple_beam``, ``triple_corner``, ``quad_pillar``,
    ``cylinder``; see :mod:`FacetonWorkbench.bounding.presets`) posed at ``point`` with its
    local +Z along ``normal`` (or at ``placement``, a FreeCAD.Placement, when given).

    The group keeps its parameters as properties (Scale, Radius, Segments, Sweep); its
    member facetons are regenerated by :func:`update_preset`. Bad parameters raise
    ValueError before anything is created.
    """
    from .bounding import presets

    if kind not in presets.KINDS:
        raise ValueError(f"unknown preset kind {kind!r} (known: {', '.join(presets.KINDS)})")
    kwargs = _preset_kwargs(kind, scale, radius, segments, sweep)
    presets.make_preset(kind, "check", None, **kwargs)  # validate before creating anything
    pose = placement if placement is not None else placement_for(point, normal)
    doc = _doc(doc, parent)
    with transaction(doc, "Make predefined faceton group"):
        parent = _default_parent(doc, parent)
        obj = doc.addObject("Part::FeaturePython", _PRESET_LABELS[kind])
        FacetonGroup(obj)
        obj.Preset = kind
        obj.Proxy.set_preset_properties(obj)
        if label:
            obj.Label = label
        obj.Placement = pose
        adopt(parent, obj)
        _set_preset_parameters(obj, kwargs)
        _sync_preset_members(obj)
    _attach_view(obj)
    return obj


def _set_preset_parameters(obj, kwargs):
    if "scale" in kwargs:
        s = kwargs["scale"]
        obj.Scale = FreeCAD.Vector(*(s if isinstance(s, (list, tuple)) else (s, s, s)))
    if "radius" in kwargs:
        obj.Radius = float(kwargs["radius"])
    if "segments" in kwargs:
        obj.Segments = int(kwargs["segments"])
    if "sweep" in kwargs:
        obj.Sweep = float(kwargs["sweep"])


def update_preset(group, scale=None, radius=None, segments=None, sweep=None):
    """Change a predefined group's parameters and regenerate its member facetons (one undo
    step). With no arguments, brings the members in step with the current properties (e.g.
    after an edit in the property editor)."""
    from .bounding import presets
    from .objects.group import is_preset, preset_parameters

    if not is_preset(group):
        raise TypeError(f"{group.Name!r} is not a predefined faceton group")
    kwargs = _preset_kwargs(group.Preset, scale, radius, segments, sweep)
    merged = dict(preset_parameters(group), **kwargs)
    presets.make_preset(group.Preset, "check", None, **merged)  # validate first
    with transaction(group.Document, "Change predefined faceton group"):
        _set_preset_parameters(group, kwargs)
        _sync_preset_members(group)
    return group


__all__ += ["make_preset", "update_preset"]
