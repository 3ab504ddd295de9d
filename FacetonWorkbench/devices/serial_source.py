"""Serial trackers over pyserial: line framing, resynchronisation and reconnection.

Decisions:

* Framing is by line: ``\\n`` ends a line, a trailing ``\\r`` is dropped, so CR LF (Fastrak,
  Arduino ``println``) and LF both work. A bare CR is not a terminator (no supported
  device sends one alone).
* Resynchronisation: after every (re)connect the bytes up to the first line end are
  discarded, because the port may have been opened mid-line. A "line" longer than
  ``MAX_LINE`` bytes is garbage (wrong baud rate, binary mode); it is dropped and framing
  restarts at the next line end. Every dropped or unparsable line counts as malformed and
  its message (with the line number since connect) becomes ``last_error``; good lines after
  it are used as usual.
* Reads use ``in_waiting`` with a short ``timeout`` (default 0.1 s): a read returns as soon
  as bytes are there, and the reader notices ``stop()`` within one timeout even without
  ``cancel_read``.
* The port is opened with ``exclusive=True`` (an advisory ``flock``), so a second program
  using the same port is reported as "held by another program" instead of both getting
  half the bytes.
* Unplugging raises ``SerialException`` (EIO on read); the reader closes the port, reports
  the loss and reopens the same path with back-off, so a udev ``/dev/serial/by-id/...`` link
  follows the device to its new ``ttyUSBn``.
"""

from __future__ import annotations

import errno
import os
import time

from .errors import ConfigError, DeviceBusy, DeviceDisconnected, DeviceNotFound, \
    DevicePermissionError
from .diagnostics import processes_holding
from .formats import MAX_LINE, Decoder
from .source import Source

try:  # pyserial is Debian's python3-serial; without it only this source is unavailable
    import serial
except ImportError:  # pragma: no cover - exercised only on machines without pyserial
    serial = None


class LineFramer:
    """Splits a byte stream into lines; bounded memory whatever arrives.

    ``feed(data)`` returns a list of ``(line_bytes, overflow)`` where ``overflow`` marks a
    run of more than ``max_line`` bytes without a line end (reported once per run, its bytes
    discarded). ``skip_first`` discards everything up to the first line end.
    """

    __slots__ = ("_buf", "_skip", "_overflow", "max_line")

    def __init__(self, max_line: int = MAX_LINE, skip_first: bool = True):
        self._buf = bytearray()
        self._skip = skip_first
        self._overflow = False
        self.max_line = max_line

    def reset(self, skip_first: bool = True) -> None:
        self._buf.clear()
        self._skip = skip_first
        self._overflow = False

    def feed(self, data: bytes):
        out = []
        buf = self._buf
        start = 0
        n = len(data)
        while start < n:
            i = data.find(b"\n", start)
            if i < 0:
                buf += data[start:]
                if len(buf) > self.max_line:
                    if not self._overflow and not self._skip:
                        out.append((bytes(buf[:32]), True))
                    self._overflow = True
                    buf.clear()
                break
            if buf:
                buf += data[start:i]
                line = bytes(buf)
                buf.clear()
            else:
                line = data[start:i]
            start = i + 1
            if self._skip:
                self._skip = False
                self._overflow = False
                continue
            if self._overflow:          # tail of an over-long run: drop it
                self._overflow = False
                continue
            if len(line) > self.max_line:
                out.append((line[:32], True))
                continue
            if line.endswith(b"\r"):
                line = line[:-1]
            out.append((line, False))
        return out


BAUD_RATES = (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800,
              500000, 576000, 921600, 1000000, 1500000, 2000000)


class SerialSource(Source):
    """A tracker on a serial port printing one pose per line in ``format``.

    ``port`` is a device path (``/dev/ttyUSB0``, ``/dev/serial/by-id/...``, a pty); ``baud``
    one of ``BAUD_RATES``; ``timeout`` the read timeout in seconds; ``init`` bytes written
    after every (re)connect (e.g. ``b"C"`` to put a Fastrak in continuous mode).
    """

    kind = "serial"

    def __init__(self, port: str, decoder: Decoder, baud: int = 115200, timeout: float = 0.1,
                 init: bytes = b"", name: str = ""):
        super().__init__(name or f"serial:{port}")
        if serial is None:
            raise ConfigError("serial sources need pyserial (Debian: apt install python3-serial)")
        if baud not in BAUD_RATES:
            raise ConfigError(f"baud={baud}: expected one of {', '.join(map(str, BAUD_RATES))}")
        if not (0.005 <= timeout <= 5.0):
            raise ConfigError(f"timeout={timeout}: expected 0.005 .. 5 seconds")
        self.port = port
        self.baud = baud
        self.timeout = timeout
        self.init = init
        self.decoder = decoder
        self._framer = LineFramer()
        self._ser = None

    def _connect(self):
        try:
            ser = serial.Serial(self.port, self.baud, timeout=self.timeout, exclusive=True)
        except serial.SerialException as e:
            raise classify_serial_error(self.port, e) from None
        except ValueError as e:
            raise ConfigError(f"{self.port}: {e}") from None
        self._ser = ser
        self._framer.reset(skip_first=True)
        if self.init:
            ser.write(self.init)
        self._set_device(f"{self.port} @ {self.baud} baud, format={self.decoder.spec.name}")
        return ser

    def _disconnect(self, ser) -> None:
        self._ser = None
        ser.close()

    def _interrupt(self) -> None:
        ser = self._ser
        if ser is not None:
            ser.cancel_read()

    def _read_loop(self, ser) -> None:
        decoder = self.decoder
        framer = self._framer
        lineno = 0
        stopping = self._stopping
        while not stopping.is_set():
            try:
                waiting = ser.in_waiting
                data = ser.read(waiting if waiting > 0 else 1)
            except (serial.SerialException, OSError) as e:
                raise DeviceDisconnected(f"{self.port}: device lost ({e}); "
                                         "reconnecting when it comes back") from None
            if not data:
                continue
            now = time.monotonic()
            for line, overflow in framer.feed(data):
                lineno += 1
                where = f"{self.port} line {lineno}"
                if overflow:
                    self._count_malformed(f"{where}: no line end within {framer.max_line} "
                                          f"bytes (wrong baud rate or format?), dropped "
                                          f"{line[:16]!r}...")
                    continue
                try:
                    text = line.decode("ascii")
                except UnicodeDecodeError:
                    self._count_malformed(f"{where}: not ASCII text {line[:24]!r} (wrong baud "
                                          "rate?)")
                    continue
                self._ingest(decoder, text, now, where)


def classify_serial_error(port: str, exc: Exception):
    """One clear ``DeviceError`` for a failed open of ``port``."""
    err = getattr(exc, "errno", None)
    text = str(exc)
    if err == errno.ENOENT or not os.path.exists(port):
        return DeviceNotFound(f"serial port {port} does not exist (unplugged? check "
                              "'ls /dev/serial/by-id/')")
    if err in (errno.EACCES, errno.EPERM) or "Permission denied" in text:
        return DevicePermissionError(
            f"permission denied on {port}: add yourself to its group "
            f"(usually 'sudo usermod -aG dialout $USER', then log in again)")
    if err == errno.EBUSY or "exclusively lock" in text or "busy" in text.lower():
        return DeviceBusy(f"serial port {port} is held by another program"
                          f"{_holders(port)}; close it and the tracker reconnects")
    return DeviceNotFound(f"cannot open serial port {port}: {text}")


def _holders(path: str) -> str:
    """`` (held by: name[pid], ...)`` from /proc, or ``""`` when unknown or not allowed."""
    found = processes_holding([path])
    return f" (held by: {', '.join(found)})" if found else ""
