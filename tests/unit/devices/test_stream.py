"""PoseStream: rate limiting without stale samples, threads, failures, shutdown; the
clutch and the button map; One Euro smoothing; source URLs."""

import json
import math
import random
import socket
import threading
import time

import pytest

from FacetonWorkbench.devices import (ButtonMap, Clutch, ConfigError, OneEuroPose, Pose,
                                      PoseStream, Source, open_source)
from FacetonWorkbench.devices.pose import quat_from_axis_angle
from device_helpers import Collector, approx_tuple, same_rotation, wait_for


def write_session(path, poses, buttons=()):
    """poses: [(t, p, q)], buttons: [(t, index, pressed)] -> a session file."""
    recs = [{"t": t, "p": list(p), "q": list(q)} for t, p, q in poses]
    recs += [{"t": t, "button": b, "pressed": pr} for t, b, pr in buttons]
    recs.sort(key=lambda r: r["t"])
    with open(path, "w") as f:
        f.write(json.dumps({"faceton_session": 1, "source": "test"}) + "\n")
        for r in recs:
            f.write(json.dumps(r) + "\n")
    return str(path)


def line_session(tmp_path, n=400, dt=0.0025):
    return write_session(tmp_path / "line.jsonl",
                         [(i * dt, (float(i), 0.0, 0.0), (1, 0, 0, 0)) for i in range(n)])


# --- rate and freshness ------------------------------------------------------------------------

def test_rate_is_bounded_and_the_newest_pose_wins(tmp_path):
    src = open_source(f"replay:{line_session(tmp_path)}")      # 400 poses at 400 Hz
    got = Collector()
    stream = PoseStream(src, got, rate_hz=20)
    t0 = time.monotonic()
    stream.start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert wait_for(lambda: got.last is not None and got.last.position[0] == 399.0)
        elapsed = time.monotonic() - t0
        n = len(got)
        assert 2 <= n <= elapsed * 20 + 2, (n, elapsed)
        xs = [p.position[0] for p in got.items]
        assert xs == sorted(xs) and len(set(xs)) == n            # never an old one again
        assert stream.status().delivered == n
    finally:
        assert stream.stop()


def test_a_slow_consumer_gets_fresh_poses_not_a_backlog(tmp_path):
    src = open_source(f"replay:{line_session(tmp_path)}")
    seen = []

    def slow(pose):
        seen.append((pose.position[0], src.latest().position[0]))
        time.sleep(0.05)

    stream = PoseStream(src, slow, rate_hz=1000).start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert wait_for(lambda: seen and seen[-1][0] == 399.0, 5)
        assert len(seen) < 100                  # far fewer callbacks than the 400 samples
        # each delivered pose was the newest one when the dispatcher took it
        gaps = [newest - got for got, newest in seen]
        assert max(gaps) < 400 and sum(gaps) / len(gaps) < 30
    finally:
        assert stream.stop()


def test_callback_runs_on_the_stream_thread_and_poll_sees_each_pose_once(tmp_path):
    src = open_source(f"replay:{line_session(tmp_path, n=5, dt=0.01)}")
    got = Collector()
    stream = PoseStream(src, got, rate_hz=1000).start()
    try:
        assert wait_for(lambda: got.last is not None and got.last.position[0] == 4.0)
        assert got.threads == {"faceton-pose-stream"}
        p = stream.poll()
        assert p is not None and p.position[0] == 4.0
        assert stream.poll() is None and stream.latest() is p
    finally:
        assert stream.stop()


def test_without_callback_a_timer_can_pull(tmp_path):
    src = open_source(f"replay:{line_session(tmp_path, n=3, dt=0.01)}")
    stream = PoseStream(src, rate_hz=1000).start()
    try:
        assert wait_for(lambda: (stream.latest() or Pose()).position[0] == 2.0)
    finally:
        assert stream.stop()


# --- failures and shutdown ---------------------------------------------------------------------

def test_a_raising_callback_does_not_stop_the_stream():
    # one pose at a time over UDP, each waited for: the stream must deliver the next pose
    # after the callback raised (a replay could be delivered to a slow thread as one pose)
    src = open_source("udp:127.0.0.1:0?format=json")
    calls = []

    def bad(pose):
        calls.append(pose)
        raise RuntimeError("consumer bug")

    stream = PoseStream(src, bad, rate_hz=1000).start()
    try:
        assert src.wait_connected(10), src.status()
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for i in range(3):
                s.sendto(json.dumps({"p": [i, 0, 0], "q": [1, 0, 0, 0]}).encode(), src.address)
                # the error is counted after the callback returned: wait for both
                assert wait_for(lambda: calls and calls[-1].position[0] == i and
                                stream.status().callback_errors == i + 1), stream.status()
        st = stream.status()
        assert st.callback_errors == len(calls) == 3
        assert st.last_error == "PoseStream callback raised RuntimeError: consumer bug"
    finally:
        assert stream.stop()


class BrokenSource(Source):
    """A source whose device fails in a way no handler expects (a bug in a driver)."""

    kind = "broken"
    backoff_max = 0.05

    def _connect(self):
        return object()

    def _read_loop(self, handle):
        self._publish(Pose((1, 2, 3), timestamp=time.monotonic()))
        raise ZeroDivisionError("driver bug")


def test_a_failing_source_never_kills_the_consumer():
    src = BrokenSource("broken")
    got = Collector()
    stream = PoseStream(src, got, rate_hz=1000).start()
    try:
        assert wait_for(lambda: src.status().reconnects >= 3)
        st = stream.status()
        assert st.last_error == "broken: ZeroDivisionError: driver bug"
        assert stream._thread.is_alive() and src.running
        assert wait_for(lambda: got.last is not None), stream.status()   # on its own thread
        assert got.last.position == (1, 2, 3)
    finally:
        assert stream.stop()
    assert not src.running and not stream._thread.is_alive()


def blocking_callback():
    """A callback that blocks (at most 10 s) until released: (callback, entered, release)."""
    entered, release = threading.Event(), threading.Event()

    def blocked(pose):
        entered.set()
        release.wait(10)

    return blocked, entered, release


def test_stop_never_hangs_on_a_blocked_callback(tmp_path):
    src = open_source(f"replay:{line_session(tmp_path, n=5, dt=0.001)}")
    blocked, entered, release = blocking_callback()
    stream = PoseStream(src, blocked, rate_hz=1000).start()
    assert entered.wait(5)
    assert stream.stop(timeout=0.2) is False    # returns, and says the callback is still busy
    # the source stopped regardless (its thread may need a moment more than 0.2 s to end
    # on a loaded machine; it must end without the callback being released)
    assert wait_for(lambda: not src.running, 10)
    assert src.status().state == "stopped"
    release.set()
    stream._thread.join(5)
    assert not stream._thread.is_alive()


def test_stop_without_start_and_twice():
    src = open_source("udp:127.0.0.1:0")
    stream = PoseStream(src)
    assert stream.stop() and stream.stop()


def test_rate_is_validated():
    with pytest.raises(ConfigError, match="rate_hz"):
        PoseStream(open_source("udp:"), rate_hz=0)


# --- clutch -----------------------------------------------------------------------------------

def D(p, q=(1, 0, 0, 0)):
    return Pose(tuple(map(float, p)), q)


def test_clutch_offset_follows_relative_to_the_grab():
    c = Clutch(D((1000, 0, 0)))
    assert c.update(D((5, 5, 5))) is None                # released: nothing moves
    c.grab()
    assert c.update(D((5, 5, 5))).position == (1000, 0, 0)
    turn = quat_from_axis_angle((0, 0, 1), math.pi / 2)
    o = c.update(D((15, 5, 5), turn))
    assert approx_tuple(o.position, (1010, 0, 0))        # turned about its own point
    assert same_rotation(o.rotation, turn)
    c.release()
    assert c.update(D((500, 500, 500))) is None
    assert approx_tuple(c.object_pose().position, (1010, 0, 0))
    c.grab()                                            # ratchet: go on from where it was
    c.update(D((500, 500, 500)))
    o = c.update(D((510, 500, 500)))
    assert approx_tuple(o.position, (1020, 0, 0)) and same_rotation(o.rotation, turn)


def test_clutch_rigid_swings_about_the_hand():
    c = Clutch(D((100, 0, 0)), mode="rigid")
    c.grab(D((0, 0, 0)))
    o = c.update(D((0, 0, 0), quat_from_axis_angle((0, 0, 1), math.pi / 2)))
    assert approx_tuple(o.position, (0, 100, 0))


def test_clutch_scale_and_set_object():
    c = Clutch(D((0, 0, 0)), scale=10.0)
    c.grab(D((1, 1, 1)))
    assert approx_tuple(c.update(D((2, 1, 1))).position, (10, 0, 0))
    c.set_object(D((-50, 0, 0)))                          # the GUI switched faceton
    assert approx_tuple(c.update(D((3, 1, 1))).position, (-40, 0, 0))
    with pytest.raises(ConfigError):
        Clutch(mode="sticky")


def test_buttons_drive_the_clutch_through_the_stream(tmp_path):
    # the device moves +1 mm every 10 ms; button 0 is held from 0.1 to 0.2 s; button 1 at 0.3 s
    poses = [(i * 0.01, (float(i), 0.0, 0.0), (1, 0, 0, 0)) for i in range(40)]
    path = write_session(tmp_path / "grab.jsonl", poses,
                         [(0.1, 0, True), (0.2, 0, False), (0.3, 1, True), (0.31, 1, False)])
    src = open_source(f"replay:{path}")
    clutch = Clutch(D((1000, 0, 0)))
    got, events = Collector(), Collector()
    stream = PoseStream(src, got, rate_hz=1000, clutch=clutch, on_event=events).start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert wait_for(lambda: len(events) == 4)
        assert [(e.button, e.pressed, e.action) for e in events.items] == [
            (0, True, "hold"), (0, False, "hold"), (1, True, "place"), (1, False, "place")]
        assert wait_for(stream.drained), stream.status()
        xs = [p.position[0] for p in got.items]
        # object poses only while held, moved by the device's travel since the grab: the
        # pose before each button is processed before it, so the grab anchors at x = 10
        # and the release comes after x = 20, however late the dispatcher ran
        assert xs and all(1000.0 <= x <= 1010.0 for x in xs), xs
        assert xs[-1] == 1010.0 and clutch.object_pose().position[0] == 1010.0
        assert not clutch.grabbed
        assert [e.action for e in stream.events()] == ["hold", "hold", "place", "place"]
        assert stream.events() == []
    finally:
        assert stream.stop()


def grab_session(tmp_path):
    """+1 mm every 10 ms; button 0 pressed right after x = 10, released right after x = 20."""
    poses = [(i * 0.01, (float(i), 0.0, 0.0), (1, 0, 0, 0)) for i in range(40)]
    return write_session(tmp_path / "grab.jsonl", poses, [(0.1, 0, True), (0.2, 0, False)])


def test_a_stalled_dispatcher_keeps_poses_and_events_in_order(tmp_path):
    """The dispatcher is held up (smoothing blocks on the first pose) while the whole session
    plays: the poses before each button are processed before it, not overtaken by the
    newest, so the clutch moves the object by exactly the travel between press and release."""
    src = open_source(f"replay:{grab_session(tmp_path)}")
    gate, entered = threading.Event(), threading.Event()

    def stall(pose):
        if not entered.is_set():
            entered.set()
            gate.wait(10)
        return pose

    clutch = Clutch(D((1000, 0, 0)))
    got = Collector()
    stream = PoseStream(src, got, rate_hz=1000, smoothing=stall, clutch=clutch).start()
    try:
        assert entered.wait(10)
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert not stream.drained()               # the session is played, not handed over
        gate.set()
        assert wait_for(stream.drained), stream.status()
        assert [p.position[0] for p in got.items] == [1010.0]
        assert clutch.object_pose().position[0] == 1010.0 and not clutch.grabbed
        evs = stream.events()
        assert [(e.button, e.pressed, e.action) for e in evs] == [(0, True, "hold"),
                                                                  (0, False, "hold")]
        assert evs[1].pose.position[0] == 1010.0  # where the object was let go
    finally:
        gate.set()
        assert stream.stop()


def test_each_event_carries_the_pose_it_followed(tmp_path):
    """A consumer that polls late (a GUI timer) still learns where the device was at each
    button, although latest() moved on to the end of the session."""
    src = open_source(f"replay:{grab_session(tmp_path)}")
    stream = PoseStream(src, rate_hz=1000).start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert wait_for(stream.drained), stream.status()
        assert stream.poll().position[0] == 39.0
        evs = stream.events()
        assert [(e.pressed, e.pose.position[0]) for e in evs] == [(True, 10.0), (False, 20.0)]
    finally:
        assert stream.stop()


def test_drained_waits_for_the_hand_over(tmp_path):
    src = open_source(f"replay:{line_session(tmp_path, n=5, dt=0.01)}")
    blocked, entered, release = blocking_callback()
    stream = PoseStream(src, blocked, rate_hz=1000)
    assert not stream.drained()                   # not started
    stream.start()
    try:
        assert entered.wait(10)
        assert not stream.drained()               # the source is still playing, or the
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert not stream.drained()               # callback holds the dispatcher
        release.set()
        assert wait_for(stream.drained)
        assert stream.latest().position[0] == 4.0
    finally:
        release.set()
        assert stream.stop()


def test_button_map_validation():
    assert ButtonMap({3: "toggle"}).action(3) == "toggle" and ButtonMap().action(7) == ""
    with pytest.raises(ConfigError, match="unknown action 'yank'"):
        ButtonMap({0: "yank"})


# --- smoothing -----------------------------------------------------------------------------

def test_one_euro_removes_jitter_at_rest_and_follows_moves():
    rnd = random.Random(5)
    f = OneEuroPose(min_cutoff=1.0, beta=0.02)
    raw, out = [], []
    for i in range(300):
        p = (100 + rnd.gauss(0, 1.0), rnd.gauss(0, 1.0), 0.0)
        q = quat_from_axis_angle((rnd.random(), rnd.random(), 1), rnd.gauss(0, 0.01))
        r = f(Pose(p, q, i * 0.01))
        raw.append(p[0])
        out.append(r.position[0])
        assert abs(sum(c * c for c in r.rotation) - 1) < 1e-9
    var = lambda xs: sum((x - sum(xs) / len(xs)) ** 2 for x in xs) / len(xs)
    assert var(out[100:]) < var(raw[100:]) / 5
    # a 500 mm jump: followed quickly thanks to the speed term
    for k in range(300, 330):
        r = f(Pose((600.0, 0.0, 0.0), (1, 0, 0, 0), k * 0.01))
    assert abs(r.position[0] - 600.0) < 5.0


def test_one_euro_resets_after_a_pause():
    f = OneEuroPose()
    f(Pose((0, 0, 0), timestamp=0.0))
    assert f(Pose((100, 0, 0), timestamp=5.0)).position == (100, 0, 0)


def test_smoothing_in_a_stream(tmp_path):
    poses = [(i * 0.01, (float(i % 2) * 10, 0.0, 0.0), (1, 0, 0, 0)) for i in range(50)]
    src = open_source(f"replay:{write_session(tmp_path / 'zig.jsonl', poses)}")
    got = Collector()
    stream = PoseStream(src, got, rate_hz=1000, smoothing=OneEuroPose(min_cutoff=0.5)).start()
    try:
        assert wait_for(lambda: src.status().state == "finished", 10)
        assert wait_for(lambda: len(got) >= 10)
        tail = [p.position[0] for p in got.items[-10:]]
        assert max(tail) - min(tail) < 5.0        # the raw signal swings by 10
    finally:
        assert stream.stop()


# --- URLs ----------------------------------------------------------------------------------

@pytest.mark.parametrize("url, what", [
    ("nothing", "expected 'scheme:target"),
    ("bluetooth:aa:bb", "unknown scheme 'bluetooth'"),
    ("serial:", "no port"),
    ("replay:", "no session file"),
    ("spacemouse:?dominant=maybe", "not a boolean"),
    ("spacemouse:?invert=tx,yaw", "axis 'yaw'"),
    ("spacemouse:?speed=-1", "speed=-1.0"),
    ("spacemouse:?backend=usb", "backend='usb'"),
    ("udp:?format=json&format=matrix", "given twice"),
    ("serial:/dev/ttyS0?scale=inf", "finite"),
])
def test_bad_urls_say_what_is_wrong(url, what):
    with pytest.raises(ConfigError, match=what):
        open_source(url)


def test_spacemouse_url_options():
    src = open_source("spacemouse:?sensitivity=2&deadzone=20&dominant=1&invert=ty&disable=rx,ry")
    s = src.settings
    assert s.sensitivity == 2 and s.deadzone == 20 and s.dominant
    assert s.invert == (False, True, False, False, False, False)
    assert s.enable == (True, True, True, False, False, True)
