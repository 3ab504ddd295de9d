"""Small shared pieces of the GUI layer: translation, resource paths, preferences."""

from __future__ import annotations

import os

import FreeCAD

#: The parameter group of the preference page (``Gui::Pref*`` widgets use ``prefPath``
#: ``Mod/FacetonWorkbench`` relative to ``BaseApp/Preferences``).
PARAM_PATH = "User parameter:BaseApp/Preferences/Mod/FacetonWorkbench"

_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RESOURCES = os.path.join(_ROOT, "resources")

translate = FreeCAD.Qt.translate
QT_TRANSLATE_NOOP = FreeCAD.Qt.QT_TRANSLATE_NOOP


def icon(name: str) -> str:
    """Absolute path of ``resources/icons/<name>.svg``."""
    return os.path.join(RESOURCES, "icons", name + ".svg")


def ui_file(name: str) -> str:
    return os.path.join(RESOURCES, "ui", name + ".ui")


def params():
    return FreeCAD.ParamGet(PARAM_PATH)


#: Defaults of every preference (name -> value); the .ui page shows the same defaults.
DEFAULTS = {
    "SourceKind": 0,          # index in SOURCE_KINDS
    "SourcePort": "",         # device node, serial port, host:port or session file
    "SourceFormat": "pose",   # line / datagram format for serial and udp
    "Sensitivity": 1.0,
    "DeadZone": 15,           # SpaceMouse raw counts
    "InvertAxes": "",         # e.g. "ty,rz"
    "DisableAxes": "",
    "RateHz": 60,
    "MotionScale": 1.0,       # device mm -> model mm
    "SnapEnabled": False,
    "SnapAngle": 15.0,        # degrees; 0 = off
    "SnapGrid": 100.0,        # mm; 0 = off
    "SnapCoplanar": True,
    "CoplanarAngle": 5.0,     # degrees
    "CoplanarDistance": 200.0,  # mm
    "SceneMargin": 0.0,       # mm; 0 = the kernel's automatic margin
}

SOURCE_KINDS = ("spacemouse", "serial", "udp", "replay")


def pref(name: str):
    """The stored value of preference ``name`` (typed as its default)."""
    default = DEFAULTS[name]
    p = params()
    if isinstance(default, bool):
        return p.GetBool(name, default)
    if isinstance(default, int):
        return p.GetInt(name, default)
    if isinstance(default, float):
        return p.GetFloat(name, default)
    return p.GetString(name, default)


def set_pref(name: str, value) -> None:
    default = DEFAULTS[name]
    p = params()
    if isinstance(default, bool):
        p.SetBool(name, bool(value))
    elif isinstance(default, int):
        p.SetInt(name, int(value))
    elif isinstance(default, float):
        p.SetFloat(name, float(value))
    else:
        p.SetString(name, str(value))


def source_url() -> str:
    """The device URL (``FacetonWorkbench.devices.open_source`` grammar) the preferences name."""
    import urllib.parse
    kind = SOURCE_KINDS[max(0, min(len(SOURCE_KINDS) - 1, pref("SourceKind")))]
    port = pref("SourcePort").strip()
    target = urllib.parse.quote(port, safe="/:[].-_~")
    opts = {}
    if kind == "spacemouse":
        opts["sensitivity"] = f"{pref('Sensitivity'):g}"
        opts["deadzone"] = f"{pref('DeadZone'):d}"
        for key, name in (("invert", "InvertAxes"), ("disable", "DisableAxes")):
            v = pref(name).replace(" ", "")
            if v:
                opts[key] = v
    elif kind in ("serial", "udp"):
        fmt = pref("SourceFormat").strip()
        if fmt:
            opts["format"] = fmt
        if pref("Sensitivity") != 1.0:
            opts["scale"] = f"{pref('Sensitivity'):g}"
    query = "&".join(f"{k}={urllib.parse.quote(v, safe=',')}" for k, v in opts.items())
    return f"{kind}:{target}" + (f"?{query}" if query else "")


def message(text: str) -> None:
    """A line in the report view (and the console)."""
    FreeCAD.Console.PrintMessage(text.rstrip("\n") + "\n")


def warning(text: str) -> None:
    FreeCAD.Console.PrintWarning(text.rstrip("\n") + "\n")


def error(text: str) -> None:
    FreeCAD.Console.PrintError(text.rstrip("\n") + "\n")
