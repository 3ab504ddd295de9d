"""Helpers shared by the proxies: idempotent properties, roles, the tree walk."""

from __future__ import annotations

import FreeCAD

#: proxy Type strings, saved with the proxies (dumps/loads) and used to recognise objects
FACETON = "Faceton"
GROUP = "FacetonGroup"
MODEL = "FacetonModel"


def add_property(obj, type_, name, group, doc, default=None, read_only=False, hidden=False):
    """Add ``name`` to ``obj`` unless it is there (SheetMetal's idiom).

    Called from both ``__init__`` and ``onDocumentRestored``, so files written by an older
    version gain the properties a newer one introduced, with their defaults.
    """
    if name in obj.PropertiesList:
        return False
    obj.addProperty(type_, name, group, doc)
    if default is not None:
        setattr(obj, name, default)
    mode = (1 if read_only else 0) | (2 if hidden else 0)
    if mode:
        obj.setEditorMode(name, mode)
    return True


def role(obj):
    """The proxy Type of ``obj`` ("Faceton", "FacetonGroup", "FacetonModel") or None."""
    proxy = getattr(obj, "Proxy", None)
    return getattr(proxy, "Type", None)


def is_faceton(obj):
    return role(obj) == FACETON


def is_group(obj):
    """True for groups and for the model (the model is the root group)."""
    return role(obj) in (GROUP, MODEL)


def is_model(obj):
    return role(obj) == MODEL


def parent_of(obj):
    """The FacetonGroup/FacetonModel whose Group holds ``obj``, or None."""
    for o in obj.InList:
        if is_group(o) and obj in o.Group:
            return o
    return None


def root_model(obj):
    """The FacetonModel above ``obj`` (``obj`` itself if it is one), or None."""
    seen = set()
    while obj is not None and obj.Name not in seen:
        if is_model(obj):
            return obj
        seen.add(obj.Name)
        obj = parent_of(obj)
    return None


def global_placement(obj) -> "FreeCAD.Placement":
    """``obj``'s placement in document coordinates (the placements of its groups applied).

    Computed along ``getParentGeoFeatureGroup()`` because FreeCAD's own
    ``getGlobalPlacement()`` refuses to run while a parent group is recomputing.
    """
    pl = FreeCAD.Placement(obj.Placement)
    parent = obj.getParentGeoFeatureGroup()
    seen = set()
    while parent is not None and parent.Name not in seen:
        seen.add(parent.Name)
        pl = parent.Placement.multiply(pl)
        parent = parent.getParentGeoFeatureGroup()
    return pl


def adopt(parent, obj):
    """Put ``obj`` into ``parent`` (None: the document top level) keeping its placement in
    document coordinates."""
    glob = global_placement(obj)
    old = parent_of(obj)
    if old is not None:
        old.removeObject(obj)
    for o in obj.InList:  # other GeoFeatureGroups (App::Part ...) must let go too
        if o.hasExtension("App::GeoFeatureGroupExtension") and obj in getattr(o, "Group", []):
            o.removeObject(obj)
    if parent is not None:
        parent.addObject(obj)
        obj.Placement = global_placement(parent).inverse().multiply(glob)
    else:
        obj.Placement = glob


def release_members(grp) -> list:
    """Move ``grp``'s members up to its parent (the document top level when it has none),
    each keeping where it is in the document. Returns the members moved."""
    parent = parent_of(grp)
    members = list(grp.Group)
    for m in members:
        adopt(parent, m)
    return members

