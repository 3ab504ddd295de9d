"""Recording any source to a session file and replaying it with its timing.

Session file (``.jsonl``, one JSON object a line):

* line 1, the header: ``{"faceton_session": 1, "source": "<url or name>", "created": "<ISO 8601>"}``
* then one record per pose: ``{"t": seconds, "p": [x, y, z], "q": [w, x, y, z], "b": mask}``
  (``t`` since the first record, non-decreasing; ``b`` may be left out when 0),
* and one per button change: ``{"t": seconds, "button": i, "pressed": true}``.

Buttons are replayed from the button records (a pose's ``b`` is its state at that time and
is kept on the pose). The recorder writes on the reader thread into a buffered file; a
write failure is reported in the source's status and stops the recording, not the source.
"""

from __future__ import annotations

import datetime
import json
import math
import threading
import time
from typing import Optional

from .errors import ConfigError, DeviceNotFound, FormatError
from .pose import Pose, qnormalize
from .source import Source

SESSION_VERSION = 1


class Recorder:
    """Subscribes to ``source`` and appends its poses and button events to ``path``.

    Use as a context manager or call ``close()``; ``count`` is the records written.
    Records are written on the source's reader thread; ``close()`` may come from any thread
    while the source runs (a lock keeps a record from being cut off or written to the
    closed file, which would read back as a broken session or a false write error).
    """

    def __init__(self, source: Source, path: str, label: Optional[str] = None):
        self.source = source
        self.path = path
        self._lock = threading.Lock()
        self._f = open(path, "w", encoding="utf-8")
        self._t0: Optional[float] = None
        self.count = 0
        self.error: Optional[str] = None
        header = {"faceton_session": SESSION_VERSION, "source": label or source.name,
                  "created": datetime.datetime.now(datetime.timezone.utc).isoformat()}
        self._f.write(json.dumps(header) + "\n")
        source.subscribe(self)

    def _t(self, ts: float) -> float:
        if self._t0 is None:
            self._t0 = ts
        return round(ts - self._t0, 6)

    def _write(self, rec: dict) -> None:
        line = json.dumps(rec, separators=(",", ":")) + "\n"
        with self._lock:
            if self._f is None:
                return
            try:
                self._f.write(line)
                self.count += 1
                return
            except (OSError, ValueError) as e:
                self.error = f"recording to {self.path} failed: {e}"
        self.source._error(self.error)
        self.close()

    def on_pose(self, pose: Pose) -> None:
        rec = {"t": self._t(pose.timestamp), "p": [round(v, 6) for v in pose.position],
               "q": [round(v, 9) for v in pose.rotation]}
        if pose.buttons:
            rec["b"] = pose.buttons
        self._write(rec)

    def on_event(self, ev) -> None:
        self._write({"t": self._t(ev.timestamp), "button": ev.button, "pressed": ev.pressed})

    def close(self) -> None:
        self.source.unsubscribe(self)
        with self._lock:
            f, self._f = self._f, None
            if f is not None:
                try:
                    f.close()
                except OSError as e:      # the buffered tail could not be written
                    if self.error is None:
                        self.error = f"recording to {self.path} failed: {e}"

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def load_session(path: str) -> tuple:
    """``(header, records)`` of a session file; records are ``("pose", t, Pose)`` or
    ``("button", t, index, pressed)``. ``FormatError`` names the line that is wrong."""
    try:
        f = open(path, encoding="utf-8")
    except FileNotFoundError:
        raise DeviceNotFound(f"session file {path} does not exist") from None
    records = []
    last = 0.0
    with f:
        first = f.readline()
        try:
            header = json.loads(first)
        except ValueError:
            header = None
        if not isinstance(header, dict) or header.get("faceton_session") != SESSION_VERSION:
            raise FormatError(f"not a Faceton session (expected a header with "
                              f'"faceton_session": {SESSION_VERSION})', f"{path} line 1")
        for n, line in enumerate(f, 2):
            if not line.strip():
                continue
            where = f"{path} line {n}"
            try:
                rec = json.loads(line)
            except ValueError as e:
                raise FormatError(f"not JSON ({e})", where) from None
            if not isinstance(rec, dict):
                raise FormatError("a record must be a JSON object", where)
            t = rec.get("t")
            if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) \
                    or t < last:
                raise FormatError(f"'t' is {t!r}: expected seconds, not decreasing", where)
            last = float(t)
            if "button" in rec:
                b, pressed = rec["button"], rec.get("pressed")
                if isinstance(b, bool) or not isinstance(b, int) or not 0 <= b < 32 \
                        or not isinstance(pressed, bool):
                    raise FormatError("button record needs 'button' (0..31) and 'pressed' "
                                      "(true/false)", where)
                records.append(("button", last, b, pressed))
                continue
            p, q = rec.get("p"), rec.get("q")
            try:
                pos = tuple(float(v) for v in p)
                rot = qnormalize(q, where)
                if len(pos) != 3 or len(rot) != 4 or not all(map(math.isfinite, pos)):
                    raise ValueError
            except (TypeError, ValueError):
                raise FormatError("pose record needs 'p' (3 numbers) and 'q' (4 numbers, "
                                  "not all 0)", where) from None
            b = rec.get("b", 0)
            if isinstance(b, bool) or not isinstance(b, int) or b < 0:
                raise FormatError(f"'b' is {b!r}: expected a button mask", where)
            records.append(("pose", last, Pose(pos, rot, 0.0, b, "")))
    return header, records


class ReplaySource(Source):
    """Plays a session file back with its recorded timing (scaled by ``speed``), once or in
    a ``loop``. Poses get fresh ``time.monotonic()`` timestamps at the moment they are
    replayed, like a live source. The file is read and checked completely when the source
    is made, so a bad file fails early with its line number."""

    kind = "replay"

    def __init__(self, path: str, speed: float = 1.0, loop: bool = False, name: str = ""):
        super().__init__(name or f"replay:{path}")
        if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
            raise ConfigError(f"replay speed={speed!r}: expected a positive number")
        self.path = path
        self.speed = float(speed)
        self.loop = loop
        self.header, self.records = load_session(path)

    def _finite(self) -> bool:
        return not self.loop

    def _connect(self):
        self._set_device(f"session {self.path} ({len(self.records)} records, from "
                         f"{self.header.get('source', '?')})")
        return self.records

    def _read_loop(self, records) -> None:
        stopping = self._stopping
        name = self.name
        while not stopping.is_set():
            t0 = time.monotonic()
            for rec in records:
                due = t0 + rec[1] / self.speed
                wait = due - time.monotonic()
                if wait > 0 and stopping.wait(wait):
                    return
                now = time.monotonic()
                if rec[0] == "button":
                    _, _, b, pressed = rec
                    mask = self._buttons | (1 << b) if pressed else self._buttons & ~(1 << b)
                    self._set_buttons(mask, now)
                else:
                    self._publish(rec[2].replace(timestamp=now, source=name))
            if not self.loop or not records:
                return
            if records[-1][1] <= 0.0 and stopping.wait(0.01):   # a zero-length loop must
                return                                          # not spin the CPU
