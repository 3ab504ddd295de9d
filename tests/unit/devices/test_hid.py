"""SpaceMouse: the real hidapi enumerate path, report parsing, integration, diagnostics.

No SpaceMouse is attached to a test machine, so reports come from recorded byte sequences
(``examples/sessions/*.hidlog``) played through ``SpaceMouseSource``'s own read loop, and
from report bytes built to the documented layouts for the integrator.
"""

import math
import os
import struct
import subprocess
import sys

import pytest

from FacetonWorkbench.devices import ConfigError, FormatError, PoseStream, open_source
from FacetonWorkbench.devices.hid_source import (SPACEMICE, UDEV_RULE, RecordedHidDevice,
                                                 SpaceMouseIntegrator, SpaceMouseSettings,
                                                 SpaceMouseSource, diagnose_open_failure,
                                                 find_spacemice, load_backend, load_hidlog,
                                                 map_axes, not_found_message, parse_report,
                                                 processes_holding, write_hidlog)
from FacetonWorkbench.devices.pose import qangle, quat_from_axis_angle, rotate
from device_helpers import (SESSIONS, Collector, approx_tuple, run_as_nobody, same_rotation,
                            wait_for)


def r3(rid, a, b, c):
    return bytes([rid]) + struct.pack("<3h", a, b, c)


def r6(*axes):
    return bytes([1]) + struct.pack("<6h", *axes)


# --- the real enumerate path ---------------------------------------------------------------

@pytest.mark.parametrize("name", ["hidraw", "hid"])
def test_real_enumerate_with_no_device_gives_one_clear_message(name):
    backend = load_backend(name)
    assert backend.__name__ == name
    if find_spacemice(backend):
        pytest.skip("a SpaceMouse is attached to this machine")
    src = SpaceMouseSource(backend=name)
    src.start()
    try:
        assert wait_for(lambda: src.status().last_error)
        st = src.status()
        assert not st.connected and st.state in ("waiting", "connecting")
        assert st.last_error == not_found_message(backend)
        assert st.last_error.startswith("no 3Dconnexion SpaceMouse found")
        assert f"{name}.enumerate()" in st.last_error
    finally:
        assert src.stop()


def test_backend_choice():
    assert load_backend("auto").__name__ == "hidraw"     # coexists with spacenavd
    with pytest.raises(ConfigError, match="backend='usb'"):
        load_backend("usb")


def test_device_table_is_6dof_only():
    assert (0x256F, 0xC635) in SPACEMICE and (0x046D, 0xC626) in SPACEMICE
    cadmice_and_keyboards = [0xC650, 0xC651, 0xC654, 0xC664, 0xC665]
    assert not any((0x256F, p) in SPACEMICE for p in cadmice_and_keyboards)


class ListedBackend:
    """What a hidapi module's enumerate returns when devices are present (the list is data,
    the filtering under test is ``find_spacemice``'s)."""

    __name__ = "hidraw"

    def __init__(self, devices):
        self.devices = devices

    def enumerate(self, vid=0, pid=0):
        return [dict(d) for d in self.devices]


def test_find_spacemice_filters_models_and_interfaces():
    devs = [
        {"vendor_id": 0x256F, "product_id": 0xC651, "path": b"/dev/hidraw0",
         "interface_number": 0, "serial_number": "", "product_string": "CadMouse Wireless"},
        {"vendor_id": 0x256F, "product_id": 0xC635, "path": b"/dev/hidraw1",
         "interface_number": 0, "serial_number": "", "product_string": "SpaceMouse Compact"},
        {"vendor_id": 0x256F, "product_id": 0xC635, "path": b"/dev/hidraw1",
         "interface_number": 0, "serial_number": "", "product_string": "SpaceMouse Compact"},
        {"vendor_id": 0x1234, "product_id": 0xC635, "path": b"/dev/hidraw2",
         "interface_number": 0, "serial_number": "", "product_string": "keyboard"},
    ]
    found = find_spacemice(ListedBackend(devs))
    assert [d["model"] for d in found] == ["SpaceMouse Compact"]
    msg = not_found_message(ListedBackend(devs[:1]))
    assert "256f:c651 CadMouse Wireless" in msg and "not a 6-DoF device" in msg


# --- report parsing -----------------------------------------------------------------------

def test_split_reports():
    t = parse_report(r3(1, 350, -1, -350))
    assert t.kind == "translation" and t.axes == (350, -1, -350)
    r = parse_report(list(r3(2, -32768, 32767, 0)))
    assert r.kind == "rotation" and r.axes == (-32768, 32767, 0)


def test_combined_report_is_decided_by_length():
    m = parse_report(r6(1, 2, 3, -4, -5, -6))
    assert m.kind == "motion" and m.axes == (1, 2, 3, -4, -5, -6)
    # a 13-byte report 1 from a device that pads: the first 13 bytes count
    assert parse_report(r6(1, 2, 3, 4, 5, 6) + b"\x00\x00").axes == (1, 2, 3, 4, 5, 6)


def test_buttons_and_other_reports():
    assert parse_report(bytes([3, 0x05, 0x01])).buttons == 0x105
    assert parse_report(bytes([3, 0, 0, 0, 0x80])).buttons == 1 << 31
    for other in (b"", bytes([0x17, 100]), bytes([1, 2, 3]), bytes([2, 0])):
        assert parse_report(other).kind == "other"


# --- axis map and integration ----------------------------------------------------------------

def test_axis_map_into_freecad_z_up():
    s = SpaceMouseSettings(deadzone=0)
    # device: +x right, +y toward the user, +z down
    assert map_axes([350, 0, 0, 0, 0, 0], s)[0] == 1.0            # right -> +X
    assert map_axes([0, -350, 0, 0, 0, 0], s)[1] == 1.0           # push away -> +Y
    assert map_axes([0, 0, -350, 0, 0, 0], s)[2] == 1.0           # lift -> +Z
    assert map_axes([0, 0, 0, 0, 0, -350], s)[5] == 1.0           # twist CCW from above -> +Z


def test_dead_zone_rescales_from_its_edge():
    s = SpaceMouseSettings(deadzone=50)
    assert map_axes([50, -49, 0, 0, 0, 0], s)[:2] == [0.0, 0.0]
    assert map_axes([200, 0, 0, 0, 0, 0], s)[0] == pytest.approx(150 / 300)
    assert map_axes([350, 0, 0, 0, 0, 0], s)[0] == pytest.approx(1.0)


def test_invert_enable_dominant():
    s = SpaceMouseSettings(deadzone=0, invert=(True, False, False, False, False, False),
                           enable=(True, True, True, False, True, True))
    out = map_axes([350, 0, 0, 350, 0, 0], s)
    assert out[0] == -1.0 and out[3] == 0.0
    d = SpaceMouseSettings(deadzone=0, dominant=True)
    out = map_axes([100, 0, 0, 0, -300, 0], d)
    assert out == [0, 0, 0, 0, pytest.approx(300 / 350), 0]


def test_settings_are_validated():
    with pytest.raises(ConfigError, match="sensitivity"):
        SpaceMouseSettings(sensitivity=0)
    with pytest.raises(ConfigError, match="deadzone"):
        SpaceMouseSettings(deadzone=400)
    with pytest.raises(ConfigError, match="6 entries"):
        SpaceMouseSettings(invert=(True,))


def test_held_still_off_centre_keeps_moving_until_zero_report():
    s = SpaceMouseSettings(deadzone=0, speed=100.0, sensitivity=2.0, max_step=1.0)
    m = SpaceMouseIntegrator(s)
    m.feed(parse_report(r3(1, 350, 0, 0)), 10.0)
    for k in range(1, 51):                          # the device is silent: clock ticks
        m.advance(10.0 + k * 0.01)
    assert m.position[0] == pytest.approx(100.0)    # 200 mm/s for 0.5 s
    m.feed(parse_report(r3(1, 0, 0, 0)), 10.75)     # explicit zero report at 0.75 s
    assert m.position[0] == pytest.approx(150.0)
    assert not m.moving
    m.advance(20.0)
    assert m.position[0] == pytest.approx(150.0)


def test_split_translation_and_rotation_combine():
    s = SpaceMouseSettings(deadzone=0, speed=350.0, turn=90.0, max_step=1.0)
    m = SpaceMouseIntegrator(s)
    m.feed(parse_report(r3(1, 0, -350, 0)), 0.0)        # +Y at 350 mm/s
    m.feed(parse_report(r3(2, 0, 0, -350)), 0.0)        # +Z turn at 90 deg/s
    m.advance(1.0)
    assert approx_tuple(m.position, (0, 350, 0), 1e-9)
    assert same_rotation(m.rotation, quat_from_axis_angle((0, 0, 1), math.pi / 2), 1e-9)
    m.feed(parse_report(r3(1, 0, 0, 0)), 1.0)           # translation stops, rotation goes on
    m.advance(2.0)
    assert approx_tuple(m.position, (0, 350, 0), 1e-9)
    assert same_rotation(m.rotation, quat_from_axis_angle((0, 0, 1), math.pi), 1e-9)


def test_rotation_is_about_world_axes():
    s = SpaceMouseSettings(deadzone=0, turn=90.0, max_step=1.0)
    m = SpaceMouseIntegrator(s)
    m.reset(rotation=quat_from_axis_angle((1, 0, 0), math.pi / 2))   # tipped over
    m.feed(parse_report(r6(0, 0, 0, 0, 0, -350)), 0.0)
    m.advance(1.0)
    # world Z turn applied after the tip: q = Rz(90) * Rx(90)
    expect = quat_from_axis_angle((0, 0, 1), math.pi / 2)
    from FacetonWorkbench.devices.pose import qmul
    assert same_rotation(m.rotation, qmul(expect, quat_from_axis_angle((1, 0, 0), math.pi / 2)))


def test_one_step_is_capped():
    s = SpaceMouseSettings(deadzone=0, speed=100.0, max_step=0.1)
    m = SpaceMouseIntegrator(s)
    m.feed(parse_report(r3(1, 350, 0, 0)), 0.0)
    m.advance(60.0)                                   # the process was stalled for a minute
    assert m.position[0] == pytest.approx(10.0)


# --- recorded report streams through the source --------------------------------------------------

def test_recorded_compact_session_through_the_source():
    path = os.path.join(SESSIONS, "spacemouse-compact.hidlog")
    src = open_source(f"spacemouse:?replay={path}&hold=0&deadzone=0&speed=500&turn=90")
    got, events = Collector(), Collector()
    stream = PoseStream(src, got, rate_hz=1000, on_event=events, buttons=None).start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10), src.status()
        assert wait_for(lambda: len(events) == 2)
        final = src.latest()
        # 500 mm/s for 0.5 s recorded time, timed by the replay's real clock
        assert final.position[0] == pytest.approx(250.0, rel=0.15)
        assert abs(final.position[1]) < 1e-9 and abs(final.position[2]) < 1e-9
        turn = qangle((1, 0, 0, 0), final.rotation)
        assert turn == pytest.approx(math.pi / 4, rel=0.15)
        assert approx_tuple(rotate(final.rotation, (0, 0, 1)), (0, 0, 1), 1e-9)   # about Z
        assert [(e.button, e.pressed, e.action) for e in events.items] == \
            [(0, True, "hold"), (0, False, "hold")]
        n = src.status().samples
        assert n > 20          # poses were produced while the device was silent
        assert wait_for(lambda: getattr(stream.latest(), "position", None) == final.position)
    finally:
        assert stream.stop()


def test_recorded_wireless_session_combined_reports_and_dead_zone():
    path = os.path.join(SESSIONS, "spacemouse-wireless.hidlog")
    src = SpaceMouseSource(SpaceMouseSettings(deadzone=15, speed=400),
                           device=RecordedHidDevice(path, hold=False))
    src.start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10), src.status()
        p = src.latest().position
        # (350 - 15) / (350 - 15) = full speed on +Y for 0.4 s; the wobble is in the dead zone
        assert p[1] == pytest.approx(160.0, rel=0.15)
        assert p[0] == 0.0 and p[2] == 0.0 and src.latest().rotation == (1.0, 0.0, 0.0, 0.0)
        assert src.status().malformed == 0    # the battery report is not an error
    finally:
        assert src.stop()


def test_hidlog_round_trip_and_errors(tmp_path):
    reports = [(0.0, r3(1, 1, 2, 3)), (0.5, bytes([3, 1]))]
    p = tmp_path / "x.hidlog"
    write_hidlog(str(p), reports)
    assert load_hidlog(str(p)) == reports
    p.write_text("0.0 01 02\n0.5 zz\n")
    with pytest.raises(FormatError, match="line 2"):
        load_hidlog(str(p))
    p.write_text("0.5 01\n0.1 01\n")
    with pytest.raises(FormatError, match="not decrease"):
        load_hidlog(str(p))


def test_unplugged_recording_stops_motion():
    # a device lost while the cap is pushed must not keep the pose drifting
    path = os.path.join(SESSIONS, "spacemouse-compact.hidlog")
    dev = RecordedHidDevice(path, hold=False)
    dev.reports = dev.reports[:3]          # ends (EIO-like) while tx = +350 is in force
    src = SpaceMouseSource(SpaceMouseSettings(deadzone=0), device=dev)
    src.start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert not src.integrator.moving
        x = src.latest().position[0]
        assert 0.0 <= x < 25.0        # stopped at the loss, not carried on
    finally:
        assert src.stop()


# --- diagnostics for absence, permission and busy ---------------------------------------------

def test_diagnose_absent_node():
    e = diagnose_open_failure("/dev/hidraw-faceton-none", "SpaceMouse Compact")
    assert type(e).__name__ == "DeviceNotFound" and "disappeared" in str(e)


@pytest.fixture
def fake_node():
    """A root-only file under /dev/shm standing in for a /dev/hidrawN node's permissions."""
    path = f"/dev/shm/faceton-hidraw-test-{os.getpid()}"
    with open(path, "w"):
        pass
    os.chmod(path, 0o600)
    yield path
    os.unlink(path)


@pytest.mark.skipif(os.geteuid() != 0, reason="needs root to run a check as another user")
def test_permission_denied_is_told_apart_and_shows_the_udev_rule(fake_node):
    code = ("import sys\n"
            "from FacetonWorkbench.devices.hid_source import diagnose_open_failure as d\n"
            "e = d(sys.argv[1], 'SpaceMouse Compact'); print(type(e).__name__); print(e)")
    out = run_as_nobody(code, fake_node)
    kind, _, msg = out.stdout.partition("\n")
    assert kind == "DevicePermissionError", out
    assert f"permission denied opening SpaceMouse Compact at {fake_node}" in msg
    assert UDEV_RULE.strip() in msg


def test_held_by_another_program_names_it(fake_node):
    holder = subprocess.Popen([sys.executable, "-c", "import sys; f = open(sys.argv[1]);"
                               "print('open', flush=True); sys.stdin.read()", fake_node],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "open"
        assert f"[{holder.pid}]" in " ".join(processes_holding([fake_node]))
        e = diagnose_open_failure(fake_node, "SpaceMouse")
        assert type(e).__name__ == "DeviceBusy"
        assert "held by another program" in str(e) and f"[{holder.pid}]" in str(e)
    finally:
        holder.stdin.close()
        holder.wait(5)


def test_libusb_paths_are_checked_through_their_usb_node():
    from FacetonWorkbench.devices.hid_source import usb_node_for
    assert usb_node_for("0001:000a:00") == "/dev/bus/usb/001/010"
    assert usb_node_for("garbage") is None
    e = diagnose_open_failure("0063:00ff:00", "SpaceMouse Pro")      # bus 99: not there
    assert type(e).__name__ == "DeviceNotFound" and "/dev/bus/usb/099/255" in str(e)


def test_view_rotation_turns_the_caps_axes():
    s = SpaceMouseSettings(deadzone=0, speed=350.0, turn=90.0, max_step=1.0)
    m = SpaceMouseIntegrator(s)
    # a camera looking along -X (turned 90 degrees about Z from the front view)
    m.view = quat_from_axis_angle((0, 0, 1), math.pi / 2)
    m.feed(parse_report(r6(350, 0, 0, 0, 0, 0)), 0.0)       # push right
    m.advance(1.0)
    assert approx_tuple(m.position, (0, 350, 0), 1e-9)       # right on screen = world +Y
    m.view = (1.0, 0.0, 0.0, 0.0)                            # changed while the cap is held
    m.advance(2.0)
    assert approx_tuple(m.position, (350, 350, 0), 1e-9)
    src = SpaceMouseSource(device=RecordedHidDevice(os.path.join(SESSIONS,
                                                                 "spacemouse-compact.hidlog")))
    src.set_view((2.0, 0.0, 0.0, 0.0))
    assert src.integrator.view == (1.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="view rotation"):
        src.set_view((0, 0, 0, 0))
