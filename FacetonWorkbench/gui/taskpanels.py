"""Task panels. :class:`PresetTaskPanel`: a predefined group's scale, radius and segments,
previewed live; OK commits everything as one undo step, Cancel takes it all back."""

from __future__ import annotations

import FreeCAD
import FreeCADGui
from PySide import QtGui

from . import presets
from .common import error, translate


class PresetTaskPanel:
    """Edits ``group``'s parameters. ``transaction_open``: the caller already opened the
    transaction (the add command: creation + parameters are one step, so Cancel removes the
    group); otherwise the panel opens its own."""

    def __init__(self, group, transaction_open: bool = False):
        self.group = group
        self.doc = group.Document
        if not transaction_open:
            self.doc.openTransaction(translate("Facetons", "Edit group parameters"))
        self.form = QtGui.QWidget()
        self.form.setObjectName("FacetonPresetPanel")
        self.form.setWindowTitle(translate("Facetons", "Predefined group"))
        layout = QtGui.QFormLayout(self.form)
        self.scale = QtGui.QDoubleSpinBox()
        self.scale.setObjectName("Scale")
        self.scale.setRange(0.01, 1000.0)
        self.scale.setDecimals(3)
        self.scale.setSingleStep(0.1)
        self.radius = QtGui.QDoubleSpinBox()
        self.radius.setObjectName("Radius")
        self.radius.setRange(1.0, 1.0e6)
        self.radius.setDecimals(1)
        self.radius.setSingleStep(50.0)
        self.radius.setSuffix(" mm")
        self.segments = QtGui.QSpinBox()
        self.segments.setObjectName("Segments")
        self.segments.setRange(3, 128)
        self.scale.setValue(float(getattr(group, "Scale", 1.0)))
        r = getattr(group, "Radius", 500.0)
        self.radius.setValue(float(getattr(r, "Value", r)))
        self.segments.setValue(int(getattr(group, "Segments", 8)))
        layout.addRow(translate("Facetons", "Scale"), self.scale)
        layout.addRow(translate("Facetons", "Radius"), self.radius)
        layout.addRow(translate("Facetons", "Segments"), self.segments)
        self.status = QtGui.QLabel("")
        self.status.setWordWrap(True)
        layout.addRow(self.status)
        for w in (self.scale, self.radius):
            w.valueChanged.connect(self.preview)
        self.segments.valueChanged.connect(self.preview)
        self.previews = 0

    def values(self) -> dict:
        return {"scale": self.scale.value(), "radius": self.radius.value(),
                "segments": self.segments.value()}

    def preview(self, *_):
        """Apply the values now (inside the panel's transaction) and recompute."""
        try:
            presets.update_preset(self.group, **self.values())
            self.doc.recompute()
            self.previews += 1
            closed = getattr(self.group, "Closed", None)
            self.status.setText("" if closed is None else
                                translate("Facetons", "closed") if closed else
                                translate("Facetons", "open"))
        except Exception as e:
            self.status.setText(str(e))
            error(f"Facetons: {e}")

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        self.preview()
        self.doc.commitTransaction()
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        self.doc.abortTransaction()
        self.doc.recompute()
        FreeCADGui.Control.closeDialog()
        return True
