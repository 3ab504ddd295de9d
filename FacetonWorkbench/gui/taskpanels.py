"""Task panels. :class:`PresetTaskPanel`: a predefined group's parameters (size, radius,
segments, sweep -- those its kind takes), previewed live in the document; OK commits
everything as one undo step, Cancel takes it all back (including the group itself when the
panel was opened by an "add" command)."""

from __future__ import annotations

import FreeCADGui
from PySide import QtGui

from . import presets
from .common import error, translate


def _value(v):
    return float(getattr(v, "Value", v))


class PresetTaskPanel:
    """Edits ``group``'s parameters. ``transaction_open``: the caller already opened the
    transaction (the add command), otherwise the panel opens its own."""

    def __init__(self, group, transaction_open: bool = False, undo_mark=None):
        self.group = group
        self.doc = group.Document
        self.kind = group.Preset
        # the transaction is opened on the first change (FreeCAD makes it pending only then)
        self._opened = transaction_open
        self.undo_mark = len(self.doc.UndoNames) if undo_mark is None else undo_mark
        self.form = QtGui.QWidget()
        self.form.setObjectName("FacetonPresetPanel")
        self.form.setWindowTitle(translate("Facetons", "Predefined group: {kind}").format(
            kind=self.kind))
        layout = QtGui.QFormLayout(self.form)
        allowed = presets.parameters(self.kind)
        self.widgets = {}

        def spin(name, lo, hi, step, value, suffix=" mm", decimals=1):
            w = QtGui.QDoubleSpinBox()
            w.setObjectName(name)
            w.setRange(lo, hi)
            w.setDecimals(decimals)
            w.setSingleStep(step)
            w.setSuffix(suffix)
            w.setValue(value)
            w.valueChanged.connect(self.preview)
            self.widgets[name] = w
            return w

        sc = group.Scale
        layout.addRow(translate("Facetons", "Size X"), spin("ScaleX", 1, 1e6, 50, sc.x))
        layout.addRow(translate("Facetons", "Size Y"), spin("ScaleY", 1, 1e6, 50, sc.y))
        layout.addRow(translate("Facetons", "Size Z"), spin("ScaleZ", 1, 1e6, 50, sc.z))
        layout.addRow(translate("Facetons", "Radius"),
                      spin("Radius", 1, 1e6, 25, _value(group.Radius)))
        if "segments" in allowed:
            w = QtGui.QSpinBox()
            w.setObjectName("Segments")
            w.setRange(3, 256)
            w.setValue(int(group.Segments))
            w.valueChanged.connect(self.preview)
            self.widgets["Segments"] = w
            layout.addRow(translate("Facetons", "Segments"), w)
        if "sweep" in allowed:
            layout.addRow(translate("Facetons", "Sweep"),
                          spin("Sweep", 1, 360, 15, _value(group.Sweep), " °"))
        self.status = QtGui.QLabel("")
        self.status.setObjectName("Status")
        self.status.setWordWrap(True)
        layout.addRow(self.status)
        self.previews = 0

    def values(self) -> dict:
        w = self.widgets
        out = {"scale": [w["ScaleX"].value(), w["ScaleY"].value(), w["ScaleZ"].value()],
               "radius": w["Radius"].value()}
        if "Segments" in w:
            out["segments"] = w["Segments"].value()
        if "Sweep" in w:
            out["sweep"] = w["Sweep"].value()
        return out

    def preview(self, *_):
        """Apply the values now (inside the panel's transaction) and recompute."""
        try:
            values = self.values()
            if not self._opened:
                self.doc.openTransaction("Edit predefined group")
                self._opened = True
            # set the properties first (as the property editor would): that makes the
            # transaction pending, so the regeneration below joins it
            presets.set_parameters(self.group, values)
            presets.update_preset(self.group, **values)
            self.doc.recompute()
            self.previews += 1
            self.status.setText(translate("Facetons", "{n} facetons").format(
                n=len(self.group.Group)))
        except Exception as e:       # a bad combination: say so, keep the panel open
            self.status.setText(str(e))
            error(f"Facetons: {e}")

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        if self._opened:
            self.doc.commitTransaction()
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        if self._opened:
            self.doc.abortTransaction()
        # whatever a nested step committed on its own is taken back too
        for _ in range(len(self.doc.UndoNames) - self.undo_mark):
            self.doc.undo()
        self.doc.recompute()
        FreeCADGui.Control.closeDialog()
        return True
