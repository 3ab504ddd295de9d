"""The ``Faceton_*`` commands, Draft style: ``GetResources`` / ``IsActive`` / ``Activated``.

Each command that changes the document is one undo step: the ``make.py`` functions open
their own transaction, and the few edits made here (set kernel, ungroup) are wrapped in
:func:`step`. The scripting calls go through the Python console (:func:`script`), so they are
echoed and recorded in macros, as Draft's are. A running device gesture is committed first
(``controller().settle()``), so a command never merges into a drag. Errors from the document
layer (an open model asked for solids, a bad file) are reported in the report view and in a
message box, never raised into Qt.
"""

from __future__ import annotations

import contextlib
import os

import FreeCAD
import FreeCADGui
from PySide import QtGui

from ..objects.common import is_faceton, is_group, is_model, parent_of, release_members
from . import presets
from .common import (QT_TRANSLATE_NOOP, error, icon, message, pref, set_pref, translate)

FILE_FILTER_IFC = "IFC (*.ifc)"
FILE_FILTER_SESSION = "Faceton session (*.jsonl)"


# --- helpers ---------------------------------------------------------------------------------

def _doc():
    return FreeCAD.ActiveDocument


def current_model():
    """The selected model (or the one above the selection), else the only one."""
    from .device import target_model
    return target_model()


def _selection():
    return FreeCADGui.Selection.getSelection()


def _settle():
    from .device import controller
    controller().settle()


@contextlib.contextmanager
def step(name: str, doc=None):
    """One undo step for edits made directly by a command; aborted on error."""
    doc = doc or _doc()
    doc.openTransaction(name)
    try:
        yield doc
    except Exception:
        doc.abortTransaction()
        raise
    else:
        doc.commitTransaction()


def report(exc: Exception, title: str):
    """Say what went wrong, once: the report view and a message box (the box is left out
    when ``FACETON_GUI_NO_DIALOGS`` is set, as by the GUI test runner, so that an
    unexpected error fails a test instead of waiting for a click)."""
    text = f"{title}: {exc}"
    error("Facetons: " + text)
    if os.environ.get("FACETON_GUI_NO_DIALOGS"):
        return
    QtGui.QMessageBox.warning(FreeCADGui.getMainWindow(), translate("Facetons", "Facetons"),
                              text)


def script(lines, modules=("FacetonWorkbench.make",), result=None):
    """Run ``lines`` through the Python console, as Draft does: the console shows the
    scripting calls and a macro recorder records them. Returns the value of the console
    variable ``result`` afterwards (None if not given). Exceptions propagate."""
    import __main__
    for m in modules:
        FreeCADGui.addModule(m)
    for line in lines:
        FreeCADGui.doCommand(line)
    return getattr(__main__, result, None) if result else None


def _py(obj) -> str:
    """Console expression for a document object."""
    return f"FreeCAD.getDocument({obj.Document.Name!r}).getObject({obj.Name!r})"


def _vec(v) -> str:
    return "(" + ", ".join(f"{float(c):.12g}" for c in v) + ")"


def with_labels(exc: Exception, doc) -> Exception:
    """An open-shell error as the user reads it: facetons by Label (the tree's names)."""
    from ..shapes import OpenShellError
    if not isinstance(exc, OpenShellError):
        return exc
    labels = []
    for name in exc.facetons:
        obj = doc.getObject(name)
        labels.append(obj.Label if obj is not None else name)
    return RuntimeError(translate(
        "Facetons", "the model is not closed: {n} open edge(s) on {facetons}; move or add "
        "facetons so that these faces are bounded on every side").format(
            n=exc.open_edges, facetons=", ".join(labels)))


def _file_dialog(save: bool, title: str, filt: str, default: str = ""):
    dlg = QtGui.QFileDialog(FreeCADGui.getMainWindow(), title, default, filt)
    dlg.setOption(QtGui.QFileDialog.DontUseNativeDialog, True)
    dlg.setObjectName("FacetonFileDialog")
    if save:
        dlg.setAcceptMode(QtGui.QFileDialog.AcceptSave)
        dlg.setDefaultSuffix(filt.split("*.")[-1].rstrip(")"))
    else:
        dlg.setFileMode(QtGui.QFileDialog.ExistingFile)
    if dlg.exec_() != QtGui.QDialog.Accepted or not dlg.selectedFiles():
        return None
    return dlg.selectedFiles()[0]


class _Command:
    """Base: resources from class attributes, active with a document by default."""

    name = ""
    pixmap = ""
    menu = ""
    tip = ""
    accel = ""
    checkable = None

    def GetResources(self):
        r = {"Pixmap": icon(self.pixmap or self.name),
             "MenuText": self.menu, "ToolTip": self.tip}
        if self.accel:
            r["Accel"] = self.accel
        if self.checkable is not None:
            r["Checkable"] = self.checkable
        return r

    def IsActive(self):
        return _doc() is not None


# --- model and facetons ------------------------------------------------------------------------

class NewModel(_Command):
    name = "Faceton_NewModel"
    menu = QT_TRANSLATE_NOOP("Faceton_NewModel", "New faceton model")
    tip = QT_TRANSLATE_NOOP("Faceton_NewModel", "Creates a building: the root of a faceton "
                            "tree, whose shape is the bounded shell of its facetons")

    def IsActive(self):
        return True

    def Activated(self):
        _settle()
        doc = _doc() or FreeCAD.newDocument()
        model = script([f"model = FacetonWorkbench.make.make_model("
                        f"doc=FreeCAD.getDocument({doc.Name!r}))"], result="model")
        margin = pref("SceneMargin")
        if margin > 0 and "Margin" in model.PropertiesList:   # when the model layer has it
            model.Margin = margin
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(model)
        doc.recompute()


class AddFaceton(_Command):
    name = "Faceton_AddFaceton"
    menu = QT_TRANSLATE_NOOP("Faceton_AddFaceton", "Add faceton")
    tip = QT_TRANSLATE_NOOP("Faceton_AddFaceton", "Adds a faceton in front of the view, facing "
                            "you (or at the device pose when a device is connected)")
    accel = "F, A"

    def Activated(self):
        from .device import controller, placement_in_front_of_view
        ctl = controller()
        model = current_model()
        if model is None:
            report(RuntimeError(translate("Facetons", "make a faceton model first")),
                   translate("Facetons", "Add faceton"))
            return
        ctl.settle()
        pl = placement_in_front_of_view()
        b = ctl.binding
        if b is not None and b.model == model:
            from ..binding import active_faceton
            active = active_faceton(model)      # the disk on the device: its pose
            if active is not None:
                pl = active.getGlobalPlacement()
        n = pl.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
        obj = script([f"faceton = FacetonWorkbench.make.make_faceton({_vec(pl.Base)}, "
                      f"{_vec(n)}, parent={_py(model)})",
                      "faceton.Document.recompute()"], result="faceton")
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(obj)


class PlaceActive(_Command):
    name = "Faceton_Place"
    pixmap = "Faceton_Place"
    menu = QT_TRANSLATE_NOOP("Faceton_Place", "Place active faceton")
    tip = QT_TRANSLATE_NOOP("Faceton_Place", "Places the faceton the device is carrying (the "
                            "yellow disk); a new one is attached to the device")
    accel = "Space"

    def IsActive(self):
        from .device import controller
        b = controller().binding
        return b is not None and b.target is not None

    def Activated(self):
        from .device import controller
        ctl = controller()
        try:
            ctl.binding.place()
        except Exception as e:
            report(e, translate("Facetons", "Place"))
        ctl._drop_preview()


class PushPull(_Command):
    name = "Faceton_PushPull"
    menu = QT_TRANSLATE_NOOP("Faceton_PushPull", "Push / pull")
    tip = QT_TRANSLATE_NOOP("Faceton_PushPull", "Drag a faceton along its normal with the "
                            "mouse (left button); the shells follow, Esc ends the tool")

    def IsActive(self):
        return FreeCADGui.ActiveDocument is not None and current_model() is not None

    def Activated(self):
        from . import pushpull
        pushpull.arm()


def _make_preset_command(kind, suffix, menu, tip):
    class AddPreset(_Command):
        name = "Faceton_Add" + suffix
        pixmap = "Faceton_Add" + suffix

        def GetResources(self):
            r = super().GetResources()
            r["MenuText"], r["ToolTip"] = menu, tip
            return r

        def IsActive(self):
            return _doc() is not None and presets.available()

        def Activated(self):
            from .device import placement_in_front_of_view
            from .taskpanels import PresetTaskPanel
            model = current_model()
            if model is None:
                report(RuntimeError(translate("Facetons", "make a faceton model first")),
                       menu)
                return
            if FreeCADGui.Control.activeDialog():
                report(RuntimeError(translate("Facetons", "close the open task panel first")),
                       menu)
                return
            _settle()
            pl = placement_in_front_of_view()
            n = pl.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
            doc = model.Document
            mark = len(doc.UndoNames)
            doc.openTransaction("Add " + kind)
            try:
                grp = script([f"group = FacetonWorkbench.make.make_preset({kind!r}, "
                              f"{_vec(pl.Base)}, {_vec(n)}, parent={_py(model)})",
                              "group.Document.recompute()"], result="group")
            except Exception as e:
                doc.abortTransaction()
                report(e, menu)
                return
            # the panel continues this transaction: OK commits it, Cancel aborts it
            FreeCADGui.Control.showDialog(PresetTaskPanel(grp, transaction_open=True,
                                                          undo_mark=mark))

    AddPreset.__name__ = "Add" + suffix
    return AddPreset


PRESET_COMMANDS = [_make_preset_command(*p) for p in presets.PRESETS]


class EditPreset(_Command):
    name = "Faceton_EditPreset"
    menu = QT_TRANSLATE_NOOP("Faceton_EditPreset", "Edit group parameters")
    tip = QT_TRANSLATE_NOOP("Faceton_EditPreset", "Edits scale, radius and segments of the "
                            "selected predefined group, with live preview")

    def IsActive(self):
        sel = _selection()
        return len(sel) == 1 and presets.is_preset(sel[0])

    def Activated(self):
        from .taskpanels import PresetTaskPanel
        if FreeCADGui.Control.activeDialog():
            report(RuntimeError(translate("Facetons", "close the open task panel first")),
                   translate("Facetons", "Edit group parameters"))
            return
        _settle()
        FreeCADGui.Control.showDialog(PresetTaskPanel(_selection()[0]))


# --- groups --------------------------------------------------------------------------------

class GroupSelection(_Command):
    name = "Faceton_Group"
    menu = QT_TRANSLATE_NOOP("Faceton_Group", "Group selection")
    tip = QT_TRANSLATE_NOOP("Faceton_Group", "Groups the selected facetons and groups; the "
                            "first selected faceton is the kernel, the group's handle")
    accel = "F, G"

    def IsActive(self):
        sel = _selection()
        return len(sel) >= 2 and all(is_faceton(o) or (is_group(o) and not is_model(o))
                                     for o in sel)

    def Activated(self):
        _settle()
        sel = _selection()
        kernel = next((o for o in sel if is_faceton(o)), None)
        members = ", ".join(_py(o) for o in sel)
        try:
            grp = script([f"group = FacetonWorkbench.make.make_group([{members}], "
                          f"kernel={_py(kernel) if kernel is not None else 'None'})",
                          "group.Document.recompute()"], result="group")
        except Exception as e:
            report(e, translate("Facetons", "Group"))
            return
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(grp)


def _custom_parent(obj):
    p = parent_of(obj)
    return p if p is not None and is_group(p) and not is_model(p) else None


class SetKernel(_Command):
    name = "Faceton_SetKernel"
    menu = QT_TRANSLATE_NOOP("Faceton_SetKernel", "Set kernel")
    tip = QT_TRANSLATE_NOOP("Faceton_SetKernel", "Makes the selected faceton the kernel (the "
                            "handle) of its group")

    def IsActive(self):
        sel = _selection()
        return len(sel) == 1 and is_faceton(sel[0]) and _custom_parent(sel[0]) is not None

    def Activated(self):
        _settle()
        f = _selection()[0]
        grp = _custom_parent(f)
        setter = getattr(__import__("FacetonWorkbench.make", fromlist=["x"]), "set_kernel",
                         None)
        with step("Set kernel", f.Document):
            if setter is not None:
                setter(grp, f)
            else:
                grp.Kernel = f
        f.Document.recompute()


class Ungroup(_Command):
    name = "Faceton_Ungroup"
    menu = QT_TRANSLATE_NOOP("Faceton_Ungroup", "Ungroup")
    tip = QT_TRANSLATE_NOOP("Faceton_Ungroup", "Dissolves the selected group: its members move "
                            "to the group's parent, where they are now")

    def IsActive(self):
        sel = _selection()
        return len(sel) == 1 and is_group(sel[0]) and not is_model(sel[0])

    def Activated(self):
        _settle()
        grp = _selection()[0]
        doc = grp.Document
        try:
            with step("Ungroup", doc):
                members = ungroup(grp)
        except Exception as e:
            report(e, translate("Facetons", "Ungroup"))
            return
        doc.recompute()
        for m in members or []:
            vp = getattr(getattr(m, "ViewObject", None), "Proxy", None)
            if hasattr(vp, "refresh"):
                vp.refresh()


def ungroup(grp):
    """Move ``grp``'s members to its parent keeping their document placement; delete it."""
    parent = parent_of(grp)
    members = release_members(grp)
    if parent is not None:
        parent.removeObject(grp)
    grp.Document.removeObject(grp.Name)
    return members


# --- results -------------------------------------------------------------------------------

class ToSolids(_Command):
    name = "Faceton_ToSolids"
    menu = QT_TRANSLATE_NOOP("Faceton_ToSolids", "Convert to solids")
    tip = QT_TRANSLATE_NOOP("Faceton_ToSolids", "Makes one solid per closed shell of the "
                            "model; an open model names the facetons with open edges")

    def IsActive(self):
        return current_model() is not None

    def Activated(self):
        _settle()
        model = current_model()
        model.Document.recompute()
        try:
            solids = script([f"solids = FacetonWorkbench.bim.make_solids({_py(model)})"],
                            modules=("FacetonWorkbench.bim",), result="solids")
        except Exception as e:
            report(with_labels(e, model.Document), translate("Facetons", "Convert to solids"))
            return
        model.Document.recompute()
        message(translate("Facetons", "Facetons: {n} solid(s), {v:.3f} m³").format(
            n=len(solids), v=sum(s.Shape.Volume for s in solids) / 1e9))


class ExportIFC(_Command):
    name = "Faceton_ExportIFC"
    menu = QT_TRANSLATE_NOOP("Faceton_ExportIFC", "Export IFC...")
    tip = QT_TRANSLATE_NOOP("Faceton_ExportIFC", "Converts the model to BIM objects (site, "
                            "building, storey, components) and writes an IFC file")

    def IsActive(self):
        return current_model() is not None

    def Activated(self, path=None):
        _settle()
        model = current_model()
        path = path or _file_dialog(True, translate("Facetons", "Export IFC"), FILE_FILTER_IFC,
                                    model.Label + ".ifc")
        if not path:
            return
        export_ifc(model, path)


def export_ifc(model, path):
    """The model as BIM objects, written to ``path``; returns the site or None on error."""
    from .. import bim
    doc = model.Document
    doc.recompute()
    try:
        site = bim.make_bim(model)
        bim.export_ifc([site], path)
    except Exception as e:
        report(with_labels(e, doc), translate("Facetons", "Export IFC"))
        return None
    message(translate("Facetons", "Facetons: wrote {path}").format(path=path))
    return site


# --- device --------------------------------------------------------------------------------

class ConnectDevice(_Command):
    name = "Faceton_ConnectDevice"
    menu = QT_TRANSLATE_NOOP("Faceton_ConnectDevice", "Connect device")
    tip = QT_TRANSLATE_NOOP("Faceton_ConnectDevice", "Connects the 6-DoF device of the "
                            "preferences: the active faceton follows it")

    def IsActive(self):
        from .device import controller
        return _doc() is not None and not controller().connected

    def Activated(self):
        from .device import controller
        controller().connect_device()


class DisconnectDevice(_Command):
    name = "Faceton_DisconnectDevice"
    menu = QT_TRANSLATE_NOOP("Faceton_DisconnectDevice", "Disconnect device")
    tip = QT_TRANSLATE_NOOP("Faceton_DisconnectDevice", "Stops the device; the current "
                            "gesture is committed")

    def IsActive(self):
        from .device import controller
        return controller().connected

    def Activated(self):
        from .device import controller
        controller().disconnect_device()


class RecordSession(_Command):
    name = "Faceton_RecordSession"
    menu = QT_TRANSLATE_NOOP("Faceton_RecordSession", "Record device session...")
    tip = QT_TRANSLATE_NOOP("Faceton_RecordSession", "Records the connected device to a "
                            "session file; run again to stop")

    def IsActive(self):
        from .device import controller
        return controller().connected

    def Activated(self, path=None):
        from .device import controller
        ctl = controller()
        if ctl.recording:
            ctl.stop_recording()
            return
        path = path or _file_dialog(True, translate("Facetons", "Record session"),
                                    FILE_FILTER_SESSION, "session.jsonl")
        if path:
            ctl.start_recording(path)


class ReplaySession(_Command):
    name = "Faceton_ReplaySession"
    menu = QT_TRANSLATE_NOOP("Faceton_ReplaySession", "Replay device session...")
    tip = QT_TRANSLATE_NOOP("Faceton_ReplaySession", "Drives the model with a recorded "
                            "session, as if the device were there")

    def IsActive(self):
        return current_model() is not None

    def Activated(self, path=None):
        import urllib.parse
        from .device import controller
        path = path or _file_dialog(False, translate("Facetons", "Replay session"),
                                    FILE_FILTER_SESSION)
        if not path:
            return
        controller().connect_device("replay:" + urllib.parse.quote(path),
                                    mode="absolute")


class ToggleSnap(_Command):
    name = "Faceton_ToggleSnap"
    menu = QT_TRANSLATE_NOOP("Faceton_ToggleSnap", "Snapping")
    tip = QT_TRANSLATE_NOOP("Faceton_ToggleSnap", "Snaps driven facetons: angle steps, grid, "
                            "and coplanar with a nearby faceton (see the preferences)")

    def GetResources(self):
        r = super().GetResources()
        r["Checkable"] = bool(pref("SnapEnabled"))
        return r

    def IsActive(self):
        return True

    def Activated(self, checked=None):
        from .device import controller
        on = (not pref("SnapEnabled")) if checked is None else bool(checked)
        set_pref("SnapEnabled", on)
        b = controller().binding
        if b is not None and b.snapper is not None:
            b.snapper.enabled = on
        message(translate("Facetons", "Facetons: snapping {state}").format(
            state=translate("Facetons", "on") if on else translate("Facetons", "off")))


class Preferences(_Command):
    name = "Faceton_Preferences"
    pixmap = "FacetonWorkbench"
    menu = QT_TRANSLATE_NOOP("Faceton_Preferences", "Preferences...")
    tip = QT_TRANSLATE_NOOP("Faceton_Preferences", "Device, snapping and scene settings")

    def IsActive(self):
        return True

    def Activated(self):
        FreeCADGui.showPreferences("Facetons", 0)


ALL = [NewModel, AddFaceton, PlaceActive, PushPull, *PRESET_COMMANDS, EditPreset, GroupSelection,
       SetKernel, Ungroup, ToSolids, ExportIFC, ConnectDevice, DisconnectDevice,
       RecordSession, ReplaySession, ToggleSnap, Preferences]

MODEL_TOOLS = ["Faceton_NewModel", "Faceton_AddFaceton", "Faceton_Place", "Faceton_PushPull"]
PRESET_TOOLS = [c.name for c in PRESET_COMMANDS] + ["Faceton_EditPreset"]
GROUP_TOOLS = ["Faceton_Group", "Faceton_SetKernel", "Faceton_Ungroup"]
RESULT_TOOLS = ["Faceton_ToSolids", "Faceton_ExportIFC"]
DEVICE_TOOLS = ["Faceton_ConnectDevice", "Faceton_DisconnectDevice", "Faceton_RecordSession",
                "Faceton_ReplaySession", "Faceton_ToggleSnap"]

_registered = False


def register():
    """Add every command to FreeCAD (once)."""
    global _registered
    if _registered:
        return
    for cls in ALL:
        FreeCADGui.addCommand(cls.name, cls())
    _registered = True


def names():
    return [c.name for c in ALL]
