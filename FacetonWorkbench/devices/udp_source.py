"""UDP bridge for VR runtimes and motion capture: one pose per datagram.

Decisions:

* Binds to ``127.0.0.1`` unless told otherwise: a bridge on the same machine needs nothing
  more, and listening on all interfaces is a choice the user makes explicitly
  (``udp:0.0.0.0:7755``).
* Every datagram is parsed on its own; a malformed one is counted, its message (with the
  sender's address and the datagram's number) becomes ``last_error``, and it is dropped. A
  datagram larger than ``MAX_DATAGRAM`` is malformed without being parsed.
* Under a flood only the newest pose matters: the reader keeps one slot, the kernel's
  receive buffer bounds what waits, and nothing in this process grows with the traffic.
* The socket uses a 0.2 s timeout so ``stop()`` is noticed even if closing the socket
  does not wake the ``recv`` (it does on Linux).
* Line formats (``format=pose`` etc.) are accepted too: each line of a datagram is a record.
"""

from __future__ import annotations

import errno
import socket
import time
from typing import Optional

from .errors import ConfigError, DeviceBusy, DeviceNotFound, DevicePermissionError
from .formats import MAX_DATAGRAM, Decoder
from .source import Source

DEFAULT_PORT = 7755


class UdpSource(Source):
    """Poses from UDP datagrams on ``host:port`` (``port=0`` picks a free port; see
    ``address`` once connected)."""

    kind = "udp"

    def __init__(self, decoder: Decoder, host: str = "127.0.0.1", port: int = DEFAULT_PORT,
                 name: str = ""):
        super().__init__(name or f"udp:{host}:{port}")
        if not (0 <= port <= 65535):
            raise ConfigError(f"udp port {port}: expected 0 .. 65535")
        self.host = host
        self.port = port
        self.decoder = decoder
        self.address: Optional[tuple] = None
        self._sock: Optional[socket.socket] = None
        self.datagrams = 0

    def _connect(self):
        s = socket.socket(socket.AF_INET6 if ":" in self.host else socket.AF_INET,
                          socket.SOCK_DGRAM)
        try:
            s.bind((self.host, self.port))
        except OSError as e:
            s.close()
            where = f"UDP {self.host}:{self.port}"
            if e.errno == errno.EADDRINUSE:
                raise DeviceBusy(f"{where} is in use by another program; pick another port "
                                 "(udp:HOST:PORT)") from None
            if e.errno in (errno.EACCES, errno.EPERM):
                raise DevicePermissionError(f"{where}: permission denied (ports below 1024 "
                                            "need privileges)") from None
            if e.errno in (errno.EADDRNOTAVAIL, errno.EAFNOSUPPORT):
                raise DeviceNotFound(f"{where}: no such local address") from None
            raise DeviceNotFound(f"{where}: cannot bind ({e})") from None
        s.settimeout(0.2)
        self._sock = s
        self.address = s.getsockname()[:2]
        self._set_device(f"UDP {self.address[0]}:{self.address[1]}, "
                         f"format={self.decoder.spec.name}")
        return s

    def _disconnect(self, s) -> None:
        self._sock = None
        s.close()

    def _interrupt(self) -> None:
        s = self._sock
        if s is not None:
            try:
                s.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass

    def _read_loop(self, s) -> None:
        decoder = self.decoder
        is_line = self.decoder.spec.kind == "line"
        buf = bytearray(MAX_DATAGRAM + 1)
        view = memoryview(buf)
        stopping = self._stopping
        while not stopping.is_set():
            try:
                n, addr = s.recvfrom_into(buf)
            except socket.timeout:
                continue
            except OSError:
                if stopping.is_set():
                    return
                raise
            now = time.monotonic()
            self.datagrams += 1
            where = f"datagram {self.datagrams} from {addr[0]}:{addr[1]}"
            if n == 0 and stopping.is_set():   # shutdown() wakes recv with 0 bytes
                return
            if n > MAX_DATAGRAM:
                self._count_malformed(f"{where}: longer than {MAX_DATAGRAM} bytes, dropped")
                continue
            data = bytes(view[:n])
            records = data.splitlines() if is_line else (data,)
            for rec in records:
                if is_line:
                    try:
                        rec = rec.decode("ascii")
                    except UnicodeDecodeError:
                        self._count_malformed(f"{where}: not ASCII text")
                        continue
                self._ingest(decoder, rec, now, where)
