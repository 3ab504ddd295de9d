"""The Faceton feature: an oriented point whose Placement is its pose.

The faceton's point is ``Placement.Base`` and its normal ``Placement.Rotation * Z``, both in
document coordinates once the placements of the groups above it are applied (FreeCAD's
GeoFeatureGroup semantics: moving a group moves its members). Its own Shape is the visual
disk (radius ``Radius``) on its plane, built in its local frame, so a Placement-only change
costs nothing here; the shells are computed by the groups and the model above it.
"""

from __future__ import annotations

import FreeCAD
import Part

from .common import FACETON, add_property, global_placement

STATES = ["Placed", "Active"]


class Faceton:
    """Proxy of ``Part::FeaturePython`` faceton objects."""

    Type = FACETON

    def __init__(self, obj):
        obj.Proxy = self
        self.Type = FACETON
        self.set_properties(obj)

    def set_properties(self, obj):
        add_property(obj, "App::PropertyLength", "Radius", "Faceton",
                     "Radius of the disk that shows the faceton (display only)", 500.0)
        add_property(obj, "App::PropertyEnumeration", "State", "Faceton",
                     "Placed, or Active (the faceton a device is moving)")
        if not obj.State:
            obj.State = STATES
            obj.State = "Placed"

    def onDocumentRestored(self, obj):
        self.Type = FACETON
        self.set_properties(obj)

    def execute(self, obj):
        r = float(obj.Radius)
        if r <= 0:
            obj.Shape = Part.Shape()
            return
        built = getattr(self, "_disk_radius", None)
        if built == r and not obj.Shape.isNull():
            return  # Placement-only change: Part::Feature moves the shape by itself
        circle = Part.Circle(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), r)
        obj.Shape = Part.Face(Part.Wire([Part.Edge(circle)]))
        self._disk_radius = r

    def onChanged(self, obj, prop):
        pass

    # FreeCAD >= 0.21 (Python 3.11) calls dumps/loads, 0.20 __getstate__/__setstate__.
    def dumps(self):
        return {"Type": self.Type}

    def loads(self, state):
        self.Type = (state or {}).get("Type", FACETON) if isinstance(state, dict) else FACETON
        return None

    __getstate__ = dumps

    def __setstate__(self, state):
        self.loads(state)


def point_normal(obj):
    """(point, normal) of a faceton object in document coordinates, as tuples."""
    pl = global_placement(obj)
    p = pl.Base
    n = pl.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
    return (p.x, p.y, p.z), (n.x, n.y, n.z)


def placement_for(point, normal):
    """A Placement whose Base is ``point`` and whose rotation takes +Z onto ``normal``."""
    n = FreeCAD.Vector(*normal)
    if n.Length == 0:
        raise ValueError(f"normal is zero: {tuple(normal)!r}")
    n.normalize()
    rot = FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), n)
    return FreeCAD.Placement(FreeCAD.Vector(*point), rot)
