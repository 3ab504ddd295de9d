"""The Faceton Workbench in FreeCAD's GUI: commands, view providers, the device pump.

Everything that imports FreeCADGui, PySide or pivy lives in this package; App-side modules
reach it only through :func:`attach_viewprovider` (called by ``make.py`` under the GUI) and
never import it at module level.

Modules:

- :mod:`.workbench`     toolbars, menus, preference page, status-bar indicator
- :mod:`.commands`      the ``Faceton_*`` commands (Draft style: GetResources/IsActive/Activated)
- :mod:`.viewproviders` facetons as disks (active yellow, placed gray, custom-group red, kernel
  marked), models/groups shaded with open edges and box faces highlighted
- :mod:`.preview`       the Coin mesh shown while a faceton is dragged
- :mod:`.device`        the Qt pump: a PoseStream polled from a QTimer feeding
  :class:`FacetonWorkbench.binding.Binding`, SpaceMouse camera pause, record / replay
- :mod:`.taskpanels`    predefined-group parameters with live preview
- :mod:`.common`        translate, icon paths, parameters
"""

from .common import translate, QT_TRANSLATE_NOOP, icon, ui_file

__all__ = ["translate", "QT_TRANSLATE_NOOP", "icon", "ui_file", "attach_viewprovider"]


def attach_viewprovider(obj):
    """Give ``obj`` (a faceton, group or model made by ``make.py``) its view provider.

    Idempotent; objects of other kinds are left alone. Called by ``make.py`` when
    ``FreeCAD.GuiUp``; files reopened in the GUI get theirs back from the saved
    ``ViewObject.Proxy`` class path.
    """
    from . import viewproviders
    return viewproviders.attach(obj)
