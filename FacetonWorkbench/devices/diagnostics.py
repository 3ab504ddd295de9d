"""Operating-system look-ups behind the "held by another program" messages."""

from __future__ import annotations

import os


def processes_holding(paths) -> list:
    """``["name[pid]", ...]`` of processes with one of ``paths`` open, from /proc (only the
    processes this user may inspect)."""
    targets = set()
    for p in paths:
        try:
            targets.add(os.path.realpath(p))
        except OSError:
            pass
    me = os.getpid()
    found = []
    try:
        pids = [int(p) for p in os.listdir("/proc") if p.isdigit()]
    except OSError:
        return found
    for pid in pids:
        if pid == me:
            continue
        fd_dir = f"/proc/{pid}/fd"
        try:
            fds = os.listdir(fd_dir)
        except OSError:
            continue
        for fd in fds:
            try:
                if os.readlink(f"{fd_dir}/{fd}") in targets:
                    with open(f"/proc/{pid}/comm") as f:
                        found.append(f"{f.read().strip()}[{pid}]")
                    break
            except OSError:
                continue
    return found
