"""What ``InitGui.FacetonWorkbench`` does: toolbars, menus, preference page, indicator."""

from __future__ import annotations

import FreeCADGui

from . import commands
from .common import QT_TRANSLATE_NOOP, RESOURCES, translate, ui_file

TOOLBARS = (
    (QT_TRANSLATE_NOOP("Workbench", "Faceton model"), commands.MODEL_TOOLS),
    (QT_TRANSLATE_NOOP("Workbench", "Faceton groups"),
     commands.PRESET_TOOLS + ["Separator"] + commands.GROUP_TOOLS),
    (QT_TRANSLATE_NOOP("Workbench", "Faceton results"), commands.RESULT_TOOLS),
    (QT_TRANSLATE_NOOP("Workbench", "Faceton device"), commands.DEVICE_TOOLS),
)

_indicator = None


def initialize(wb):
    import os
    commands.register()
    for title, tools in TOOLBARS:
        wb.appendToolbar(title, tools)
    menu = QT_TRANSLATE_NOOP("Workbench", "&Facetons")
    wb.appendMenu(menu, commands.MODEL_TOOLS + ["Separator"])
    wb.appendMenu([menu, QT_TRANSLATE_NOOP("Workbench", "Predefined groups")],
                  commands.PRESET_TOOLS)
    wb.appendMenu(menu, commands.GROUP_TOOLS + ["Separator"] + commands.RESULT_TOOLS
                  + ["Separator"] + commands.DEVICE_TOOLS + ["Separator",
                                                             "Faceton_Preferences"])
    FreeCADGui.addIconPath(os.path.join(RESOURCES, "icons"))
    FreeCADGui.addLanguagePath(os.path.join(RESOURCES, "translations"))
    FreeCADGui.updateLocale()
    FreeCADGui.addPreferencePage(ui_file("preferences"), "Facetons")
    from .device import SpaceballPause
    SpaceballPause.recover()          # a crash while a faceton was driven


def activated():
    indicator().show()


def deactivated():
    if _indicator is not None:
        _indicator.hide()


def context_menu(wb, recipient):
    if recipient == "View":
        wb.appendContextMenu("Facetons", commands.MODEL_TOOLS + commands.GROUP_TOOLS)
    elif recipient == "Tree":
        wb.appendContextMenu("", ["Faceton_Group", "Faceton_SetKernel", "Faceton_Ungroup",
                                  "Faceton_EditPreset"])


def indicator():
    """The status-bar label showing the device state (one per session)."""
    global _indicator
    if _indicator is None:
        from PySide import QtGui
        from .device import controller
        mw = FreeCADGui.getMainWindow()
        label = QtGui.QLabel(controller().status_text)
        label.setObjectName("FacetonDeviceStatus")
        label.setToolTip(translate("Facetons", "Faceton device status"))
        mw.statusBar().addPermanentWidget(label)
        controller().status_changed.connect(label.setText)
        _indicator = label
    return _indicator
