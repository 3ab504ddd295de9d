"""Recording a live source to a session file and replaying it with its timing."""

import json
import socket
import time

import pytest

from FacetonWorkbench.devices import (DeviceNotFound, FormatError, PoseStream, Recorder,
                                      load_session, open_source)
from FacetonWorkbench.devices.pose import quat_from_axis_angle
from device_helpers import Collector, approx_tuple, same_rotation, wait_for


def record_udp_session(path, n=40, gap=0.01):
    """Feed a real UDP source n poses (with a button press and release) and record it."""
    src = open_source("udp:127.0.0.1:0?format=json")
    src.start()
    assert src.wait_connected(5)
    rec = Recorder(src, str(path), label="udp test bridge")
    sent = []
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for i in range(n):
            q = quat_from_axis_angle((0, 0, 1), i * 0.05)
            b = 1 if 10 <= i < 20 else 0
            s.sendto(json.dumps({"p": [i, 2 * i, -i], "q": list(q), "b": b}).encode(), src.address)
            sent.append(((float(i), 2.0 * i, -float(i)), q, b))
            assert wait_for(lambda: src.status().samples == i + 1), src.status()
            time.sleep(gap)
    rec.close()
    assert src.stop()
    return sent


def test_round_trip_poses_buttons_and_timing(tmp_path):
    path = tmp_path / "session.jsonl"
    sent = record_udp_session(path)
    header, records = load_session(str(path))
    assert header["faceton_session"] == 1 and header["source"] == "udp test bridge"
    poses = [r for r in records if r[0] == "pose"]
    buttons = [r for r in records if r[0] == "button"]
    assert len(poses) == len(sent)
    assert [(b[2], b[3]) for b in buttons] == [(0, True), (0, False)]
    span = poses[-1][1]
    assert span >= 0.01 * (len(sent) - 1)               # recorded gaps are kept

    replay = open_source(f"replay:{path}")
    got, events = Collector(), Collector()
    stream = PoseStream(replay, got, rate_hz=10000, on_event=events)
    t0 = time.monotonic()
    stream.start()
    try:
        assert wait_for(lambda: replay.status().state == "finished", 10)
        elapsed = time.monotonic() - t0
        assert elapsed >= span                         # played with its timing, not at once
        assert wait_for(lambda: len(events) == 2)
        assert replay.status().samples == len(sent)
        # The stream hands poses over on its own thread, so the final one may arrive a little
        # after the source says "finished"; it must arrive, and be the last one sent.
        final = lambda: got.last is not None and approx_tuple(got.last.position, sent[-1][0])
        assert wait_for(final), got.last
        assert same_rotation(got.last.rotation, sent[-1][1])
        assert [(e.button, e.pressed) for e in events.items] == [(0, True), (0, False)]
        assert replay.status().malformed == 0
    finally:
        assert stream.stop()


def test_replay_is_faster_with_speed_and_loops(tmp_path):
    path = tmp_path / "s.jsonl"
    path.write_text('{"faceton_session": 1, "source": "hand"}\n'
                    '{"t": 0.0, "p": [0, 0, 0], "q": [1, 0, 0, 0]}\n'
                    '{"t": 0.02, "p": [1, 0, 0], "q": [1, 0, 0, 0]}\n')
    src = open_source(f"replay:{path}?speed=2&loop=1")
    src.start()
    try:
        assert wait_for(lambda: src.status().samples >= 8)
        assert src.status().state == "connected"     # looping never finishes
    finally:
        assert src.stop()


@pytest.mark.parametrize("text, what", [
    ('{"nope": 1}\n', "line 1: not a Faceton session"),
    ('{"faceton_session": 1}\n{"t": 0, "p": [0, 0], "q": [1, 0, 0, 0]}\n', "line 2: pose record"),
    ('{"faceton_session": 1}\n{"t": 1, "p": [0, 0, 0], "q": [1, 0, 0, 0]}\n'
     '{"t": 0.5, "p": [0, 0, 0], "q": [1, 0, 0, 0]}\n', "line 3: 't' is 0.5"),
    ('{"faceton_session": 1}\n{"t": 0, "button": 40, "pressed": true}\n', "line 2: button"),
    ('{"faceton_session": 1}\n\n{"t": 0, "p": [0, 0, 0], "q": [0, 0, 0, 0]}\n', "line 3"),
    ('{"faceton_session": 1}\nnot json\n', "line 2: not JSON"),
])
def test_bad_session_files_name_the_line(tmp_path, text, what):
    path = tmp_path / "bad.jsonl"
    path.write_text(text)
    with pytest.raises(FormatError, match=what):
        open_source(f"replay:{path}")


def test_missing_session_file(tmp_path):
    with pytest.raises(DeviceNotFound, match="does not exist"):
        open_source(f"replay:{tmp_path}/none.jsonl")


def test_shipped_demo_session_carries_a_faceton():
    """examples/sessions/demo-hand.jsonl: grab, carry 300 mm along +X turning 90 degrees,
    release, place; replayed 10x faster through a clutch."""
    import math
    import os
    from FacetonWorkbench.devices import Clutch, Pose
    from device_helpers import SESSIONS
    src = open_source(f"replay:{os.path.join(SESSIONS, 'demo-hand.jsonl')}?speed=10")
    clutch = Clutch(Pose((5000.0, 0.0, 0.0)))
    events = Collector()
    stream = PoseStream(src, None, rate_hz=1000, clutch=clutch, on_event=events).start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert wait_for(lambda: len(events) == 4)
        assert [(e.button, e.pressed, e.action) for e in events.items] == [
            (0, True, "hold"), (0, False, "hold"), (1, True, "place"), (1, False, "place")]
        obj = clutch.object_pose()
        assert not clutch.grabbed
        assert obj.position[0] == pytest.approx(5300.0, abs=15.0)
        assert abs(obj.position[2]) < 1e-6
        assert same_rotation(obj.rotation, quat_from_axis_angle((0, 0, 1), math.pi / 2), 1e-3)
    finally:
        assert stream.stop()


def test_recording_stops_cleanly_while_the_source_runs(tmp_path):
    """Stopping a recording of a live source (the GUI's Record button) races the reader
    thread writing the next record: every file must read back whole, with no write error."""
    path = tmp_path / "loop.jsonl"
    path.write_text('{"faceton_session": 1, "source": "hand"}\n' + "".join(
        f'{{"t": {0.001 * i:.3f}, "p": [{i}, 0, 0], "q": [1, 0, 0, 0]}}\n' for i in range(20)))
    src = open_source(f"replay:{path}?loop=1")
    src.start()
    try:
        for k in range(20):
            out = tmp_path / f"rec{k}.jsonl"
            rec = Recorder(src, str(out), label="live")
            n0 = src.status().samples
            assert wait_for(lambda: src.status().samples >= n0 + 3), src.status()
            rec.close()
            assert rec.error is None, rec.error
            header, records = load_session(str(out))
            assert header["source"] == "live" and len(records) == rec.count >= 1
        assert src.status().last_error is None
    finally:
        assert src.stop()
