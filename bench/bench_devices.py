#!/usr/bin/python3
"""Benchmark of the device layer, each number beside a baseline run the same way.

(a) parser throughput, records per second: each format's parser (validation, checksum,
    unit and frame change, Pose construction) against a naive ``str.split`` / ``float``
    loop over the same records (which validates nothing and cannot read touching
    Fastrak fields);
(b) latency from a sample arriving to the callback, median and p99:
    UDP on loopback -> UdpSource -> PoseStream -> callback, against a bare
    ``socket.recvfrom`` loop in a thread; and a real pty -> SerialSource -> PoseStream,
    against a bare ``os.read`` loop on the pty; the send time is taken just before
    ``sendto`` / ``write``, the arrival time in the callback;
(c) CPU use of idle streams (source open, no traffic) over a few seconds, as a percentage
    of one core, against a bare thread blocked in ``recv`` with the same timeout;
(d) ingest: how many datagrams a second UdpSource + PoseStream absorb in a flood,
    against the bare recv loop.

Run: /usr/bin/python3 bench/bench_devices.py [--quick]
"""

import json
import os
import socket
import statistics
import struct
import sys
import threading
import time
import tty

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from FacetonWorkbench.devices import PoseStream, open_source  # noqa: E402
from FacetonWorkbench.devices.formats import (DATAGRAM_FORMATS, LINE_FORMATS, Decoder,  # noqa: E402
                                              nmea_checksum)
from FacetonWorkbench.devices.pose import quat_from_axis_angle, quat_to_matrix  # noqa: E402

QUICK = "--quick" in sys.argv


def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(p / 100.0 * (len(xs) - 1))))]


# --- (a) parsers ------------------------------------------------------------------------

def records(n):
    out = {"pose": [], "fastrak": [], "bno055": [], "razor": [], "json": [], "matrix": [],
           "matrixf": []}
    spaced = []     # Fastrak records with a space between fields, for the naive baseline
    for i in range(n):
        q = quat_from_axis_angle((1, 0.5, 0.25), i * 0.001)
        x, y, z = 100 + i % 50, -20.5, 3.25
        body = f"POSE {x:.3f} {y:.3f} {z:.3f} {q[0]:.6f} {q[1]:.6f} {q[2]:.6f} {q[3]:.6f}"
        out["pose"].append(f"{body}*{nmea_checksum(body)}")
        out["fastrak"].append(f"01 {x / 25.4:7.2f}{y:7.2f}{z:7.2f}"
                              f"{q[0]:7.4f}{q[1]:7.4f}{q[2]:7.4f}{q[3]:7.4f}")
        spaced.append(f"01  {x / 25.4:.2f} {y:.2f} {z:.2f} {q[0]:.4f} {q[1]:.4f} {q[2]:.4f} {q[3]:.4f}")
        out["bno055"].append(f"Quaternion: {q[0]:.4f}, {q[1]:.4f}, {q[2]:.4f}, {q[3]:.4f}")
        out["razor"].append(f"#YPR={i % 360 - 180:.2f},{(i % 120) - 60:.2f},{i % 90:.2f}")
        out["json"].append(json.dumps({"p": [x, y, z], "q": list(q)}).encode())
        r = quat_to_matrix(q)
        m = [*r[0], x, *r[1], y, *r[2], z, 0, 0, 0, 1]
        out["matrix"].append(" ".join(f"{v:.9g}" for v in m).encode())
        out["matrixf"].append(struct.pack("<16f", *m))
    return out, spaced


def naive(fmt, rec):
    """What a quick hand-written reader would do: split, float, no checks."""
    if fmt == "pose":
        return [float(v) for v in rec.split("*")[0].split()[1:]]
    if fmt == "fastrak":
        return [float(v) for v in rec[3:].split()]
    if fmt == "bno055":
        return [float(v) for v in rec.split(":")[1].split(",")]
    if fmt == "razor":
        return [float(v) for v in rec[5:].split(",")]
    if fmt == "json":
        d = json.loads(rec)
        return d["p"] + d["q"]
    if fmt == "matrix":
        return [float(v) for v in rec.split()]
    return list(struct.unpack("<16f", rec))


def bench_parsers():
    n = 5000 if QUICK else 20000
    recs, spaced = records(n)
    print(f"(a) parser throughput, {n} records, best of 3 (records/s)")
    print(f"    {'format':9s} {'parser':>11s} {'naive split':>12s} {'ratio':>7s}")
    for fmt, rs in recs.items():
        spec = LINE_FORMATS.get(fmt) or DATAGRAM_FORMATS[fmt]
        dec = Decoder(spec).decode

        def ours():
            for r in rs:
                dec(r, 0.0)

        base_rs = spaced if fmt == "fastrak" else rs   # split() cannot read touching fields

        def base():
            for r in base_rs:
                naive(fmt, r)

        t_ours = min(_timed(ours) for _ in range(3))
        t_base = min(_timed(base) for _ in range(3))
        print(f"    {fmt:9s} {n / t_ours:11,.0f} {n / t_base:12,.0f} {t_base / t_ours:7.2f}")
    return


def _timed(fn):
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


# --- (b) latency --------------------------------------------------------------------------

def udp_stream_latency(n, gap, rate_hz):
    src = open_source("udp:127.0.0.1:0?format=json")
    sent = {}
    lat = []

    def cb(pose):
        i = int(pose.position[0])
        t = sent.get(i)
        if t is not None:
            lat.append(time.perf_counter() - t)

    stream = PoseStream(src, cb, rate_hz=rate_hz).start()
    src.wait_connected(5)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for i in range(n):
            msg = json.dumps({"p": [i, 0, 0], "q": [1, 0, 0, 0]}).encode()
            sent[i] = time.perf_counter()
            s.sendto(msg, src.address)
            time.sleep(gap)
    time.sleep(0.1)
    stream.stop()
    return lat


def udp_bare_latency(n, gap):
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(0.2)
    addr = rx.getsockname()
    sent = {}
    lat = []
    stop = threading.Event()

    def loop():
        while not stop.is_set():
            try:
                data, _ = rx.recvfrom(8192)
            except socket.timeout:
                continue
            now = time.perf_counter()
            i = int(json.loads(data)["p"][0])
            lat.append(now - sent[i])

    th = threading.Thread(target=loop, daemon=True)
    th.start()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for i in range(n):
            msg = json.dumps({"p": [i, 0, 0], "q": [1, 0, 0, 0]}).encode()
            sent[i] = time.perf_counter()
            s.sendto(msg, addr)
            time.sleep(gap)
    time.sleep(0.1)
    stop.set()
    th.join(2)
    rx.close()
    return lat


def _pty():
    m, s = os.openpty()
    tty.setraw(m)
    return m, s


def _feed_pty(m, n, gap, sent):
    """Write n pose lines to the pty master ``m``, ``gap`` s apart, noting each send time."""
    for i in range(n):
        line = f"POSE {i} 0 0 1 0 0 0\n".encode()
        sent[i] = time.perf_counter()
        os.write(m, line)
        time.sleep(gap)


def serial_stream_latency(n, gap, rate_hz):
    m, s = _pty()
    path = os.ttyname(s)
    src = open_source(f"serial:{path}?format=pose&timeout=0.1")
    sent = {}
    lat = []

    def cb(pose):
        t = sent.get(int(pose.position[0]))
        if t is not None:
            lat.append(time.perf_counter() - t)

    stream = PoseStream(src, cb, rate_hz=rate_hz).start()
    src.wait_connected(5)
    os.write(m, b"\n")
    time.sleep(0.05)
    _feed_pty(m, n, gap, sent)
    time.sleep(0.1)
    stream.stop()
    os.close(m)
    os.close(s)
    return lat


def serial_bare_latency(n, gap):
    m, s = _pty()
    tty.setraw(s)
    sent = {}
    lat = []
    stop = threading.Event()

    def loop():
        import select
        buf = b""
        while not stop.is_set():
            r, _, _ = select.select([s], [], [], 0.1)
            if not r:
                continue
            buf += os.read(s, 4096)
            now = time.perf_counter()
            while b"\n" in buf:
                line, buf = buf.split(b"\n", 1)
                lat.append(now - sent[int(float(line.split()[1]))])

    th = threading.Thread(target=loop, daemon=True)
    th.start()
    _feed_pty(m, n, gap, sent)
    time.sleep(0.1)
    stop.set()
    th.join(2)
    os.close(m)
    os.close(s)
    return lat


def show_latency(label, lat, base):
    ms = lambda v: v * 1000.0
    print(f"    {label:34s} n={len(lat):5d}  median {ms(statistics.median(lat)):6.3f} ms"
          f"  p99 {ms(pct(lat, 99)):6.3f} ms   | bare: median {ms(statistics.median(base)):6.3f}"
          f"  p99 {ms(pct(base, 99)):6.3f} ms   | p99 ratio {pct(lat, 99) / pct(base, 99):5.2f}")


def bench_latency():
    print("(b) latency, sample sent -> callback")
    n60 = 150 if QUICK else 400
    n1k = 500 if QUICK else 2000
    base = udp_bare_latency(n60, 0.02)
    show_latency("UDP json, 50 Hz, stream 60 Hz", udp_stream_latency(n60, 0.02, 60), base)
    base = udp_bare_latency(n1k, 0.002)
    show_latency("UDP json, 500 Hz, stream 1 kHz", udp_stream_latency(n1k, 0.002, 1000), base)
    base = serial_bare_latency(n60, 0.02)
    show_latency("pty pose line, 50 Hz, stream 60 Hz", serial_stream_latency(n60, 0.02, 60),
                 base)
    lat = udp_stream_latency(n60, 0.004, 60)
    print(f"    {'UDP json, 250 Hz, stream 60 Hz':34s} n={len(lat):5d}  median "
          f"{statistics.median(lat) * 1000:6.3f} ms  p99 {pct(lat, 99) * 1000:6.3f} ms"
          "   (device faster than the stream: up to one period by design)")


# --- (c) idle CPU ------------------------------------------------------------------------

def cpu_percent(seconds, setup):
    objs = setup()
    time.sleep(0.3)
    c0, t0 = time.process_time(), time.perf_counter()
    time.sleep(seconds)
    c1, t1 = time.process_time(), time.perf_counter()
    for o in objs:
        o.stop()
    return 100.0 * (c1 - c0) / (t1 - t0)


class BareRecv:
    def __init__(self):
        self.s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.s.bind(("127.0.0.1", 0))
        self.s.settimeout(0.2)
        self.stop_evt = threading.Event()
        self.t = threading.Thread(target=self.loop, daemon=True)
        self.t.start()

    def loop(self):
        while not self.stop_evt.is_set():
            try:
                self.s.recvfrom(8192)
            except socket.timeout:
                pass

    def stop(self):
        self.stop_evt.set()
        self.t.join(2)
        self.s.close()


def bench_idle():
    secs = 2.0 if QUICK else 5.0
    print(f"(c) idle CPU over {secs:.0f} s (% of one core, whole process)")
    base = cpu_percent(secs, lambda: [BareRecv()])
    print(f"    {'bare recv thread (0.2 s timeout)':34s} {base:6.3f} %")

    def udp():
        return [PoseStream(open_source("udp:127.0.0.1:0"), lambda p: None).start()]

    fds = []

    def serial():
        m, s = _pty()
        fds.extend((m, s))
        return [PoseStream(open_source(f"serial:{os.ttyname(s)}"), lambda p: None).start()]

    def spacemouse():
        path = os.path.join(ROOT, "examples", "sessions", "spacemouse-wireless.hidlog")
        return [PoseStream(open_source(f"spacemouse:?replay={path}&hold=1&speed=1"),
                           lambda p: None).start()]

    def three():
        return udp() + serial() + spacemouse()

    for label, fn in (("UDP stream", udp), ("serial stream (pty)", serial),
                      ("SpaceMouse stream (at rest)", spacemouse),
                      ("all three at once", three)):
        v = cpu_percent(secs, fn)
        print(f"    {label:34s} {v:6.3f} %")
    for fd in fds:
        os.close(fd)


# --- (d) ingest ----------------------------------------------------------------------------

FLOOD = """
import json, socket, sys, time
host, port, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
msgs = [json.dumps({"p": [i, 0, 0], "q": [1, 0, 0, 0]}).encode() for i in range(1000)]
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
t = time.perf_counter()
for i in range(n):
    s.sendto(msgs[i % 1000], (host, port))
print(time.perf_counter() - t)
"""


def flood(addr, n):
    """Send n datagrams from a child process (so the sender does not share our GIL);
    returns the seconds the sending took."""
    import subprocess
    out = subprocess.run([sys.executable, "-c", FLOOD, addr[0], str(addr[1]), str(n)],
                         capture_output=True, text=True, timeout=120, check=True)
    return float(out.stdout)


def bench_ingest():
    n = 50000 if QUICK else 200000
    print(f"(d) ingest: a child process floods {n} datagrams as fast as loopback takes them")

    src = open_source("udp:127.0.0.1:0?format=json")
    stream = PoseStream(src, lambda p: None, rate_hz=60).start()
    src.wait_connected(5)
    el = flood(src.address, n)
    time.sleep(0.3)
    st = stream.status()
    stream.stop()
    ours = st.samples / el

    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(0.3)
    got = [0]

    def loop():
        while True:
            try:
                data, _ = rx.recvfrom(8192)
            except (socket.timeout, OSError):
                return
            json.loads(data)
            got[0] += 1

    th = threading.Thread(target=loop, daemon=True)
    th.start()
    el = flood(rx.getsockname(), n)
    th.join(5)
    rx.close()
    base = got[0] / el
    print(f"    UdpSource + PoseStream (parse, validate): {ours:10,.0f} /s"
          f"  ({st.samples} taken, {st.delivered} delivered at 60 Hz, rest dropped by the kernel)")
    print(f"    bare recv + json.loads:                   {base:10,.0f} /s   ratio {ours / base:5.2f}")


if __name__ == "__main__":
    print(f"bench_devices: Python {sys.version.split()[0]}, {os.cpu_count()} cores"
          f"{' (quick)' if QUICK else ''}")
    bench_parsers()
    bench_latency()
    bench_idle()
    bench_ingest()
