"""Smoothing: the One Euro filter (Casiez, Roussel, Vogel, CHI 2012) for poses.

A first-order low-pass whose cut-off rises with speed: slow hands get heavy smoothing
(no jitter while aiming), fast hands get little (no lag while moving). Decisions:

* Position is filtered as one 3-vector with one adaptive cut-off driven by the speed
  (norm of the filtered derivative, mm/s), so all three axes lag equally and a diagonal
  move is not bent. ``beta`` is therefore per mm/s.
* Rotation is filtered by slerp from the previous output towards the new sample with the
  same alpha formula, driven by the angular speed (rad/s): the result stays a unit
  quaternion and takes the short way round (``q`` and ``-q`` are not averaged into zero).
* Time steps come from the poses' timestamps; a step <= 0 (duplicate timestamp) returns the
  previous output; a gap longer than ``reset_after`` seconds restarts the filter so a pose
  after a pause is not dragged from where the device was long ago.
"""

from __future__ import annotations

import math
from typing import Optional

from .pose import Pose, qangle, qslerp


def _alpha(cutoff: float, dt: float) -> float:
    tau = 1.0 / (2.0 * math.pi * cutoff)
    return 1.0 / (1.0 + tau / dt)


class OneEuroPose:
    """One Euro filter over ``Pose``. Defaults suit a hand-held tracker in mm."""

    def __init__(self, min_cutoff: float = 1.0, beta: float = 0.02, d_cutoff: float = 1.0,
                 rot_min_cutoff: float = 1.0, rot_beta: float = 0.5,
                 reset_after: float = 0.5):
        for n, v in (("min_cutoff", min_cutoff), ("d_cutoff", d_cutoff),
                     ("rot_min_cutoff", rot_min_cutoff)):
            if not v > 0:
                raise ValueError(f"OneEuroPose {n}={v!r}: expected > 0 Hz")
        self.min_cutoff, self.beta, self.d_cutoff = min_cutoff, beta, d_cutoff
        self.rot_min_cutoff, self.rot_beta = rot_min_cutoff, rot_beta
        self.reset_after = reset_after
        self.reset()

    def reset(self) -> None:
        self._last: Optional[Pose] = None
        self._dp = 0.0      # filtered speed, mm/s
        self._dq = 0.0      # filtered angular speed, rad/s

    def __call__(self, pose: Pose) -> Pose:
        last = self._last
        if last is None or pose.timestamp - last.timestamp > self.reset_after:
            self._last = pose
            self._dp = self._dq = 0.0
            return pose
        dt = pose.timestamp - last.timestamp
        if dt <= 0.0:
            return last.replace(buttons=pose.buttons)
        ad = _alpha(self.d_cutoff, dt)
        # position
        (x0, y0, z0), (x, y, z) = last.position, pose.position
        speed = math.sqrt((x - x0) ** 2 + (y - y0) ** 2 + (z - z0) ** 2) / dt
        self._dp += ad * (speed - self._dp)
        a = _alpha(self.min_cutoff + self.beta * self._dp, dt)
        p = (x0 + a * (x - x0), y0 + a * (y - y0), z0 + a * (z - z0))
        # rotation
        w = qangle(last.rotation, pose.rotation) / dt
        self._dq += ad * (w - self._dq)
        ar = _alpha(self.rot_min_cutoff + self.rot_beta * self._dq, dt)
        q = qslerp(last.rotation, pose.rotation, ar)
        out = pose.replace(position=p, rotation=q)
        self._last = out
        return out
