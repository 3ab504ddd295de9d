"""``PoseStream``: the latest pose of a source, delivered at a bounded rate; and the clutch.

Threads. ``PoseStream`` subscribes to its source (the source's reader thread only stores
the pose in one slot and sets an event: a few microseconds) and runs one dispatcher thread,
``faceton-pose-stream``. **The callback runs on that dispatcher thread**, never on the
reader thread and never on the caller's thread. A Qt GUI must not touch FreeCAD objects from
it; it either emits a queued signal from the callback or, simpler, passes no callback and
polls ``latest()`` / ``poll()`` / ``events()`` from a ``QTimer`` on the main thread. All three
are thread-safe and never block for more than a lock held for a few assignments.

Rate. A token bucket: on average at most ``rate_hz`` deliveries a second, at most ``BURST``
(2) back to back. The dispatcher waits for a new sample and delivers it at once while a
token is left, else waits until one is and then delivers the newest sample of that moment.
Samples that were overtaken are never delivered (no stale queue). So a device slower than
``rate_hz`` is passed through with one thread wake-up of latency even when its samples
jitter (a 50 Hz tracker behind a 60 Hz stream), and a faster one is thinned to ``rate_hz``,
each delivered pose at most one period old.

Processing order per delivery: smoothing (optional, on device poses) -> clutch (optional:
device pose -> object pose) -> callback. Button events are never dropped by the rate
limit: they go into a bounded queue (oldest dropped past ``MAX_EVENTS``) with the action the
button map gives them, are applied to the clutch in order, and handed to ``on_event`` (on
the dispatcher thread) and to ``events()``. Order is kept across the two: a pose the source
published before an event and the dispatcher had not taken yet is processed (and delivered)
before that event, whatever the rate limit, so a clutch grabs and lets go exactly where the
device was; and each event carries, as ``pose``, the newest delivered pose at that moment,
so a consumer that polls (the GUI's timer) can apply it before the event even when newer
poses have overtaken it in ``latest()`` meanwhile (see ``binding.apply_stream``).

Failure. An exception in the callback is counted (``status().callback_errors``) and kept
as ``last_error``; the stream goes on. A failing source reconnects by itself; the stream
just delivers nothing meanwhile and reports the source's state.
"""

from __future__ import annotations

import collections
import threading
import time
from dataclasses import replace
from typing import Callable, Optional

from .errors import ConfigError
from .pose import ButtonEvent, Pose, qconj, qmul, qnormalize, rotate
from .source import RateMeter, Source, Status

MAX_EVENTS = 256
#: Deliveries the rate limit lets through back to back (token bucket capacity).
BURST = 2.0

#: Actions a button can be mapped to.
ACTIONS = ("grab", "release", "toggle", "hold", "place")


class Clutch:
    """Relative ("clutched") manipulation for absolute trackers.

    While released the object stays where it is, whatever the device does. ``grab(device)``
    remembers the device pose D0 and the object pose O0; from then on the object follows the
    device *relative to the grab*:

    * ``mode="offset"`` (default): ``O.p = O0.p + scale * (D.p - D0.p)`` and
      ``O.q = (D.q * D0.q^-1) * O0.q``, i.e. the hand's translation and its rotation (in the
      world frame) are applied to the object about the object's own point. Works for
      orientation-only IMUs (position stays put) and never swings a distant object round the
      tracker's origin.
    * ``mode="rigid"``: the object is rigidly attached to the device as at the grab,
      ``O = D * D0^-1 * O0`` (with the hand's translation scaled); a turn of the hand swings the object around the hand, as when
      holding a real object.

    ``release()`` freezes the object where it is; a later grab continues from there, so
    repeated grab-move-release strokes ratchet the object further than the arm reaches.
    ``set_object(pose)`` tells the clutch where the object is (e.g. when the GUI makes a
    different faceton active); while grabbed it restarts the grab from there. Thread-safe.
    """

    def __init__(self, object_pose: Optional[Pose] = None, mode: str = "offset",
                 scale: float = 1.0):
        if mode not in ("offset", "rigid"):
            raise ConfigError(f"clutch mode={mode!r}: expected 'offset' or 'rigid'")
        self.mode = mode
        self.scale = float(scale)
        self._lock = threading.Lock()
        self._object = object_pose or Pose()
        self._d0: Optional[Pose] = None
        self._o0: Optional[Pose] = None
        self._device: Optional[Pose] = None
        self._pending = False      # grab asked for before any device pose was seen

    @property
    def grabbed(self) -> bool:
        return self._d0 is not None

    def object_pose(self) -> Pose:
        with self._lock:
            return self._object

    def set_object(self, pose: Pose) -> None:
        with self._lock:
            self._object = pose
            if self._d0 is not None and self._device is not None:
                self._d0, self._o0 = self._device, pose

    def grab(self, device: Optional[Pose] = None) -> None:
        """Start following ``device`` (default: the last device pose seen)."""
        with self._lock:
            d = device or self._device
            if d is None:         # nothing seen yet: the first update starts the grab
                self._d0 = None
                self._pending = True
                return
            self._d0, self._o0 = d, self._object
            self._pending = False

    def release(self) -> None:
        with self._lock:
            self._d0 = self._o0 = None
            self._pending = False

    def toggle(self) -> None:
        if self.grabbed or self._pending:
            self.release()
        else:
            self.grab()

    def update(self, device: Pose) -> Optional[Pose]:
        """Feed a device pose; returns the new object pose while grabbed, else None."""
        with self._lock:
            self._device = device
            if self._d0 is None and self._pending:
                self._d0, self._o0, self._pending = device, self._object, False
            if self._d0 is None:
                return None
            d0, o0 = self._d0, self._o0
            rel = qmul(device.rotation, qconj(d0.rotation))
            q = qnormalize(qmul(rel, o0.rotation))
            s = self.scale
            # the hand's translation since the grab, scaled
            t = tuple(s * (device.position[i] - d0.position[i]) for i in range(3))
            if self.mode == "offset":
                p = tuple(o0.position[i] + t[i] for i in range(3))
            else:   # O.p = D.p' + R_rel (O0.p - D0.p), with D.p' = D0.p + t
                r = rotate(rel, tuple(o0.position[i] - d0.position[i] for i in range(3)))
                p = tuple(d0.position[i] + t[i] + r[i] for i in range(3))
            self._object = Pose(p, q, device.timestamp, device.buttons, device.source)
            return self._object


class ButtonMap:
    """Button index -> action. Default: button 0 = ``hold`` (grab while pressed), button 1
    = ``place`` (release and tell the consumer to place the faceton). Actions:
    ``grab`` / ``release`` on press; ``toggle`` flips on press; ``hold`` grabs on press and
    releases on release; ``place`` releases on press and is passed on as a place request."""

    def __init__(self, mapping: Optional[dict] = None):
        mapping = {0: "hold", 1: "place"} if mapping is None else dict(mapping)
        for b, a in mapping.items():
            if a not in ACTIONS:
                raise ConfigError(f"button {b}: unknown action {a!r}; known: {', '.join(ACTIONS)}")
        self.mapping = mapping

    def action(self, button: int) -> str:
        return self.mapping.get(button, "")


class PoseStream:
    """The latest pose of ``source``, delivered to ``callback(pose)`` at most ``rate_hz``
    times a second on the stream's own thread.

    ``smoothing``: None, or a callable ``Pose -> Pose`` such as ``OneEuroPose()``.
    ``clutch``: None (the callback gets device poses), or a ``Clutch`` (the callback gets the
    object pose, and only while grabbed). ``buttons``: a ``ButtonMap`` (default: button 0
    holds the clutch, button 1 places). ``on_event(ButtonEvent)``: called on the dispatcher
    thread for every button event, with its ``action``.

    ``start()`` starts the source too (unless already running); ``stop()`` stops both
    (``stop(source=False)`` leaves the source running) and returns True when every thread
    ended within ``timeout``.
    """

    def __init__(self, source: Source, callback: Optional[Callable] = None,
                 rate_hz: float = 60.0, smoothing: Optional[Callable] = None,
                 clutch: Optional[Clutch] = None, buttons: Optional[ButtonMap] = None,
                 on_event: Optional[Callable] = None):
        if not (isinstance(rate_hz, (int, float)) and 0 < rate_hz <= 10000):
            raise ConfigError(f"rate_hz={rate_hz!r}: expected 0 < rate_hz <= 10000")
        self.source = source
        self.callback = callback
        self.period = 1.0 / rate_hz
        self.smoothing = smoothing
        self.clutch = clutch
        self.buttons = buttons or ButtonMap()
        self.event_callback = on_event
        self._lock = threading.Lock()
        self._in_lock = threading.Lock()
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._incoming: Optional[Pose] = None       # newest from the reader, not yet taken
        self._in_events = collections.deque(maxlen=MAX_EVENTS)
        self._out_events = collections.deque(maxlen=MAX_EVENTS)
        self._latest: Optional[Pose] = None         # newest processed pose (what poll sees)
        self._latest_seq = 0
        self._polled_seq = 0
        self._delivered = 0
        self._callback_errors = 0
        self._last_error: Optional[str] = None
        self._rate = RateMeter()
        self._busy = False          # the dispatcher holds work it took but has not finished
        self._thread: Optional[threading.Thread] = None

    # --- sink interface (called on the source's reader thread) ---------------------------

    def on_pose(self, pose: Pose) -> None:
        with self._in_lock:
            self._incoming = pose
        self._wake.set()

    def on_event(self, ev: ButtonEvent) -> None:
        # the pose that came before the event, if the dispatcher has not taken it yet, goes
        # with the event: it is processed first, so nothing overtakes it
        with self._in_lock:
            before, self._incoming = self._incoming, None
            self._in_events.append((ev, before))
        self._wake.set()

    # --- control -------------------------------------------------------------------------

    def start(self) -> "PoseStream":
        if self._thread is not None:
            return self
        self._stop.clear()
        self.source.subscribe(self)
        self._thread = threading.Thread(target=self._run, name="faceton-pose-stream",
                                        daemon=True)
        self._thread.start()
        self.source.start()
        return self

    def stop(self, timeout: float = 2.0, source: bool = True) -> bool:
        """Stop delivering (and the source, unless ``source=False``). Never hangs: each
        join is bounded by ``timeout``; returns True when all threads ended."""
        self._stop.set()
        self._wake.set()
        self.source.unsubscribe(self)
        ok = True
        t = self._thread
        if t is not None and t is not threading.current_thread():
            t.join(timeout)
            ok = not t.is_alive()
        if source:
            ok = self.source.stop(timeout) and ok
        return ok

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()

    # --- pulling (any thread) ------------------------------------------------------------

    def latest(self) -> Optional[Pose]:
        """The newest delivered pose (object pose when a clutch is set), or None."""
        with self._lock:
            return self._latest

    def poll(self) -> Optional[Pose]:
        """The newest delivered pose if it is new since the previous ``poll()``, else None.
        For a QTimer on the main thread: ``pose = stream.poll(); if pose: apply(pose)``."""
        with self._lock:
            if self._latest_seq == self._polled_seq:
                return None
            self._polled_seq = self._latest_seq
            return self._latest

    def drained(self) -> bool:
        """True once the source's reader has ended (a replay played to its end, or a stopped
        source) and the dispatcher has processed everything it produced: the final pose is
        in ``latest()`` / ``poll()`` and every button event is in ``events()`` (and went to
        the callbacks). The source saying "finished" is not enough: poses and events are
        handed over on the dispatcher thread, a moment later. Always False while the
        source is running; never blocks."""
        t = self.source._thread
        if t is None or t.is_alive():
            return False
        with self._in_lock:
            return self._incoming is None and not self._in_events and not self._busy

    def events(self) -> list:
        """Button events since the previous call, oldest first (with their actions)."""
        out = []
        q = self._out_events
        while True:
            try:
                out.append(q.popleft())
            except IndexError:
                return out

    def status(self) -> Status:
        """The source's status plus the stream's deliveries (``delivered``, ``delivered_hz``)
        and callback failures. ``last_error`` is the source's, or else the callback's."""
        s = self.source.status()
        with self._lock:
            return replace(s, delivered=self._delivered,
                           delivered_hz=self._rate.rate(time.monotonic()),
                           callback_errors=self._callback_errors,
                           last_error=s.last_error if s.last_error is not None
                           else self._last_error)

    # --- dispatcher ----------------------------------------------------------------------

    def _handle_events(self) -> None:
        q = self._in_events
        while q:
            try:
                ev, before = q.popleft()
            except IndexError:
                break
            if before is not None:
                self._deliver(before)
            action = self.buttons.action(ev.button)
            clutch = self.clutch
            if clutch is not None and action:
                if ev.pressed:
                    if action in ("grab", "hold"):
                        clutch.grab()
                    elif action in ("release", "place"):
                        clutch.release()
                    elif action == "toggle":
                        clutch.toggle()
                elif action == "hold":
                    clutch.release()
            with self._lock:
                ev = ev._replace(action=action, pose=self._latest)
            self._out_events.append(ev)
            if self.event_callback is not None:
                try:
                    self.event_callback(ev)
                except Exception as e:
                    self._callback_failed("on_event", e)

    def _take_incoming(self) -> Optional[Pose]:
        """The newest pose, taken only when no event is waiting: events (and the poses they
        followed) are handled first, so a pose never overtakes an event that came before it."""
        while True:
            self._handle_events()
            with self._in_lock:
                if not self._in_events:
                    pose, self._incoming = self._incoming, None
                    return pose

    def _deliver(self, pose: Pose) -> None:
        """Smoothing -> clutch -> ``latest()`` and the callback (dispatcher thread)."""
        if self.smoothing is not None:
            pose = self.smoothing(pose)
        if self.clutch is not None:
            pose = self.clutch.update(pose)
            if pose is None:           # released: the object does not move
                return
        with self._lock:
            self._latest = pose
            self._latest_seq += 1
            self._delivered += 1
            self._rate.tick(time.monotonic())
        if self.callback is not None:
            try:
                self.callback(pose)
            except Exception as e:
                self._callback_failed("callback", e)

    def _callback_failed(self, what: str, e: Exception) -> None:
        with self._lock:
            self._callback_errors += 1
            self._last_error = f"PoseStream {what} raised {type(e).__name__}: {e}"

    def _run(self) -> None:
        wake, stop = self._wake, self._stop
        rate = 1.0 / self.period
        tokens, t_tokens = BURST, time.monotonic()
        while not stop.is_set():
            if not wake.wait(0.5):
                continue
            with self._in_lock:   # before anything is taken: drained() sees it pending
                self._busy = True
            try:
                wake.clear()
                if stop.is_set():
                    break
                self._handle_events()
                if self._incoming is None:
                    continue
                # token bucket: rate_hz on average, at most BURST back to back
                now = time.monotonic()
                tokens = min(BURST, tokens + (now - t_tokens) * rate)
                t_tokens = now
                if tokens < 1.0:
                    if stop.wait((1.0 - tokens) / rate):
                        break
                    now = time.monotonic()
                    tokens = min(BURST, tokens + (now - t_tokens) * rate)
                    t_tokens = now
                    self._handle_events()     # events that came while we waited go first
                tokens -= 1.0
                pose = self._take_incoming()
                if pose is not None:
                    self._deliver(pose)
            finally:
                with self._in_lock:
                    self._busy = False
