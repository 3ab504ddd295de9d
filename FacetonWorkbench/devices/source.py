"""The reader-thread base class every source derives from, and the status snapshot.

Threading model (the one decision everything else follows from):

* Each source owns exactly one reader thread, named ``faceton-<kind>``. It connects,
  reads, parses and publishes; it never calls into FreeCAD or Qt.
* Publishing stores the newest pose in one slot (older ones are simply overwritten, so a
  slow consumer never sees stale samples and nothing queues up) and calls the subscribed
  sinks *on the reader thread*. Sinks must be quick and must not block; ``PoseStream`` is
  the sink that moves poses to its own dispatcher thread.
* Button events are not overwritable, so they go through the sinks too; sinks keep them in
  bounded queues.
* The reader loop catches every exception. ``DeviceError`` messages go to
  ``status().last_error`` as they are; anything else is reported with its type. Then the
  reader waits with exponential back-off (``backoff_min`` .. ``backoff_max`` seconds) and
  connects again, so an unplugged device comes back by itself and a failing source never
  takes the consumer down.
* ``stop()`` sets a flag, calls ``_interrupt()`` (which unblocks a pending read: closing a
  socket, cancelling a serial read) and joins with a timeout. Reads in the subclasses use
  short timeouts as well, so the join finishes within one timeout even without interrupt.
"""

from __future__ import annotations

import collections
import threading
import time
from dataclasses import dataclass
from typing import Optional

from .errors import DeviceError, FormatError
from .pose import Pose, button_events

# States a source can be in (``Status.state``).
IDLE = "idle"                # constructed, not started
CONNECTING = "connecting"    # trying to open the device
CONNECTED = "connected"      # device open, samples may arrive
WAITING = "waiting"          # open failed or device lost; retrying after back-off
FINISHED = "finished"        # a finite source (replay) played to its end
STOPPED = "stopped"          # stop() was called


@dataclass(frozen=True)
class Status:
    """A consistent snapshot of a source's (or a stream's) state.

    ``rate_hz`` is the sample rate measured over the last samples (up to 64, at most two
    seconds old); ``samples`` counts published poses, ``malformed`` records that were
    dropped (bad lines, datagrams, reports), ``reconnects`` successful re-opens after a loss.
    ``last_error`` is the latest message (``None`` until something went wrong) and
    ``last_sample_age`` the seconds since the latest sample (``None`` before the first).
    """

    name: str
    state: str
    connected: bool
    rate_hz: float
    samples: int
    malformed: int
    reconnects: int
    last_error: Optional[str]
    last_sample_age: Optional[float]
    device: str = ""
    delivered: int = 0          # PoseStream only: poses delivered
    delivered_hz: float = 0.0   # PoseStream only: delivery rate
    callback_errors: int = 0    # PoseStream only: exceptions raised by the callback


class RateMeter:
    """Samples per second over a sliding window of the last ``n`` arrivals (``horizon`` s)."""

    __slots__ = ("_t", "horizon")

    def __init__(self, n: int = 64, horizon: float = 2.0):
        self._t = collections.deque(maxlen=n)
        self.horizon = horizon

    def tick(self, t: float) -> None:
        self._t.append(t)

    def rate(self, now: float) -> float:
        ts = [t for t in self._t if now - t <= self.horizon]
        if len(ts) < 2 or ts[-1] <= ts[0]:
            return 0.0
        return (len(ts) - 1) / (ts[-1] - ts[0])


class Source:
    """Base class: a reader thread that turns a device's bytes into ``Pose`` samples.

    Subclasses implement ``_connect()`` (open the device, return a handle or raise a
    ``DeviceError``), ``_read_loop(handle)`` (read until ``self._stopping`` is set or the
    device fails; publish with ``_publish`` and ``_set_buttons``) and ``_disconnect(handle)``.
    Sources are started once; make a new one to start again.
    """

    kind = "source"
    backoff_min = 0.05
    backoff_max = 2.0

    def __init__(self, name: str = ""):
        self.name = name or self.kind
        self._lock = threading.Lock()
        self._sinks = []
        self._latest: Optional[Pose] = None
        self._buttons = 0
        self._state = IDLE
        self._samples = 0
        self._malformed = 0
        self._reconnects = 0
        self._last_error: Optional[str] = None
        self._device = ""
        self._rate = RateMeter()
        self._stopping = threading.Event()
        self._connected_evt = threading.Event()
        self._thread: Optional[threading.Thread] = None

    # --- public API ----------------------------------------------------------------

    def start(self) -> "Source":
        """Start the reader thread (idempotent). Never raises for device trouble."""
        with self._lock:
            if self._thread is not None:
                return self
            self._state = CONNECTING
            self._thread = threading.Thread(target=self._run, name=f"faceton-{self.kind}",
                                            daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout: float = 2.0) -> bool:
        """Stop the reader and wait for it; True when the thread has ended."""
        self._stopping.set()
        try:
            self._interrupt()
        except Exception:  # interrupting is best effort; the read timeouts still apply
            pass
        t = self._thread
        if t is not None and t is not threading.current_thread():
            t.join(timeout)
        with self._lock:
            self._state = STOPPED
        self._connected_evt.clear()
        return t is None or not t.is_alive()

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()

    def latest(self) -> Optional[Pose]:
        """The newest pose, or None before the first. Thread-safe, never blocks for long."""
        with self._lock:
            return self._latest

    def status(self) -> Status:
        now = time.monotonic()
        with self._lock:
            age = None if self._latest is None else max(0.0, now - self._latest.timestamp)
            return Status(self.name, self._state, self._state == CONNECTED,
                          self._rate.rate(now), self._samples, self._malformed,
                          self._reconnects, self._last_error, age, self._device)

    def wait_connected(self, timeout: float) -> bool:
        """Block until the device is open (True) or ``timeout`` seconds pass (False)."""
        return self._connected_evt.wait(timeout)

    def subscribe(self, sink) -> None:
        """Register ``sink``: an object with ``on_pose(pose)`` and ``on_event(event)``,
        called on the reader thread. Both must return quickly."""
        with self._lock:
            self._sinks = self._sinks + [sink]

    def unsubscribe(self, sink) -> None:
        with self._lock:
            self._sinks = [s for s in self._sinks if s is not sink]

    @property
    def running(self) -> bool:
        t = self._thread
        return t is not None and t.is_alive()

    # --- for subclasses --------------------------------------------------------------

    def _connect(self):
        raise NotImplementedError

    def _read_loop(self, handle) -> None:
        raise NotImplementedError

    def _disconnect(self, handle) -> None:
        pass

    def _interrupt(self) -> None:
        """Unblock a pending read from another thread (optional)."""

    def _finite(self) -> bool:
        """True for sources that end by themselves (replay): no reconnect after the end."""
        return False

    def _publish(self, pose: Pose) -> None:
        """Make ``pose`` the latest and hand it to the sinks (reader thread only)."""
        with self._lock:
            self._latest = pose
            self._samples += 1
            self._rate.tick(pose.timestamp)
            sinks = self._sinks
        for s in sinks:
            try:
                s.on_pose(pose)
            except Exception as e:   # a broken sink must not stop the reader
                self._error(f"{self.name}: sink {type(s).__name__} raised {e!r}")

    def _ingest(self, decoder, record, timestamp: float, where: str) -> None:
        """Decode one record (a ``formats.Decoder``) and publish its pose and buttons; a bad
        record is counted as malformed, with its message, and dropped."""
        try:
            r = decoder.decode(record, timestamp, where, self.name, self._buttons)
        except FormatError as e:
            self._count_malformed(str(e))
            return
        if r is None:
            return
        pose, b = r
        if b is not None:
            self._set_buttons(b, timestamp)
        self._publish(pose)

    def _set_buttons(self, mask: int, timestamp: float) -> None:
        """Record the button bitmask; emits one event per changed button."""
        with self._lock:
            old, self._buttons = self._buttons, mask
            sinks = self._sinks
        if old == mask:
            return
        for ev in button_events(old, mask, timestamp, self.name):
            for s in sinks:
                try:
                    s.on_event(ev)
                except Exception as e:
                    self._error(f"{self.name}: sink {type(s).__name__} raised {e!r}")

    @property
    def buttons(self) -> int:
        return self._buttons

    def _count_malformed(self, message: str) -> None:
        with self._lock:
            self._malformed += 1
            self._last_error = message

    def _error(self, message: str) -> None:
        with self._lock:
            self._last_error = message

    def _set_device(self, description: str) -> None:
        with self._lock:
            self._device = description

    def _set_state(self, state: str) -> None:
        with self._lock:
            if self._state != STOPPED:
                self._state = state
        if state == CONNECTED:
            self._connected_evt.set()
        else:
            self._connected_evt.clear()

    def _run(self) -> None:
        backoff = self.backoff_min
        ever_connected = False
        while not self._stopping.is_set():
            self._set_state(CONNECTING)
            handle = None
            try:
                handle = self._connect()
                if self._stopping.is_set():
                    break
                if ever_connected:
                    with self._lock:
                        self._reconnects += 1
                ever_connected = True
                backoff = self.backoff_min
                self._set_state(CONNECTED)
                self._read_loop(handle)
                if self._finite() and not self._stopping.is_set():
                    self._set_state(FINISHED)
                    return
            except DeviceError as e:
                self._error(str(e))
            except Exception as e:  # a bug or an unexpected OS error: report, keep going
                self._error(f"{self.name}: {type(e).__name__}: {e}")
            finally:
                if handle is not None:
                    try:
                        self._disconnect(handle)
                    except Exception:
                        pass
                # a lost device holds no buttons
                if self._buttons:
                    self._set_buttons(0, time.monotonic())
            if self._stopping.is_set():
                break
            self._set_state(WAITING)
            self._stopping.wait(backoff)
            backoff = min(self.backoff_max, backoff * 2.0)
        self._set_state(STOPPED)
