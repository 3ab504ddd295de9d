"""UDP bridge on loopback: good datagrams of every format, malformed ones, and a flood."""

import json
import socket
import struct
import time
import tracemalloc

import pytest

from FacetonWorkbench.devices import ConfigError, PoseStream, open_source
from FacetonWorkbench.devices.pose import quat_from_axis_angle, quat_to_matrix
from device_helpers import Collector, approx_tuple, same_rotation, wait_for


@pytest.fixture
def sender():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    yield s
    s.close()


def started(url, rate_hz=1000, **kw):
    src = open_source(url)
    got = Collector()
    stream = PoseStream(src, got, rate_hz=rate_hz, **kw).start()
    assert src.wait_connected(5), src.status()
    assert src.address[0] == "127.0.0.1" and src.address[1] > 0
    return src, stream, got


def matrix(q, t):
    r = quat_to_matrix(q)
    return [*r[0], t[0], *r[1], t[1], *r[2], t[2], 0.0, 0.0, 0.0, 1.0]


Q = quat_from_axis_angle((1, 1, 0), 0.8)


@pytest.mark.parametrize("fmt, payload", [
    ("json", json.dumps({"p": [10, -20, 30], "q": list(Q)}).encode()),
    ("matrix", " ".join(f"{v:.12g}" for v in matrix(Q, (10, -20, 30))).encode()),
    ("matrixf", struct.pack("<16f", *matrix(Q, (10, -20, 30)))),
    ("pose", ("POSE 10 -20 30 " + " ".join(f"{v:.9f}" for v in Q) + "\n").encode()),
])
def test_every_datagram_format(sender, fmt, payload):
    src, stream, got = started(f"udp:127.0.0.1:0?format={fmt}")
    try:
        sender.sendto(payload, src.address)
        assert wait_for(lambda: len(got) >= 1), src.status()
        assert approx_tuple(got.last.position, (10, -20, 30), 1e-4)
        assert same_rotation(got.last.rotation, Q, 1e-6)
        assert src.status().malformed == 0
    finally:
        assert stream.stop()


def test_units_and_frame_options(sender):
    src, stream, got = started("udp:127.0.0.1:0?format=json&units=m&frame=ned")
    try:
        sender.sendto(b'{"p": [1, 2, 3], "q": [1, 0, 0, 0]}', src.address)
        assert wait_for(lambda: len(got) >= 1)
        assert approx_tuple(got.last.position, (1000, -2000, -3000))
    finally:
        assert stream.stop()


MALFORMED = [b"", b"{", b"[]", b'{"q": [1, 0, 0]}', b'{"q": [2, 0, 0, 0]}',
             b'{"q": [1, 0, 0, 0], "p": [NaN, 0, 0]}', b"\xff" * 40, b"x" * 9000]


def test_malformed_datagrams_are_counted_and_dropped(sender):
    src, stream, got = started("udp:127.0.0.1:0?format=json")
    try:
        for bad in MALFORMED:
            sender.sendto(bad, src.address)
        sender.sendto(b'{"p": [1, 2, 3], "q": [1, 0, 0, 0]}', src.address)
        assert wait_for(lambda: len(got) >= 1)
        st = src.status()
        assert st.malformed == len(MALFORMED) and st.samples == 1 and st.connected
        assert got.last.position == (1, 2, 3)
        assert st.last_error.startswith("datagram 9 from 127.0.0.1:") or \
            "datagram" in st.last_error
    finally:
        assert stream.stop()


def test_flood_is_bounded_and_keeps_only_the_newest(sender):
    """20 000 datagrams, a third malformed, as fast as loopback takes them (at most 10 s):
    memory stays flat, the consumer sees the newest pose, counts add up."""
    src, stream, got = started("udp:127.0.0.1:0?format=json", rate_hz=60)
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        good = bad = 0
        deadline = time.monotonic() + 10.0
        for i in range(20000):
            if time.monotonic() > deadline:
                break
            if i % 3 == 2:
                sender.sendto(b'{"q": "broken"}', src.address)
                bad += 1
            else:
                sender.sendto(json.dumps({"p": [i, 0, 0], "q": [1, 0, 0, 0]}).encode(),
                              src.address)
                good += 1
        # the last word: sent until it gets through the full receive buffer (bounded)
        marker = b'{"p": [-1, -1, -1], "q": [1, 0, 0, 0]}'
        for _ in range(200):
            sender.sendto(marker, src.address)
            good += 1
            if wait_for(lambda: getattr(src.latest(), "position", None) == (-1, -1, -1), 0.05):
                break
        assert wait_for(lambda: stream.latest() is not None and
                        stream.latest().position == (-1, -1, -1))
        grown = tracemalloc.get_traced_memory()[0] - base
        st = stream.status()
        # the kernel may drop datagrams under a flood; what arrived is all accounted for
        assert st.samples + st.malformed <= good + bad
        assert st.samples >= 1 and st.malformed >= 1
        assert st.delivered < st.samples            # rate limited: not one callback each
        assert grown < 512 * 1024, f"memory grew by {grown} bytes"
    finally:
        tracemalloc.stop()
        assert stream.stop()


def test_port_in_use_is_one_clear_message():
    taken = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    taken.bind(("127.0.0.1", 0))
    port = taken.getsockname()[1]
    try:
        src = open_source(f"udp:127.0.0.1:{port}")
        src.start()
        try:
            assert wait_for(lambda: src.status().last_error)
            assert src.status().last_error == (f"UDP 127.0.0.1:{port} is in use by another "
                                               "program; pick another port (udp:HOST:PORT)")
        finally:
            assert src.stop()
    finally:
        taken.close()


def test_url_forms():
    assert open_source("udp:").name == "udp:127.0.0.1:7755"
    assert open_source("udp:7000").name == "udp:127.0.0.1:7000"
    assert open_source("udp:0.0.0.0:7001?format=matrix").name == "udp:0.0.0.0:7001"
    assert open_source("udp:[::1]:7002").host == "::1"
    with pytest.raises(ConfigError, match="port 'abc'"):
        open_source("udp:127.0.0.1:abc")
    with pytest.raises(ConfigError, match="units='ft'"):
        open_source("udp:?units=ft")
    with pytest.raises(ConfigError, match="units= or scale="):
        open_source("udp:?units=m&scale=2")
    with pytest.raises(ConfigError, match="unknown option 'station'"):
        open_source("udp:?station=2")
    with pytest.raises(ConfigError, match="station= only applies"):
        open_source("serial:/dev/ttyS0?format=pose&station=2")


def test_stop_is_prompt_when_idle():
    src, stream, got = started("udp:127.0.0.1:0")
    assert stream.stop(timeout=2.0)
    assert not src.running and src.status().state == "stopped"
