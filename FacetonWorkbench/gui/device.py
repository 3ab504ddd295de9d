"""The device in the GUI: a ``PoseStream`` pumped by a QTimer into an App-side ``Binding``.

Threads: the source's reader thread and the stream's dispatcher thread never touch FreeCAD;
this module polls ``stream.poll()`` / ``stream.events()`` from a ``QTimer`` on the Qt main
thread and hands them to :class:`FacetonWorkbench.binding.Binding` in arrival order (the pose
that came before a button event is applied before it). Everything the binding does to the
document therefore happens on the main thread, outside any Coin callback.

What the GUI adds to the binding: the drag preview (kernel mesh -> Coin, at most once a tick,
only while something *in* the model is being dragged), the status-bar indicator, pausing
FreeCAD's own SpaceMouse camera motion while a faceton is driven (restored afterwards), and
session recording. Failures -- a malformed URL, a missing device, a bad session file -- give
one message and leave the GUI as it was; ``disconnect`` never waits more than two seconds
for the device threads.
"""

from __future__ import annotations

import time
from typing import Optional

import FreeCAD
import FreeCADGui
from PySide import QtCore

from .. import binding as bindmod
from ..objects.common import is_model, root_model
from .common import PARAM_PATH, error, message, pref, source_url, translate, warning

SPACEBALL = "User parameter:BaseApp/Spaceball/Motion"


class SpaceballPause:
    """Pauses FreeCAD's own SpaceMouse camera navigation and restores it exactly.

    FreeCAD reads ``BaseApp/Spaceball/Motion`` ``Translations`` / ``Rotations`` for every
    motion event, so switching both off stops the camera without touching the driver; the
    previous values (or their absence) are put back by :meth:`restore`.
    """

    KEYS = ("Translations", "Rotations")
    #: our own record of the saved values, so that a crash while paused is undone at the
    #: next start (:meth:`recover`) instead of leaving the user's SpaceMouse dead
    MARK = "SpaceballPausedState"

    def __init__(self):
        self._saved = None

    @property
    def paused(self) -> bool:
        return self._saved is not None

    def pause(self):
        import json
        if self._saved is not None:
            return
        grp = FreeCAD.ParamGet(SPACEBALL)
        present = set(grp.GetBools())
        self._saved = {k: (grp.GetBool(k, True) if k in present else None) for k in self.KEYS}
        FreeCAD.ParamGet(PARAM_PATH).SetString(self.MARK, json.dumps(self._saved))
        for k in self.KEYS:
            grp.SetBool(k, False)

    def restore(self):
        if self._saved is None:
            return
        self._put_back(self._saved)
        self._saved = None

    @classmethod
    def _put_back(cls, saved):
        grp = FreeCAD.ParamGet(SPACEBALL)
        for k, v in saved.items():
            if v is None:
                grp.RemBool(k)
            else:
                grp.SetBool(k, bool(v))
        FreeCAD.ParamGet(PARAM_PATH).RemString(cls.MARK)

    @classmethod
    def recover(cls) -> bool:
        """Restore the camera settings a previous session paused and never restored."""
        import json
        text = FreeCAD.ParamGet(PARAM_PATH).GetString(cls.MARK, "")
        if not text:
            return False
        try:
            saved = json.loads(text)
        except ValueError:
            saved = {k: None for k in cls.KEYS}
        cls._put_back({k: saved.get(k) for k in cls.KEYS})
        warning(translate("Facetons", "Facetons: restored the SpaceMouse camera settings "
                          "that an earlier session had paused"))
        return True


def snapper_from_prefs() -> bindmod.Snapper:
    return bindmod.Snapper(enabled=pref("SnapEnabled"), angle=pref("SnapAngle"),
                           grid=pref("SnapGrid"), coplanar=pref("SnapCoplanar"),
                           coplanar_angle=pref("CoplanarAngle"),
                           coplanar_distance=pref("CoplanarDistance"))


def target_model(doc=None):
    """The model a device drives: the selected one (or the one above the selection), else
    the document's only model; None when there is none or it is ambiguous."""
    doc = doc or FreeCAD.ActiveDocument
    if doc is None:
        return None
    for sel in FreeCADGui.Selection.getSelection(doc.Name):
        m = root_model(sel)
        if m is not None:
            return m
    models = [o for o in doc.Objects if is_model(o)]
    return models[0] if len(models) == 1 else None


def placement_in_front_of_view(view=None, fallback=None):
    """A Placement at the view's focal point, its normal facing the camera."""
    try:
        view = view or FreeCADGui.ActiveDocument.ActiveView
        cam = view.getCameraNode()
        pos = cam.position.getValue().getValue()
        d = view.getViewDirection()
        fd = cam.focalDistance.getValue()
        p = FreeCAD.Vector(*pos) + FreeCAD.Vector(d).multiply(fd)
        n = FreeCAD.Vector(d).negative()
        return FreeCAD.Placement(p, FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), n))
    except Exception:
        return fallback or FreeCAD.Placement()


class DeviceController(QtCore.QObject):
    """One device connection driving one model. Use :func:`controller` for the shared one."""

    status_changed = QtCore.Signal(str)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.stream = None
        self.binding: Optional[bindmod.Binding] = None
        self.recorder = None
        self.url = ""
        self.preview = None
        self.spaceball = SpaceballPause()
        self.timer = QtCore.QTimer(self)
        self.timer.timeout.connect(self.pump)
        self._dirty = False
        self._last_status = 0.0
        self.status_text = translate("Facetons", "Device: not connected")
        self.frames = []          # (kernel_ms, upload_ms) of recent preview frames
        self.doc_name = None
        self.finished = False
        self._reported_error = None

    # --- connection -----------------------------------------------------------------------
    @property
    def connected(self) -> bool:
        return self.stream is not None

    def connect_device(self, url: Optional[str] = None, model=None, mode: str = "offset"):
        """Open ``url`` (default: the preferences) and drive ``model`` (default: the
        selected / only model). Returns True on success; on failure says why, once."""
        from ..devices import DeviceError, PoseStream, open_source
        if self.connected:
            self.disconnect_device()
        model = model or target_model()
        if model is None:
            error(translate("Facetons", "Facetons: no faceton model to drive. Make one with "
                            "'New faceton model' (or select one) and connect again."))
            return False
        url = url or source_url()
        try:
            src = open_source(url)
        except (DeviceError, ValueError, OSError) as e:
            error(translate("Facetons", "Facetons: cannot open device {url}: {err}").format(
                url=url, err=e))
            self._set_status(translate("Facetons", "Device: error"))
            return False
        try:
            b = bindmod.Binding(model, mode=mode, scale=pref("MotionScale"),
                                snapper=snapper_from_prefs(), on_preview=self._on_preview,
                                on_state=self._on_state, on_gesture=self._on_gesture)
        except bindmod.BindingError as e:
            error(f"Facetons: {e}")
            return False
        self.url, self.binding = url, b
        self.doc_name = model.Document.Name
        self.stream = PoseStream(src, rate_hz=max(1, pref("RateHz")))
        self.finished = False
        self._reported_error = None
        try:
            b.start(placement_in_front_of_view())     # the yellow disk, before any thread
        except Exception as e:
            error(translate("Facetons", "Facetons: cannot start driving {model}: {err}").format(
                model=model.Label, err=e))
            self.stream = self.binding = None
            return False
        self.stream.start()
        self.timer.start(max(1, int(1000 / max(1, pref("RateHz")))))
        message(translate("Facetons", "Facetons: driving {model} from {url}").format(
            url=url, model=model.Label))
        self._update_status(force=True)
        return True

    def disconnect_device(self):
        """Stop the device threads (bounded wait), commit any gesture, restore the camera."""
        self.timer.stop()
        self.stop_recording()
        stream, self.stream = self.stream, None
        ok = True
        if stream is not None:
            ok = stream.stop(timeout=2.0)
        b, self.binding = self.binding, None
        if b is not None and not self.document_alive():
            b = None                 # closed under us: nothing left to commit
        if b is not None:
            try:
                b.close()
            except Exception as e:   # a deleted model / document: report, never raise
                warning(f"Facetons: closing the device gesture: {e}")
        self._drop_preview()
        self.spaceball.restore()
        self._set_status(translate("Facetons", "Device: not connected"))
        if not ok:
            warning(translate("Facetons", "Facetons: the device thread did not stop in time"))
        return ok

    def settle(self):
        """End a running gesture (commit it) before another command edits the document."""
        if self.binding is not None and self.binding.gesture is not None:
            self.binding.end_gesture()
            self._drop_preview()

    # --- recording ------------------------------------------------------------------------
    def start_recording(self, path: str) -> bool:
        from ..devices import Recorder
        if not self.connected:
            error(translate("Facetons", "Facetons: connect a device before recording"))
            return False
        self.stop_recording()
        try:
            self.recorder = Recorder(self.stream.source, path, label=self.url)
        except OSError as e:
            error(translate("Facetons", "Facetons: cannot record to {path}: {err}").format(
                path=path, err=e))
            return False
        message(translate("Facetons", "Facetons: recording the device to {path}").format(
            path=path))
        return True

    def stop_recording(self):
        r, self.recorder = self.recorder, None
        if r is not None:
            r.close()
            message(translate("Facetons", "Facetons: recorded {n} records to {path}").format(
                n=r.count, path=r.path))
            return r.count
        return None

    @property
    def recording(self) -> bool:
        return self.recorder is not None

    # --- the pump (Qt main thread) ---------------------------------------------------------
    def document_alive(self) -> bool:
        return getattr(self, "doc_name", None) in FreeCAD.listDocuments()

    def pump(self):
        """Apply what the stream delivered since the last tick, then preview once."""
        stream, b = self.stream, self.binding
        if stream is None or b is None:
            return
        if not self.document_alive():
            message(translate("Facetons", "Facetons: the document was closed; the device "
                              "is disconnected"))
            self.preview = None      # its view is gone with the document
            self.disconnect_device()
            return
        try:
            # in arrival order: each event after the pose it followed, the newest pose last
            bindmod.apply_stream(b, stream)
            if self._dirty:
                self._dirty = False
                # not when the drag also ended in this tick: the gesture's end put the real
                # shell back, a preview now would hide it again until the next gesture
                if b.state == bindmod.GRABBING:
                    self.update_preview()
        except bindmod.BindingError as e:
            warning(f"Facetons: {e}")
        except Exception as e:   # never let a timer callback take the GUI down
            error(f"Facetons: device step failed: {type(e).__name__}: {e}")
            self.disconnect_device()
            return
        self._update_status()
        st = stream.status()
        if st.state == "finished" and not self.finished:
            self.finished = True
            message(translate("Facetons", "Facetons: the replayed session ended"))

    def drain(self, timeout: float = 30.0) -> bool:
        """Pump until a finite source (replay) has ended and everything was applied
        (for scripts and tests; a GUI user just waits). True when it ended in time.

        The source saying "finished" is not enough: its last poses and button events reach
        the stream's dispatcher thread a moment later, so this waits for
        ``stream.drained()`` and pumps once more after it."""
        from PySide import QtGui
        deadline = time.monotonic() + timeout
        while self.stream is not None and time.monotonic() < deadline:
            QtGui.QApplication.processEvents()
            stream = self.stream
            drained = stream.drained()      # before the pump: all it saw is applied by it
            self.pump()
            if drained and self.finished and self.stream is stream:
                return True
            time.sleep(0.002)
        return False

    # --- binding callbacks ------------------------------------------------------------------
    def _on_preview(self, b):
        if b.state == bindmod.GRABBING:
            self._dirty = True      # computed once per tick in pump()

    def update_preview(self):
        """Kernel -> Coin for the model being dragged; returns (kernel_ms, upload_ms)."""
        b = self.binding
        if b is None:
            return None
        from .preview import MeshPreview, model_mesh
        t0 = time.perf_counter()
        mesh = model_mesh(b.model)
        t1 = time.perf_counter()
        if self.preview is None:
            self.preview = MeshPreview()
            vp = getattr(b.model.ViewObject, "Proxy", None)
            if hasattr(vp, "hide_shell"):
                vp.hide_shell()
        upload = self.preview.show(mesh)
        kernel = (t1 - t0) * 1000.0
        self.frames.append((kernel, upload))
        del self.frames[:-600]
        return kernel, upload

    def _drop_preview(self):
        p, self.preview = self.preview, None
        if p is not None:
            p.remove()
            b = self.binding
            if b is not None and self.document_alive():
                vp = getattr(getattr(b.model, "ViewObject", None), "Proxy", None)
                if hasattr(vp, "show_shell"):
                    vp.show_shell()
        self._dirty = False

    def _on_state(self, b, old, new):
        if new in (bindmod.FOLLOWING, bindmod.GRABBING):
            self.spaceball.pause()
        else:
            self.spaceball.restore()
        self._update_status(force=True)

    def _on_gesture(self, b, name):
        if self.preview is not None:
            p, self.preview = self.preview, None
            p.remove()
            vp = getattr(getattr(b.model, "ViewObject", None), "Proxy", None)
            if hasattr(vp, "show_shell"):
                vp.show_shell()
                vp.refresh()

    # --- status -----------------------------------------------------------------------------
    def _update_status(self, force=False):
        now = time.monotonic()
        if not force and now - self._last_status < 0.25:
            return
        self._last_status = now
        if self.stream is None:
            return
        st = self.stream.status()
        what = {"following": translate("Facetons", "following"),
                "grabbing": translate("Facetons", "grabbing"),
                "paused": translate("Facetons", "paused"),
                "idle": translate("Facetons", "idle")}.get(self.binding.state
                                                           if self.binding else "idle", "")
        if st.connected:
            text = translate("Facetons", "Device: {state}, {hz:.0f} Hz, {what}").format(
                state=st.state, hz=st.rate_hz, what=what)
        else:
            text = translate("Facetons", "Device: {state}").format(state=st.state)
            if st.last_error:
                text += " - " + st.last_error
                if st.last_error != self._reported_error:   # once in the report view
                    self._reported_error = st.last_error
                    warning(f"Facetons: {st.last_error}")
        if self.recording:
            text += " " + translate("Facetons", "[REC]")
        self._set_status(text)

    def _set_status(self, text: str):
        if text != self.status_text:
            self.status_text = text
            self.status_changed.emit(text)


_controller: Optional[DeviceController] = None


def controller() -> DeviceController:
    """The GUI's device controller (made on first use)."""
    global _controller
    if _controller is None:
        _controller = DeviceController(FreeCADGui.getMainWindow())
    return _controller
