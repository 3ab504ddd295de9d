"""Helpers for the device tests: real pseudo-terminals, bounded waiting, collectors.

``wait_for`` polls a condition with a deadline: it only bounds how long a test may take on a
slow machine; no test asserts how fast anything happened (that is the benchmark's job).
"""

import os
import sys
import threading
import time
import tty


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

SESSIONS = os.path.join(ROOT, "examples", "sessions")


def wait_for(cond, timeout=5.0, interval=0.005):
    """Poll ``cond()`` until truthy (returns its value) or ``timeout`` s pass (returns it too)."""
    deadline = time.monotonic() + timeout
    while True:
        v = cond()
        if v or time.monotonic() > deadline:
            return v
        time.sleep(interval)


class Collector:
    """A thread-safe callback that keeps every pose it gets."""

    def __init__(self):
        self.items = []
        self.threads = set()
        self._lock = threading.Lock()

    def __call__(self, item):
        with self._lock:
            self.items.append(item)
            self.threads.add(threading.current_thread().name)

    def __len__(self):
        with self._lock:
            return len(self.items)

    @property
    def last(self):
        with self._lock:
            return self.items[-1] if self.items else None


class Pty:
    """A real pseudo-terminal: ``path`` is the slave a serial source opens, ``write`` feeds
    the master side as a device would. ``unplug()`` closes the master (the slave then gives
    EIO, like a USB serial adapter pulled out)."""

    def __init__(self):
        self.master, self.slave = os.openpty()
        tty.setraw(self.master)
        self.path = os.ttyname(self.slave)

    def write(self, data):
        if isinstance(data, str):
            data = data.encode("ascii")
        os.write(self.master, data)

    def unplug(self):
        for fd in (self.master, self.slave):
            try:
                os.close(fd)
            except OSError:
                pass
        self.master = self.slave = -1

    close = unplug


def approx_tuple(a, b, tol=1e-6):
    return len(a) == len(b) and all(abs(x - y) <= tol for x, y in zip(a, b))


def same_rotation(a, b, tol=1e-6):
    d = abs(sum(x * y for x, y in zip(a, b)))
    return d >= 1.0 - tol


def run_as_nobody(code, *args):
    """Run ``code`` with /usr/bin/python3 as user and group 65534 (nobody), with a copy of
    the devices package in a world-readable folder (the checkout itself may sit under a
    root-only home). Returns the CompletedProcess."""
    import shutil
    import subprocess
    import tempfile
    tmp = tempfile.mkdtemp(prefix="faceton-nobody-")
    try:
        os.chmod(tmp, 0o755)
        pkg = os.path.join(tmp, "FacetonWorkbench")
        os.mkdir(pkg)
        shutil.copy(os.path.join(ROOT, "FacetonWorkbench", "__init__.py"), pkg)
        shutil.copytree(os.path.join(ROOT, "FacetonWorkbench", "devices"),
                        os.path.join(pkg, "devices"),
                        ignore=shutil.ignore_patterns("__pycache__"))
        for d, dirs, files in os.walk(tmp):
            for n in dirs:
                os.chmod(os.path.join(d, n), 0o755)
            for n in files:
                os.chmod(os.path.join(d, n), 0o644)
        return subprocess.run([sys.executable, "-c", code, *args], capture_output=True,
                              text=True, timeout=60, user=65534, group=65534, cwd=tmp,
                              env={"PATH": "/usr/bin:/bin", "PYTHONPATH": tmp,
                                   "PYTHONDONTWRITEBYTECODE": "1"})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
