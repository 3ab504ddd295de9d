"""``open_source(url)``: one string names a source and its options.

Grammar: ``scheme:target?key=value&key=value`` (values percent-decoded). Schemes:

=================  ===========================================  ==========================
scheme             target                                       options
=================  ===========================================  ==========================
``serial:``        device path (``/dev/ttyUSB0``, a pty)         format, baud, timeout,
                                                                init, station, units,
                                                                scale, frame
``udp:``           ``host:port`` (default ``127.0.0.1:7755``;   format, units, scale, frame
                   ``[::1]:port`` for IPv6)
``spacemouse:``    empty, or a hidraw node / libusb path        backend, speed, turn,
                                                                sensitivity, deadzone,
                                                                dominant, invert, disable,
                                                                tick, replay, hold, record
``replay:``        a session file (``.jsonl``)                   speed, loop
=================  ===========================================  ==========================

Unknown schemes, options and bad values raise ``ConfigError`` naming the URL, the option
and what was expected; a missing ``python3-hid`` or ``python3-serial`` module raises
``DeviceNotFound`` / ``ConfigError`` saying which package to install; a replay file is read
here, so a missing or malformed one raises (``DeviceNotFound`` / ``FormatError`` with the
line). Device trouble (absent, permission, busy) is *not* raised; it shows in ``status()``
once the source is started, and clears by itself when the device appears.
"""

from __future__ import annotations

import math
import urllib.parse

from .errors import ConfigError
from .formats import UNITS, Decoder, format_spec

_TRUE = {"1", "true", "yes", "on"}
_FALSE = {"0", "false", "no", "off"}


class _Opts:
    def __init__(self, url: str, query: str, allowed):
        self.url = url
        try:
            pairs = urllib.parse.parse_qsl(query, keep_blank_values=True, strict_parsing=bool(query))
        except ValueError as e:
            raise ConfigError(f"{url}: malformed options ({e})") from None
        self.d = {}
        for k, v in pairs:
            if k not in allowed:
                raise ConfigError(f"{url}: unknown option {k!r}; known: {', '.join(sorted(allowed))}")
            if k in self.d:
                raise ConfigError(f"{url}: option {k!r} given twice")
            self.d[k] = v

    def _bad(self, k, v, what):
        return ConfigError(f"{self.url}: {k}={v!r} is not {what}")

    def str(self, k, default=None):
        return self.d.get(k, default)

    def int(self, k, default):
        v = self.d.get(k)
        if v is None:
            return default
        try:
            return int(v)
        except ValueError:
            raise self._bad(k, v, "an integer") from None

    def float(self, k, default):
        v = self.d.get(k)
        if v is None:
            return default
        try:
            f = float(v)
        except ValueError:
            raise self._bad(k, v, "a number") from None
        if not math.isfinite(f):
            raise self._bad(k, v, "a finite number")
        return f

    def bool(self, k, default):
        v = self.d.get(k)
        if v is None:
            return default
        if v.lower() in _TRUE or v == "":
            return True
        if v.lower() in _FALSE:
            return False
        raise self._bad(k, v, "a boolean (1/0, true/false, yes/no)")


_COMMON = {"format", "units", "scale", "frame"}


def _decoder(o: _Opts, default_format: str, kinds, extra=()):
    spec = format_spec(o.str("format", default_format), kinds)
    scale = o.float("scale", None)
    units = o.str("units")
    if units is not None:
        if scale is not None:
            raise ConfigError(f"{o.url}: give units= or scale=, not both")
        if units not in UNITS:
            raise ConfigError(f"{o.url}: units={units!r}; known: {', '.join(UNITS)}")
        scale = UNITS[units]
    if scale is not None and not scale > 0:
        raise ConfigError(f"{o.url}: scale={scale!r} must be positive")
    options = {}
    if "station" in spec.options:
        st = o.int("station", 1)
        if not 1 <= st <= 4:
            raise ConfigError(f"{o.url}: station={st}: expected 1 .. 4")
        options["station"] = st
    elif "station" in o.d:
        raise ConfigError(f"{o.url}: station= only applies to format=fastrak")
    return Decoder(spec, scale=scale, frame=o.str("frame"), **options)


def _axes(o: _Opts, key: str):
    from .hid_source import AXES
    v = o.str(key, "")
    flags = [False] * 6
    for a in filter(None, (s.strip() for s in v.split(","))):
        if a not in AXES:
            raise ConfigError(f"{o.url}: {key}={v!r}: axis {a!r} is not one of {', '.join(AXES)}")
        flags[AXES.index(a)] = True
    return tuple(flags)


def open_source(url: str):
    """Make the source ``url`` names (not started). See the module docstring."""
    if not isinstance(url, str) or ":" not in url:
        raise ConfigError(f"source {url!r}: expected 'scheme:target?options', e.g. "
                          "'serial:/dev/ttyUSB0?format=pose', 'udp:127.0.0.1:7755', "
                          "'spacemouse:', 'replay:session.jsonl'")
    scheme, _, rest = url.partition(":")
    target, _, query = rest.partition("?")
    target = urllib.parse.unquote(target)
    if scheme == "serial":
        from .serial_source import SerialSource
        o = _Opts(url, query, _COMMON | {"baud", "timeout", "init", "station"})
        if not target:
            raise ConfigError(f"{url}: no port (e.g. serial:/dev/ttyUSB0)")
        dec = _decoder(o, "pose", ("line",))
        init = o.str("init", "").encode("latin-1")
        return SerialSource(target, dec, baud=o.int("baud", 115200),
                            timeout=o.float("timeout", 0.1), init=init, name=f"serial:{target}")
    if scheme == "udp":
        from .udp_source import DEFAULT_PORT, UdpSource
        o = _Opts(url, query, _COMMON)
        host, port = "127.0.0.1", DEFAULT_PORT
        if target:
            if target.startswith("["):
                h, _, p = target[1:].partition("]")
                host, port_s = h, p.lstrip(":")
            else:
                h, _, port_s = target.rpartition(":")
                host = h or host
                if not h and ":" not in target:   # "udp:7755" or "udp:localhost"
                    host, port_s = (host, target) if target.isdigit() else (target, "")
            if port_s:
                try:
                    port = int(port_s)
                except ValueError:
                    raise ConfigError(f"{url}: port {port_s!r} is not a number") from None
        dec = _decoder(o, "json", ("datagram", "line"))
        return UdpSource(dec, host, port, name=f"udp:{host}:{port}")
    if scheme == "spacemouse":
        from .hid_source import RecordedHidDevice, SpaceMouseSettings, SpaceMouseSource
        o = _Opts(url, query, {"backend", "speed", "turn", "sensitivity", "deadzone", "dominant",
                               "invert", "disable", "tick", "replay", "hold", "record"})
        d = SpaceMouseSettings()
        settings = SpaceMouseSettings(
            speed=o.float("speed", d.speed), turn=o.float("turn", d.turn),
            sensitivity=o.float("sensitivity", d.sensitivity),
            deadzone=o.float("deadzone", d.deadzone), dominant=o.bool("dominant", False),
            invert=_axes(o, "invert"), enable=tuple(not f for f in _axes(o, "disable")),
            tick_hz=o.float("tick", d.tick_hz))
        replay = o.str("replay")
        device = RecordedHidDevice(replay, hold=o.bool("hold", True)) if replay else None
        return SpaceMouseSource(settings, backend=o.str("backend", "auto"),
                                path=target or None, device=device, record=o.str("record"))
    if scheme == "replay":
        from .replay import ReplaySource
        o = _Opts(url, query, {"speed", "loop"})
        if not target:
            raise ConfigError(f"{url}: no session file (e.g. replay:session.jsonl)")
        return ReplaySource(target, speed=o.float("speed", 1.0), loop=o.bool("loop", False))
    raise ConfigError(f"{url}: unknown scheme {scheme!r}; known: serial, udp, spacemouse, replay")
