"""pyserial sources against real pseudo-terminals: formats, garbage, baud, unplug and replug."""

import os
import subprocess
import sys
import termios

import pytest

from FacetonWorkbench.devices import ConfigError, PoseStream, open_source
from FacetonWorkbench.devices.pose import qnormalize
from device_helpers import Collector, Pty, approx_tuple, run_as_nobody, same_rotation, wait_for

S = 0.7071067811865476

# format, line the device prints, expected position (mm, Z up), expected rotation
CASES = [
    ("pose", "POSE 100.5 -20 30 0.7071 0.7071 0 0", (100.5, -20, 30), (S, S, 0, 0)),
    ("pose", "QUAT 0 0 0 1 B0", (0, 0, 0), (0, 0, 0, 1)),
    ("fastrak", "01  10.00 -20.00   1.50 0.7071 0.0000 0.0000 0.7071",
     (254.0, 508.0, -38.1), (S, 0, 0, -S)),
    ("bno055", "Quaternion: 0.7071, 0.0000, 0.7071, 0.0000", (0, 0, 0), (S, 0, S, 0)),
    ("razor", "#YPR=0.00,0.00,180.00", (0, 0, 0), (0, 1, 0, 0)),
]


def stream_on(pty, url_opts="", rate_hz=1000, **kw):
    src = open_source(f"serial:{pty.path}{url_opts}")
    got = Collector()
    stream = PoseStream(src, got, rate_hz=rate_hz, **kw).start()
    assert src.wait_connected(5), src.status()
    pty.write(b"\r\n")        # the partial line the reader discards after connecting
    return src, stream, got


@pytest.mark.parametrize("fmt, line, pos, rot", CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_every_format_over_a_pty(pty, fmt, line, pos, rot):
    src, stream, got = stream_on(pty, f"?format={fmt}")
    try:
        pty.write(line + "\r\n")
        assert wait_for(lambda: len(got) >= 1), stream.status()
        pose = got.last
        assert approx_tuple(pose.position, pos, 1e-3), pose
        assert same_rotation(pose.rotation, qnormalize(rot), 1e-6), pose
        assert stream.status().malformed == 0
        assert got.threads == {"faceton-pose-stream"}
    finally:
        assert stream.stop()


def test_garbage_partial_lines_and_noise_resynchronise(pty):
    src, stream, got = stream_on(pty, "?format=pose")
    try:
        pty.write(b"\x00\xff\xfe binary noise \x81\n")                 # not ASCII
        pty.write(b"POSE 1 2 3 1 0 0 0 B0 extra\n")                    # not a pose line
        pty.write(b"Z" * 2000)                                          # no line end at all
        pty.write(b"\nPOSE 4 5")                                        # a line in pieces
        assert wait_for(lambda: src.status().malformed >= 3)
        pty.write(b" 6 1 0 0")
        pty.write(b" 0\r\n")
        assert wait_for(lambda: len(got) >= 1), src.status()
        assert got.last.position == (4.0, 5.0, 6.0)
        st = src.status()
        assert st.malformed == 3 and st.samples == 1 and st.connected
        assert pty.path in st.last_error and "line" in st.last_error
    finally:
        assert stream.stop()


def test_baud_reaches_the_port_and_bad_values_are_refused(pty):
    src = open_source(f"serial:{pty.path}?baud=9600&timeout=0.05")
    try:
        src.start()
        assert src.wait_connected(5)
        attrs = termios.tcgetattr(pty.slave)     # termios is shared by every fd of the tty
        assert attrs[4] == termios.B9600 and attrs[5] == termios.B9600
        assert "9600 baud" in src.status().device
    finally:
        assert src.stop()
    with pytest.raises(ConfigError, match="baud=12345"):
        open_source(f"serial:{pty.path}?baud=12345")
    with pytest.raises(ConfigError, match="'fast' is not an integer"):
        open_source(f"serial:{pty.path}?baud=fast")
    with pytest.raises(ConfigError, match="timeout=0"):
        open_source(f"serial:{pty.path}?timeout=0")
    with pytest.raises(ConfigError, match="unknown option 'bauds'"):
        open_source(f"serial:{pty.path}?bauds=9600")
    with pytest.raises(ConfigError, match="unknown format='nmea'"):
        open_source(f"serial:{pty.path}?format=nmea")


def test_silent_port_with_long_timeout_still_stops(pty):
    # a 5 s read timeout: stop() must not wait for it (cancel_read wakes the reader)
    src, stream, got = stream_on(pty, "?timeout=5")
    st = stream.status()
    assert st.connected and st.samples == 0 and st.last_error is None
    assert stream.stop(timeout=2.0)
    assert not src.running


def test_init_string_is_sent_on_connect(pty):
    # the Fastrak set-up from docs/devices.md: output list 2,11 then continuous mode
    src = open_source(f"serial:{pty.path}?format=fastrak&init=O1,2,11,1%0DC")
    try:
        src.start()
        assert src.wait_connected(5)
        got = b""
        while len(got) < 11 and wait_for(lambda: _readable(pty.master)):
            got += os.read(pty.master, 64)
        assert got == b"O1,2,11,1\rC"
    finally:
        assert src.stop()


def _readable(fd):
    import select
    return bool(select.select([fd], [], [], 0)[0])


def test_buttons_in_lines_become_events(pty):
    events = Collector()
    src, stream, got = stream_on(pty, "?format=pose", on_event=events)
    try:
        pty.write("QUAT 1 0 0 0 B2\r\nQUAT 1 0 0 0 B0\r\n")
        assert wait_for(lambda: len(events) >= 2)
        assert [(e.button, e.pressed, e.action) for e in events.items] == \
            [(1, True, "place"), (1, False, "place")]
    finally:
        assert stream.stop()


def test_unplug_and_replug_while_streaming(tmp_path):
    link = str(tmp_path / "ttyTRACKER")       # like a udev /dev/serial/by-id/ link
    first = Pty()
    os.symlink(first.path, link)
    src = open_source(f"serial:{link}?format=pose&timeout=0.05")
    got = Collector()
    stream = PoseStream(src, got, rate_hz=1000).start()
    second = None
    try:
        assert src.wait_connected(5)
        first.write("\r\nPOSE 1 1 1 1 0 0 0\r\n")
        assert wait_for(lambda: len(got) >= 1)
        first.unplug()
        assert wait_for(lambda: not src.status().connected)
        st = src.status()
        assert st.state in ("waiting", "connecting") and link in st.last_error
        second = Pty()
        tmp = link + ".new"
        os.symlink(second.path, tmp)
        os.replace(tmp, link)
        assert wait_for(lambda: src.status().reconnects == 1 and src.status().connected)
        second.write("\r\nPOSE 2 2 2 1 0 0 0\r\n")
        assert wait_for(lambda: got.last.position == (2.0, 2.0, 2.0)), src.status()
        assert src.status().samples == 2
    finally:
        assert stream.stop()
        first.close()
        if second:
            second.close()


def test_missing_port_gives_one_clear_message():
    src = open_source("serial:/dev/ttyFACETON-none?format=pose")
    try:
        src.start()
        assert wait_for(lambda: src.status().last_error)
        msg = src.status().last_error
        assert msg.startswith("serial port /dev/ttyFACETON-none does not exist")
        assert not src.status().connected
    finally:
        assert src.stop()


def test_port_held_by_another_program(pty):
    holder = subprocess.Popen(
        [sys.executable, "-c", "import serial, sys; s = serial.Serial(sys.argv[1], exclusive=True);"
         " print('open', flush=True); sys.stdin.read()", pty.path],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "open"
        src = open_source(f"serial:{pty.path}")
        src.start()
        try:
            assert wait_for(lambda: src.status().last_error)
            msg = src.status().last_error
            assert "held by another program" in msg and f"[{holder.pid}]" in msg, msg
        finally:
            assert src.stop()
    finally:
        holder.stdin.close()
        holder.wait(5)


@pytest.mark.skipif(os.geteuid() != 0, reason="needs root to run a check as another user")
def test_permission_denied_names_the_fix(pty):
    os.chmod(pty.path, 0o600)
    code = ("import sys, serial\n"
            "from FacetonWorkbench.devices.serial_source import classify_serial_error\n"
            "try:\n serial.Serial(sys.argv[1])\n"
            "except serial.SerialException as e:\n print(classify_serial_error(sys.argv[1], e))")
    out = run_as_nobody(code, pty.path)
    assert out.stdout.startswith(f"permission denied on {pty.path}"), out
    assert "dialout" in out.stdout
