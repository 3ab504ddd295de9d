"""The one seam between the GUI and the document layer's predefined groups (paper 4.1).

Predefined groups are made and regenerated App side (``make.py``); the GUI only names them,
asks for their parameters and calls these functions. Everything the GUI needs from that
layer for presets is here, so that a change of name there is a change of one line here.

Relied on (``FacetonWorkbench.make`` and ``bounding.presets``):

* ``make.make_preset(kind, point, normal, parent=None, scale=, radius=, segments=, sweep=)``
  -> the new group (a FacetonGroup with ``Preset`` = kind and its parameter properties);
* ``make.update_preset(group, scale=, radius=, segments=, sweep=)`` -> regenerates members;
* ``bounding.presets.PARAMETERS[kind]``: which parameters a kind takes;
* the group's properties ``Preset``, ``Scale`` (Vector, mm), ``Radius``, ``Segments``,
  ``Sweep``.
"""

from __future__ import annotations

from .common import QT_TRANSLATE_NOOP

#: (kind, command suffix, menu text, tooltip) for every predefined group of the paper
PRESETS = (
    ("dual", "Dual", QT_TRANSLATE_NOOP("Faceton_AddDual", "Dual group"),
     QT_TRANSLATE_NOOP("Faceton_AddDual", "Two perpendicular facetons: a two-sided beam")),
    ("triple_beam", "TripleBeam", QT_TRANSLATE_NOOP("Faceton_AddTripleBeam", "Triple beam"),
     QT_TRANSLATE_NOOP("Faceton_AddTripleBeam", "Three facetons: a three-sided beam")),
    ("triple_corner", "TripleCorner", QT_TRANSLATE_NOOP("Faceton_AddTripleCorner",
                                                         "Triple corner"),
     QT_TRANSLATE_NOOP("Faceton_AddTripleCorner", "Three mutually perpendicular facetons: "
                       "a corner")),
    ("quad_pillar", "QuadPillar", QT_TRANSLATE_NOOP("Faceton_AddQuadPillar", "Quad pillar"),
     QT_TRANSLATE_NOOP("Faceton_AddQuadPillar", "Four facetons round a square: a pillar")),
    ("cylinder", "Cylinder", QT_TRANSLATE_NOOP("Faceton_AddCylinder", "Cylinder group"),
     QT_TRANSLATE_NOOP("Faceton_AddCylinder", "Facetons round a circle: a rounded pillar or "
                       "a curved roof")),
)

def parameters(kind: str):
    """The parameter names (``scale``, ``radius``, ``segments``, ``sweep``) of ``kind``."""
    from ..bounding import presets
    return tuple(presets.PARAMETERS[kind])


def available() -> bool:
    from .. import make
    return callable(getattr(make, "make_preset", None))


def missing_message() -> str:
    return ("Facetons: predefined groups need FacetonWorkbench.make.make_preset, which this "
            "version of the document layer does not have")


def make_preset(kind: str, point, normal, parent=None, **params):
    from .. import make
    fn = getattr(make, "make_preset", None)
    if fn is None:
        raise RuntimeError(missing_message())
    return fn(kind, point, normal, parent=parent, **params)


def is_preset(obj) -> bool:
    return bool(getattr(obj, "Preset", ""))


def update_preset(group, **params):
    """Set the parameters and regenerate the members (``make.update_preset`` when the
    document layer has it; otherwise the properties alone, for groups that regenerate
    themselves)."""
    from .. import make
    fn = getattr(make, "update_preset", None)
    if fn is not None:
        return fn(group, **params)
    for k, v in params.items():
        name = k[:1].upper() + k[1:]
        if name in group.PropertiesList:
            setattr(group, name, v)
    return group


def set_parameters(group, values: dict) -> None:
    """Write ``values`` (``scale`` [x, y, z] mm, ``radius``, ``segments``, ``sweep``) into
    the group's properties, changing only what differs."""
    import FreeCAD
    for key, prop in (("scale", "Scale"), ("radius", "Radius"), ("segments", "Segments"),
                      ("sweep", "Sweep")):
        if key not in values or prop not in group.PropertiesList:
            continue
        v = values[key]
        if key == "scale":
            v = FreeCAD.Vector(*v)
            if group.Scale.isEqual(v, 1e-9):
                continue
        elif key == "segments":
            v = int(v)
            if int(group.Segments) == v:
                continue
        else:
            cur = getattr(group, prop)
            if abs(float(getattr(cur, "Value", cur)) - float(v)) < 1e-12:
                continue
        setattr(group, prop, v)
