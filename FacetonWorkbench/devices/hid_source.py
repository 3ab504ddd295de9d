"""3Dconnexion SpaceMouse over hidapi: finding the device, parsing reports, integrating.

Backends. Debian's ``python3-hid`` (cython-hidapi) ships two modules with the same API:
``hidraw`` talks to ``/dev/hidrawN`` and coexists with spacenavd and the kernel's input
driver; ``hid`` uses libusb and detaches the kernel driver, so spacenavd loses the device
while we hold it. ``backend="auto"`` (the default) uses ``hidraw`` and falls back to ``hid``
only when ``hidraw`` cannot be imported.

Reports (velocities, not positions; the numbers are signed 16-bit little-endian and
reach about +-350 at full deflection, +-500 on some models):

* split layout (SpaceNavigator, SpaceExplorer, SpacePilot, SpaceMouse Pro, Compact ...):
  report 1 = ``01 tx ty tz`` (7 bytes), report 2 = ``02 rx ry rz`` (7 bytes);
* combined layout (SpaceMouse Wireless, Pro Wireless, Enterprise): report 1 is 13 bytes,
  ``01 tx ty tz rx ry rz``; decided by the length of each report, not by product id, so
  firmware that switches layouts still parses;
* report 3 = button bitmask, little-endian over the remaining bytes (bit i = button i).
  Other report ids (battery 0x17, ...) are ignored.

Device frame: +x right, +y toward the user, +z down (push the cap down for +z); rotations
about the same axes, right-handed. FreeCAD's world, seen in its front view, has +X right,
+Y away from the user, +Z up, so the map is the half turn about X: ``(x, -y, -z)`` for both
translation and rotation (it is a proper rotation, so axial vectors map the same way).
Pushing the cap away moves +Y, lifting it moves +Z, twisting it counter-clockwise seen
from above turns about +Z.

Integration. The device reports only changes: held still off-centre it goes silent. So
the integrator keeps the last velocity and integrates it on a clock (every report and every
read timeout, ``tick_hz`` while moving) until an explicit all-zero report (or loss of the
device) stops it. One step is capped at ``max_step`` seconds, so a stalled process does not
fling the pose away when it wakes.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass
from typing import Optional

from .errors import ConfigError, DeviceBusy, DeviceDisconnected, DeviceNotFound, \
    DevicePermissionError
from .pose import IDENTITY, Pose, qmul, qnormalize, quat_from_rotvec, rotate
from .diagnostics import processes_holding
from .source import Source

VENDORS = (0x046D, 0x256F)

#: 6-DoF models (vendor, product) -> name. Not listed on purpose: the CadMouse family
#: (0x256f:0xc650, 0xc651, 0xc654, 0xc655, 0xc656, 0xc657, 0xc658) and the Keyboard Pro /
#: Numpad Pro (0x256f:0xc664, 0xc665), which share the vendor id but have no 6-DoF sensor.
SPACEMICE = {
    (0x046D, 0xC603): "SpaceMouse Plus XT USB",
    (0x046D, 0xC605): "CadMan",
    (0x046D, 0xC606): "SpaceMouse Classic USB",
    (0x046D, 0xC621): "SpaceBall 5000",
    (0x046D, 0xC623): "SpaceTraveler",
    (0x046D, 0xC625): "SpacePilot",
    (0x046D, 0xC626): "SpaceNavigator",
    (0x046D, 0xC627): "SpaceExplorer",
    (0x046D, 0xC628): "SpaceNavigator for Notebooks",
    (0x046D, 0xC629): "SpacePilot Pro",
    (0x046D, 0xC62B): "SpaceMouse Pro",
    (0x256F, 0xC62E): "SpaceMouse Wireless (cable)",
    (0x256F, 0xC62F): "SpaceMouse Wireless (receiver)",
    (0x256F, 0xC631): "SpaceMouse Pro Wireless (cable)",
    (0x256F, 0xC632): "SpaceMouse Pro Wireless (receiver)",
    (0x256F, 0xC633): "SpaceMouse Enterprise",
    (0x256F, 0xC635): "SpaceMouse Compact",
    (0x256F, 0xC636): "SpaceMouse Module",
    (0x256F, 0xC652): "3Dconnexion Universal Receiver",
}

UDEV_RULE = """\
# /etc/udev/rules.d/69-faceton-3dconnexion.rules  (then: sudo udevadm control --reload
# && sudo udevadm trigger, and unplug/replug the device)
KERNEL=="hidraw*", ATTRS{idVendor}=="256f", MODE="0660", TAG+="uaccess"
KERNEL=="hidraw*", ATTRS{idVendor}=="046d", ATTRS{idProduct}=="c6[02][0-9a-f]", MODE="0660", TAG+="uaccess"
"""

FULL_SCALE = 350.0


# --- report parsing -----------------------------------------------------------------------

def _i16(b, i):
    v = b[i] | (b[i + 1] << 8)
    return v - 0x10000 if v & 0x8000 else v


@dataclass(frozen=True)
class Report:
    """One parsed HID report: ``kind`` is "translation", "rotation", "motion" (combined
    six axes), "buttons" or "other"; ``axes`` the raw values, ``buttons`` the bitmask."""

    kind: str
    axes: tuple = ()
    buttons: int = 0


def parse_report(data) -> Report:
    """Parse one report (a sequence of byte values starting with the report id).

    Short or unknown reports are ``Report("other")``: HID devices legitimately send
    reports we have no use for, so they are not errors.
    """
    n = len(data)
    if n == 0:
        return Report("other")
    rid = data[0]
    if rid == 1:
        if n >= 13:
            return Report("motion", (_i16(data, 1), _i16(data, 3), _i16(data, 5),
                                     _i16(data, 7), _i16(data, 9), _i16(data, 11)))
        if n >= 7:
            return Report("translation", (_i16(data, 1), _i16(data, 3), _i16(data, 5)))
    elif rid == 2 and n >= 7:
        return Report("rotation", (_i16(data, 1), _i16(data, 3), _i16(data, 5)))
    elif rid == 3 and n >= 2:
        mask = 0
        for i, b in enumerate(data[1:9]):
            mask |= b << (8 * i)
        return Report("buttons", (), mask)
    return Report("other")


# --- settings and integration ---------------------------------------------------------------

@dataclass(frozen=True)
class SpaceMouseSettings:
    """How velocities become motion.

    ``speed`` (mm/s) and ``turn`` (degrees/s) are the rates at full deflection
    (``FULL_SCALE`` counts), multiplied by ``sensitivity``. ``deadzone`` is in raw counts:
    an axis whose magnitude is below it reads 0, and the rest is rescaled so motion starts
    smoothly at the edge. ``invert`` and ``enable`` are per axis in the order
    tx ty tz rx ry rz, applied in FreeCAD's frame (after the axis map). ``dominant`` keeps only
    the axis with the largest deflection (relative to full scale), for precise single-axis
    moves.
    """

    speed: float = 500.0
    turn: float = 90.0
    sensitivity: float = 1.0
    deadzone: float = 15.0
    invert: tuple = (False,) * 6
    enable: tuple = (True,) * 6
    dominant: bool = False
    tick_hz: float = 120.0
    max_step: float = 0.1

    def __post_init__(self):
        if len(self.invert) != 6 or len(self.enable) != 6:
            raise ConfigError("invert and enable need 6 entries (tx ty tz rx ry rz)")
        for name in ("speed", "turn", "sensitivity", "tick_hz", "max_step"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ConfigError(f"spacemouse {name}={v!r}: expected a positive number")
        if not (0 <= self.deadzone < FULL_SCALE):
            raise ConfigError(f"spacemouse deadzone={self.deadzone!r}: expected 0 .. {FULL_SCALE}")


AXES = ("tx", "ty", "tz", "rx", "ry", "rz")


def map_axes(raw, settings: SpaceMouseSettings):
    """Raw device counts (tx ty tz rx ry rz) -> normalised deflections in FreeCAD's frame,
    with dead zone, enable, invert and dominant-axis applied. Returns 6 floats in [-~1.5, ~1.5]."""
    dz = settings.deadzone
    out = []
    for i, v in enumerate(raw):
        a = abs(v)
        if a <= dz:
            out.append(0.0)
            continue
        m = (a - dz) / (FULL_SCALE - dz)
        out.append(m if v > 0 else -m)
    # device frame (x right, y toward user, z down) -> FreeCAD (X right, Y away, Z up)
    out[1], out[2], out[4], out[5] = -out[1], -out[2], -out[4], -out[5]
    for i in range(6):
        if not settings.enable[i]:
            out[i] = 0.0
        elif settings.invert[i]:
            out[i] = -out[i]
    if settings.dominant:
        k = max(range(6), key=lambda i: abs(out[i]))
        out = [out[i] if i == k else 0.0 for i in range(6)]
    return out


class SpaceMouseIntegrator:
    """Turns the report stream into a pose by integrating velocities on a clock.

    ``feed(report, now)`` integrates up to ``now`` with the velocity in force, then applies
    the report; ``advance(now)`` integrates without a report (the device is silent). Both
    return True when the pose changed. Translation is applied in the world frame;
    rotation is the world-frame angular velocity (``q <- dq * q``), so turning the cap about
    its vertical axis turns the object about world Z whatever its current attitude.

    ``view`` (a unit quaternion, default identity = FreeCAD's front view) turns the cap's
    axes before they act: a GUI that sets it to the camera's rotation makes "push away"
    mean "into the screen" in any view. It is read at every step, so changing it from
    another thread (one reference assignment) takes effect even while the device is silent.
    """

    def __init__(self, settings: Optional[SpaceMouseSettings] = None):
        self.settings = settings or SpaceMouseSettings()
        self.raw = [0, 0, 0, 0, 0, 0]
        self.position = [0.0, 0.0, 0.0]
        self.rotation = IDENTITY
        self.buttons = 0
        self._t: Optional[float] = None
        self._vel = (0.0,) * 6   # mm/s and rad/s along the cap's axes (front view)
        self.view = IDENTITY

    @property
    def moving(self) -> bool:
        return any(self._vel)

    def reset(self, position=(0.0, 0.0, 0.0), rotation=IDENTITY) -> None:
        self.position = list(position)
        self.rotation = tuple(rotation)

    def _velocity(self):
        s = self.settings
        d = map_axes(self.raw, s)
        k = s.speed * s.sensitivity
        w = math.radians(s.turn) * s.sensitivity
        return (d[0] * k, d[1] * k, d[2] * k, d[3] * w, d[4] * w, d[5] * w)

    def advance(self, now: float) -> bool:
        t0, self._t = self._t, now
        if t0 is None or not self.moving:
            return False
        dt = min(max(0.0, now - t0), self.settings.max_step)
        if dt == 0.0:
            return False
        v = self._vel
        view = self.view
        t = (v[0], v[1], v[2]) if view == IDENTITY else rotate(view, v[:3])
        p = self.position
        p[0] += t[0] * dt
        p[1] += t[1] * dt
        p[2] += t[2] * dt
        if v[3] or v[4] or v[5]:
            w = (v[3], v[4], v[5]) if view == IDENTITY else rotate(view, v[3:])
            dq = quat_from_rotvec(w[0] * dt, w[1] * dt, w[2] * dt)
            self.rotation = qnormalize(qmul(dq, self.rotation))
        return True

    def feed(self, report: Report, now: float) -> bool:
        changed = self.advance(now)
        if report.kind == "motion":
            self.raw = list(report.axes)
        elif report.kind == "translation":
            self.raw[0:3] = report.axes
        elif report.kind == "rotation":
            self.raw[3:6] = report.axes
        elif report.kind == "buttons":
            self.buttons = report.buttons
            return changed
        else:
            return changed
        self._vel = self._velocity()
        return changed

    def stop(self, now: float) -> None:
        """The device went away: integrate to ``now`` and hold still."""
        self.advance(now)
        self.raw = [0, 0, 0, 0, 0, 0]
        self._vel = (0.0,) * 6

    def pose(self, timestamp: float, source: str = "") -> Pose:
        return Pose(tuple(self.position), self.rotation, timestamp, self.buttons, source)


# --- finding and opening devices ------------------------------------------------------------

def load_backend(name: str = "auto"):
    """The cython-hidapi module for ``name`` ("auto", "hidraw" or "hid")."""
    if name not in ("auto", "hidraw", "hid"):
        raise ConfigError(f"backend={name!r}: expected 'auto', 'hidraw' or 'hid'")
    order = ("hidraw", "hid") if name == "auto" else (name,)
    for mod in order:
        try:
            return __import__(mod)
        except ImportError:
            continue
    raise DeviceNotFound("the SpaceMouse needs cython-hidapi (Debian: apt install python3-hid; "
                         f"module {' or '.join(order)} not importable)")


def find_spacemice(backend) -> list:
    """The 6-DoF 3Dconnexion devices ``backend.enumerate()`` lists, as hidapi dicts with a
    ``"model"`` name added; one entry per device (the first interface that has reports)."""
    found = []
    seen = set()
    for d in backend.enumerate(0, 0):
        key = (d.get("vendor_id"), d.get("product_id"))
        if key not in SPACEMICE:
            continue
        ident = (key, d.get("serial_number"), d.get("interface_number"))
        if ident in seen:
            continue
        seen.add(ident)
        d = dict(d)
        d["model"] = SPACEMICE[key]
        found.append(d)
    return found


def not_found_message(backend) -> str:
    """The message for "enumerate found no 6-DoF device", with what it did find."""
    listed = _safe_enumerate(backend)
    ours = [d for d in listed if d.get("vendor_id") in VENDORS]
    mod = getattr(backend, "__name__", "hid")
    hint = ""
    if ours:
        hint = (" Found only other 3Dconnexion devices (" + ", ".join(
            f"{d.get('vendor_id', 0):04x}:{d.get('product_id', 0):04x} "
            f"{d.get('product_string') or ''}".strip() for d in ours) +
            "): a CadMouse or keyboard is not a 6-DoF device.")
    elif mod == "hidraw" and not _has_hidraw_nodes():
        hint = " This system has no /dev/hidraw* nodes at all (no HID device, or a container)."
    return (f"no 3Dconnexion SpaceMouse found: {mod}.enumerate() lists {len(listed)} HID "
            f"device(s), none with vendor 046d/256f and a 6-DoF product id. Plug it in "
            f"(check 'lsusb | grep -i 3dconnexion').{hint}")


def _safe_enumerate(backend):
    try:
        return backend.enumerate(0, 0)
    except Exception:
        return []


def _has_hidraw_nodes() -> bool:
    try:
        return any(n.startswith("hidraw") for n in os.listdir("/dev"))
    except OSError:
        return False


def usb_node_for(libusb_path: str) -> Optional[str]:
    """``/dev/bus/usb/BBB/DDD`` for hidapi-libusb's path ``"bbbb:dddd:ii"`` (hex), or None."""
    parts = libusb_path.split(":")
    try:
        bus, addr = int(parts[0], 16), int(parts[1], 16)
    except (IndexError, ValueError):
        return None
    return f"/dev/bus/usb/{bus:03d}/{addr:03d}"


def diagnose_open_failure(path: str, model: str = "SpaceMouse") -> Exception:
    """One clear error for a device that enumerate listed but open refused: absent (gone
    meanwhile), permission denied (with the udev rule), or held by another program (with its
    name and pid). ``path`` is a hidraw node, or hidapi-libusb's ``bus:device:interface``,
    which is checked through its ``/dev/bus/usb`` node."""
    node = path if path.startswith("/") else usb_node_for(path)
    libusb = node is not path
    if node is None:
        return DeviceBusy(f"cannot open {model} at {path}; another program may hold it")
    if not os.path.exists(node):
        return DeviceNotFound(f"{model} at {node} disappeared before it could be opened "
                              "(unplugged?)")
    if not os.access(node, os.R_OK | os.W_OK):
        return DevicePermissionError(
            f"permission denied opening {model} at {node}: the device is there but this "
            f"user may not read it. Install this udev rule:\n{UDEV_RULE}")
    holders = processes_holding([node])
    if holders:
        how = " (libusb needs the interface to itself; backend=hidraw shares it)" if libusb else ""
        return DeviceBusy(f"{model} at {node} is held by another program "
                          f"({', '.join(holders)}){how}; close it and the device reconnects")
    return DeviceBusy(f"cannot open {model} at {node} although it exists and is readable; "
                      "another program (spacenavd, a 3Dconnexion driver) may hold it")


# --- recorded reports ----------------------------------------------------------------------

class EndOfRecording(OSError):
    """A recorded report stream has no more reports (and is not held open)."""


class RecordedHidDevice:
    """A recorded report stream with the read API of a cython-hidapi ``device``.

    File format (``.hidlog``, text): one report per line, ``<seconds> <hex bytes>``, seconds
    since the start of the recording, e.g. ``0.016 01 5e 01 00 00 00 00``; ``#`` starts a
    comment. ``read(max_length, timeout_ms)`` returns the next report as a list of ints when
    its time has come, waiting at most ``timeout_ms``, or ``[]`` on timeout, like hidapi. At
    the end it raises ``EndOfRecording`` (an ``OSError``, what an unplugged device raises) and
    the source finishes, unless ``hold`` is set, in which case it stays silent like a device
    at rest.
    """

    def __init__(self, path: str, speed: float = 1.0, hold: bool = True):
        self.path = path
        self.speed = speed
        self.hold = hold
        self.reports = load_hidlog(path)
        self._i = 0
        self._t0 = None
        self.closed = False

    def read(self, max_length: int, timeout_ms: int = 0):
        if self.closed:
            raise OSError("read error: device closed")
        now = time.monotonic()
        if self._t0 is None:
            self._t0 = now
        if self._i >= len(self.reports):
            if not self.hold:
                raise EndOfRecording(f"end of recording {self.path}")
            time.sleep(timeout_ms / 1000.0)
            return []
        t, data = self.reports[self._i]
        due = self._t0 + t / self.speed
        wait = due - now
        if wait > timeout_ms / 1000.0:
            time.sleep(timeout_ms / 1000.0)
            return []
        if wait > 0:
            time.sleep(wait)
        self._i += 1
        return list(data[:max_length])

    @property
    def finished(self) -> bool:
        return self._i >= len(self.reports)

    def close(self) -> None:
        self.closed = True


class RecordingHidDevice:
    """Wraps an open hidapi device and appends every report it reads to a ``.hidlog`` file,
    so a session with real hardware can be replayed later through ``RecordedHidDevice``."""

    def __init__(self, device, path: str):
        self.device = device
        self.path = path
        self._f = open(path, "w", encoding="ascii")
        self._t0 = None

    def read(self, max_length: int, timeout_ms: int = 0):
        data = self.device.read(max_length, timeout_ms)
        if data:
            now = time.monotonic()
            if self._t0 is None:
                self._t0 = now
            self._f.write(f"{now - self._t0:.4f} {' '.join(f'{b:02x}' for b in data)}\n")
        return data

    def close(self) -> None:
        try:
            self._f.close()
        finally:
            self.device.close()


def load_hidlog(path: str) -> list:
    """``[(seconds, bytes), ...]`` from a ``.hidlog`` file; ``FormatError`` with the line."""
    from .errors import FormatError
    out = []
    last = 0.0
    with open(path, encoding="ascii") as f:
        for n, line in enumerate(f, 1):
            s = line.split("#", 1)[0].strip()
            if not s:
                continue
            parts = s.split()
            try:
                t = float(parts[0])
                data = bytes(int(h, 16) for h in parts[1:])
            except ValueError:
                raise FormatError(f"expected '<seconds> <hex bytes>', got {s[:40]!r}",
                                  f"{path} line {n}") from None
            if not data or not math.isfinite(t) or t < last:
                raise FormatError("time must be finite and not decrease, and a report needs "
                                  "at least one byte", f"{path} line {n}")
            last = t
            out.append((t, data))
    return out


def write_hidlog(path: str, reports) -> None:
    """Write ``[(seconds, bytes), ...]`` as a ``.hidlog``."""
    with open(path, "w", encoding="ascii") as f:
        for t, data in reports:
            f.write(f"{t:.4f} {' '.join(f'{b:02x}' for b in data)}\n")


# --- the source ------------------------------------------------------------------------------

class SpaceMouseSource(Source):
    """A SpaceMouse as a pose source: integrated velocities, plus its buttons.

    ``device`` may be given (an object with cython-hidapi's ``read``/``close``, such as
    ``RecordedHidDevice``); otherwise the first 6-DoF device that ``backend`` enumerates is
    opened (``path`` picks one by its hidraw node or libusb path; ``record`` names a
    ``.hidlog`` file that receives every report read). The pose starts at the
    origin with identity rotation; ``integrator.reset()`` moves it.
    """

    kind = "spacemouse"

    def __init__(self, settings: Optional[SpaceMouseSettings] = None, backend: str = "auto",
                 path: Optional[str] = None, device=None, record: Optional[str] = None,
                 name: str = ""):
        super().__init__(name or "spacemouse")
        self.record = record
        self.settings = settings or SpaceMouseSettings()
        self.integrator = SpaceMouseIntegrator(self.settings)
        self.backend_name = backend
        self.path = path
        self._given = device
        if device is None:
            load_backend(backend)   # fail now if python3-hid is missing: a config problem
        self.read_timeout_idle_ms = 100

    def _finite(self) -> bool:
        return isinstance(self._given, RecordedHidDevice) and not self._given.hold

    def set_view(self, rotation) -> None:
        """Make the cap's axes follow a camera rotation (unit quaternion); any thread."""
        self.integrator.view = qnormalize(rotation, "view rotation")

    def _connect(self):
        if self._given is not None:
            self._set_device(f"recorded reports {getattr(self._given, 'path', '')}")
            return self._given
        backend = load_backend(self.backend_name)
        devices = find_spacemice(backend)
        if self.path is not None:
            want = self.path.encode() if isinstance(self.path, str) else self.path
            devices = [d for d in devices if d.get("path") == want]
        if not devices:
            raise DeviceNotFound(not_found_message(backend) if self.path is None else
                                 f"no SpaceMouse at {self.path}")
        d = devices[0]
        path = d["path"]
        dev = backend.device()
        try:
            dev.open_path(path)
        except (OSError, IOError):
            raise diagnose_open_failure(path.decode(errors="replace"), d["model"]) from None
        self._set_device(f"{d['model']} ({d['vendor_id']:04x}:{d['product_id']:04x}) at "
                         f"{path.decode(errors='replace')} via {backend.__name__}")
        return RecordingHidDevice(dev, self.record) if self.record else dev

    def _disconnect(self, dev) -> None:
        self._halt()
        if dev is not self._given:
            dev.close()

    def _halt(self) -> None:
        """The device is gone: integrate up to now, hold still, publish where it stopped."""
        integ = self.integrator
        if integ.moving:
            now = time.monotonic()
            integ.stop(now)
            self._publish(integ.pose(now, self.name))

    def _read_loop(self, dev) -> None:
        integ = self.integrator
        tick_ms = max(1, int(1000.0 / self.settings.tick_hz))
        stopping = self._stopping
        name = self.name
        while not stopping.is_set():
            timeout = tick_ms if integ.moving else self.read_timeout_idle_ms
            try:
                data = dev.read(64, timeout)
            except EndOfRecording:
                self._halt()
                return
            except (OSError, IOError, ValueError) as e:
                raise DeviceDisconnected(f"SpaceMouse lost ({e}); reconnecting when it comes "
                                         "back") from None
            now = time.monotonic()
            if data:
                rep = parse_report(data)
                changed = integ.feed(rep, now)
                if rep.kind == "buttons":
                    self._set_buttons(rep.buttons, now)
                    changed = True
                elif rep.kind == "other":
                    pass
                else:
                    changed = True   # a new velocity is news even before it moved anything
            else:
                changed = integ.advance(now)
            if changed:
                self._publish(integ.pose(now, name))
