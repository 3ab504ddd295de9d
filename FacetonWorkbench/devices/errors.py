"""The errors a device can give, each with one clear message.

Every message says *what* went wrong and *where* (the port, the device node, the line or
datagram), and, when the user can fix it, how. Sources never let these escape from their
reader thread: they land in ``status().last_error`` and the reader retries with back-off,
so a device plugged in later is picked up. ``open_source`` raises ``ConfigError`` at once
for a malformed source URL, because that is a programming error, not a device state.
"""

from __future__ import annotations


class DeviceError(Exception):
    """Base class of everything the devices package raises on purpose."""


class ConfigError(DeviceError, ValueError):
    """A source URL or option is wrong (unknown scheme, option, format or value)."""


class DeviceNotFound(DeviceError):
    """No such device is connected (or the port does not exist)."""


class DevicePermissionError(DeviceError, PermissionError):
    """The device exists but this user may not open it; the message says how to fix it."""


class DeviceBusy(DeviceError):
    """The device exists and may be opened, but another program holds it."""


class DeviceDisconnected(DeviceError):
    """An open device went away (unplugged, powered off, pty closed)."""


class FormatError(DeviceError, ValueError):
    """A line, datagram, report or file record does not follow its format.

    ``where`` names the record (e.g. ``"line 12"`` or ``"datagram from 127.0.0.1:5000"``).
    """

    def __init__(self, message: str, where: str = ""):
        super().__init__(f"{where}: {message}" if where else message)
        self.where = where
        self.reason = message
