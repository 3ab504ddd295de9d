"""Push / pull with the mouse: drag a faceton along its normal, without a device.

``Faceton_PushPull`` arms the tool; pressing the left button on a faceton's disk grabs it (a
group member grabs its group, by the paper's kernel rule), moving the mouse up or down
pushes or pulls it along its normal, releasing ends the gesture. ``Esc`` disarms the tool.

It is the same gesture as a device grab: the App-side ``Binding`` carries the object (one
transaction, shells rebuilt once on release) and the drag is previewed from the kernel, as
in :mod:`.device`. Coin event callbacks only record what happened; every document change
is deferred out of the callback with ``QTimer.singleShot(0, ...)`` (Draft's rule: no
transaction inside a scene-graph traversal), and mouse moves are coalesced to one update
per event-loop turn.
"""

from __future__ import annotations

import FreeCAD
import FreeCADGui
from PySide import QtCore
from pivy import coin

from .. import binding as bindmod
from ..devices import Pose
from ..objects.common import is_faceton, root_model
from .common import message, translate, warning


class PushPull:
    """One armed push/pull tool on a 3D view (see the module docstring)."""

    def __init__(self, view=None):
        self.view = view or FreeCADGui.ActiveDocument.ActiveView
        self.binding = None
        self.preview = None
        self.model_vp = None
        self.normal = FreeCAD.Vector(0, 0, 1)
        self.y0 = 0
        self.mm_per_px = 1.0
        self.pending_y = None
        self.done = False
        self.gestures = 0
        self._callbacks = [
            (coin.SoMouseButtonEvent.getClassTypeId(), self.view.addEventCallbackPivy(
                coin.SoMouseButtonEvent.getClassTypeId(), self._on_button)),
            (coin.SoLocation2Event.getClassTypeId(), self.view.addEventCallbackPivy(
                coin.SoLocation2Event.getClassTypeId(), self._on_move)),
            (coin.SoKeyboardEvent.getClassTypeId(), self.view.addEventCallbackPivy(
                coin.SoKeyboardEvent.getClassTypeId(), self._on_key)),
        ]
        message(translate("Facetons", "Facetons: push/pull: drag a faceton with the left "
                          "button (Esc to stop)"))

    # --- Coin callbacks: record, defer, never touch the document ----------------------------
    def _on_button(self, cb):
        ev = cb.getEvent()
        if ev.getButton() != coin.SoMouseButtonEvent.BUTTON1:
            return
        x, y = ev.getPosition().getValue()
        if ev.getState() == coin.SoButtonEvent.DOWN and self.binding is None:
            info = self.view.getObjectInfo((int(x), int(y)))
            obj = None
            if info:
                doc = FreeCAD.getDocument(info["Document"])
                obj = doc.getObject(info["Object"]) if doc else None
            if obj is not None and is_faceton(obj) and root_model(obj) is not None:
                cb.setHandled()
                name, doc_name = obj.Name, obj.Document.Name
                QtCore.QTimer.singleShot(0, lambda: self.begin(doc_name, name, y))
        elif ev.getState() == coin.SoButtonEvent.UP and self.binding is not None:
            cb.setHandled()
            QtCore.QTimer.singleShot(0, self.finish)

    def _on_move(self, cb):
        if self.binding is None:
            return
        cb.setHandled()
        first = self.pending_y is None
        self.pending_y = cb.getEvent().getPosition().getValue()[1]
        if first:
            QtCore.QTimer.singleShot(0, self.apply)

    def _on_key(self, cb):
        ev = cb.getEvent()
        if ev.getKey() == coin.SoKeyboardEvent.ESCAPE and \
                ev.getState() == coin.SoButtonEvent.DOWN:
            cb.setHandled()
            QtCore.QTimer.singleShot(0, self.disarm)

    # --- deferred work (plain event-loop turns) ------------------------------------------
    def begin(self, doc_name, name, y):
        doc = FreeCAD.getDocument(doc_name)
        obj = doc.getObject(name)
        model = root_model(obj)
        from .device import controller
        controller().settle()
        b = bindmod.Binding(model, mode="offset")
        b.follows = False
        b.last_device = Pose((0.0, 0.0, 0.0))
        b.on_preview = lambda _b: None
        if b.grab(obj) is None:
            return
        self.binding = b
        self.normal = obj.getGlobalPlacement().Rotation.multVec(FreeCAD.Vector(0, 0, 1))
        self.y0 = y
        cam = self.view.getCameraNode()
        size = self.view.getSize()
        height = cam.height.getValue() if hasattr(cam, "height") else \
            2.0 * cam.focalDistance.getValue()
        self.mm_per_px = height / max(1, size[1])

    def apply(self):
        y, self.pending_y = self.pending_y, None
        b = self.binding
        if b is None or y is None:
            return
        d = (y - self.y0) * self.mm_per_px           # up the screen: along the normal
        n = self.normal
        if b.feed(Pose((n.x * d, n.y * d, n.z * d))):
            self.update_preview()

    def update_preview(self):
        from .preview import MeshPreview, model_mesh
        b = self.binding
        mesh = model_mesh(b.model)
        if self.preview is None:
            self.preview = MeshPreview(self.view)
            vp = getattr(b.model.ViewObject, "Proxy", None)
            if hasattr(vp, "hide_shell"):
                vp.hide_shell()
                self.model_vp = vp
        self.preview.show(mesh)

    def finish(self):
        if self.pending_y is not None:
            self.apply()
        b, self.binding = self.binding, None
        if b is not None:
            try:
                b.release()                 # one recompute, one undo step
                self.gestures += 1
            except Exception as e:
                warning(f"Facetons: push/pull: {e}")
        self._drop_preview()

    def _drop_preview(self):
        p, self.preview = self.preview, None
        if p is not None:
            p.remove()
        vp, self.model_vp = self.model_vp, None
        if vp is not None:
            vp.show_shell()
            vp.refresh()

    def disarm(self):
        if self.binding is not None:
            self.finish()
        for kind, cb in self._callbacks:
            try:
                self.view.removeEventCallbackPivy(kind, cb)
            except Exception:     # the view was closed
                pass
        self._callbacks = []
        self.done = True


_tool = None


def arm():
    """Arm push/pull on the active view (disarming a previous one)."""
    global _tool
    if _tool is not None and not _tool.done:
        _tool.disarm()
    _tool = PushPull()
    return _tool


def current():
    return _tool
