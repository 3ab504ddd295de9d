"""Records ``demo-hand.jsonl``: a hand-held tracker that grabs, carries and turns a faceton.

The motion is synthetic, but it goes through the real path: JSON datagrams on loopback ->
``UdpSource`` -> ``Recorder``. 3 s at 60 Hz: button 0 goes down at 0.5 s (grab), the hand
moves 300 mm along +X while turning 90 degrees about Z, button 0 goes up at 2.5 s (release)
and button 1 is clicked at 2.8 s (place). Run with /usr/bin/python3; replay with
``replay:examples/sessions/demo-hand.jsonl``.
"""

import json
import math
import os
import socket
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))
from FacetonWorkbench.devices import Recorder, open_source  # noqa: E402
from FacetonWorkbench.devices.pose import quat_from_axis_angle  # noqa: E402


def main(path=os.path.join(HERE, "demo-hand.jsonl"), rate=60.0, seconds=3.0):
    src = open_source("udp:127.0.0.1:0?format=json")
    src.start()
    if not src.wait_connected(5):
        raise SystemExit(src.status().last_error)
    with Recorder(src, path, label="synthetic hand over udp json"), \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        n = int(seconds * rate)
        t0 = time.monotonic()
        for i in range(n + 1):
            t = i / rate
            k = min(1.0, max(0.0, (t - 0.5) / 2.0))          # 0 -> 1 while grabbed
            ease = 0.5 - 0.5 * math.cos(math.pi * k)
            p = [300.0 * ease, 20.0 * math.sin(2 * math.pi * t), 1200.0]
            q = quat_from_axis_angle((0, 0, 1), math.pi / 2 * ease)
            b = (1 if 0.5 <= t < 2.5 else 0) | (2 if 2.8 <= t < 2.9 else 0)
            s.sendto(json.dumps({"p": p, "q": list(q), "b": b}).encode(), src.address)
            time.sleep(max(0.0, t0 + (i + 1) / rate - time.monotonic()))
        time.sleep(0.05)
    src.stop()
    print(f"wrote {path}: {src.status().samples} poses")


if __name__ == "__main__":
    main()
