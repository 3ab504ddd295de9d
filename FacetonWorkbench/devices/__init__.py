"""6-DoF devices for the Faceton Workbench: sources, poses and the pose stream.

Imports neither FreeCAD nor Qt; usable from any Python 3.9+ (pyserial for serial sources,
cython-hidapi for the SpaceMouse, both optional and imported only by their sources).

::

    from FacetonWorkbench.devices import open_source, PoseStream
    src = open_source("serial:/dev/ttyUSB0?format=fastrak&baud=115200")
    stream = PoseStream(src, callback, rate_hz=60)   # callback(pose) on the stream's thread
    stream.start(); ...; stream.stop()
    pose.position   # (x, y, z) mm, FreeCAD world (Z up)
    pose.rotation   # unit quaternion (w, x, y, z)

Threads: each source has one reader thread; each ``PoseStream`` one dispatcher thread on
which ``callback`` and ``on_event`` run. Neither ever touches FreeCAD; a GUI polls
``stream.poll()`` / ``stream.events()`` from a QTimer on its main thread. Formats and URLs:
``docs/devices.md``.
"""

from .errors import (ConfigError, DeviceBusy, DeviceDisconnected, DeviceError, DeviceNotFound,
                     DevicePermissionError, FormatError)
from .filters import OneEuroPose
from .formats import DATAGRAM_FORMATS, LINE_FORMATS, format_pose_line
from .pose import ButtonEvent, Pose
from .replay import Recorder, ReplaySource, load_session
from .source import Source, Status
from .stream import ButtonMap, Clutch, PoseStream
from .urls import open_source

__all__ = [
    "open_source", "PoseStream", "Pose", "ButtonEvent", "Status", "Source",
    "Clutch", "ButtonMap", "OneEuroPose", "Recorder", "ReplaySource", "load_session",
    "LINE_FORMATS", "DATAGRAM_FORMATS", "format_pose_line",
    "DeviceError", "ConfigError", "DeviceNotFound", "DevicePermissionError", "DeviceBusy",
    "DeviceDisconnected", "FormatError",
]
