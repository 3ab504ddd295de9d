"""Writes the SpaceMouse report logs in this folder (run with /usr/bin/python3).

No SpaceMouse was attached when these were made: the logs are generated to the documented
report layouts (see FacetonWorkbench/devices/hid_source.py), with the timing a device has
(it falls silent while the cap is held still). A log captured from real hardware with
``RecordingHidDevice``-style tooling has the same format and plays through the same code.
"""

import os
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
from FacetonWorkbench.devices.hid_source import write_hidlog  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def r3(rid, a, b, c):
    return bytes([rid]) + struct.pack("<3h", a, b, c)


def r6(*axes):
    return bytes([1]) + struct.pack("<6h", *axes)


# SpaceMouse Compact: split reports. Full right push held for 0.5 s (device silent while
# held), release; button 0 click; full counter-clockwise twist (seen from above) for 0.5 s.
compact = [
    (0.000, r3(1, 0, 0, 0)), (0.000, r3(2, 0, 0, 0)),
    (0.100, r3(1, 350, 0, 0)),
    (0.600, r3(1, 0, 0, 0)),
    (0.700, bytes([3, 1, 0])), (0.750, bytes([3, 0, 0])),
    (0.800, r3(2, 0, 0, -350)),
    (1.300, r3(2, 0, 0, 0)),
]

# SpaceMouse Wireless: combined 13-byte report 1. Full push away (device -y) for 0.4 s with
# a small wobble on the other axes inside the dead zone; a battery report (0x17) in between;
# button 1 press and release.
wireless = [
    (0.000, r6(0, 0, 0, 0, 0, 0)),
    (0.050, bytes([0x17, 0x64])),
    (0.100, r6(4, -350, -6, 3, -2, 5)),
    (0.250, r6(-3, -350, 7, -4, 1, -6)),
    (0.500, r6(0, 0, 0, 0, 0, 0)),
    (0.600, bytes([3, 2, 0, 0, 0])), (0.650, bytes([3, 0, 0, 0, 0])),
]

if __name__ == "__main__":
    write_hidlog(os.path.join(HERE, "spacemouse-compact.hidlog"), compact)
    write_hidlog(os.path.join(HERE, "spacemouse-wireless.hidlog"), wireless)
