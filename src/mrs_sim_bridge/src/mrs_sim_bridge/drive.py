"""Differential-drive commands: speed and acceleration limits, and the command timeout.

A command (v, w) (forward speed [m/s], turn rate [rad/s], as in geometry_msgs/Twist's
linear.x and angular.z) is clamped to the speed limits; the velocity actually applied
moves towards it by at most the acceleration limit times the step. A command older than
`cmd_timeout` seconds of simulated time counts as (0, 0), so a robot whose controller died
stops (decelerating within its limits, as a real base does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class DriveLimits:
    max_linear: float = 0.5          # [m/s]
    max_angular: float = 2.0         # [rad/s]
    max_linear_accel: float = 1.0    # [m/s^2]
    max_angular_accel: float = 3.0   # [rad/s^2]
    cmd_timeout: float = 0.5         # [s] of simulated time

    def check(self) -> DriveLimits:
        """Raise ValueError naming the first limit that is not a positive number."""
        for name in ("max_linear", "max_angular", "max_linear_accel", "max_angular_accel",
                     "cmd_timeout"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number, got {value!r}")
        return self


def _toward(current: float, target: float, max_change: float) -> float:
    if target > current + max_change:
        return current + max_change
    if target < current - max_change:
        return current - max_change
    return target


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


class DiffDrive:
    """The drive of one robot: the latest command and the velocity it produces.

    `command(v, w, t)` records a command received at simulated time t [s]; `update(t, dt)`
    returns the (v, w) to apply during the step from t to t + dt and keeps it as the current
    velocity.
    """

    def __init__(self, limits: DriveLimits) -> None:
        self.limits = limits
        self.v = 0.0
        self.w = 0.0
        self.cmd_v = 0.0
        self.cmd_w = 0.0
        self.cmd_time: float | None = None

    def command(self, v: float, w: float, t: float) -> None:
        """Record a command; a non-finite component counts as 0."""
        self.cmd_v = _clamp(v, self.limits.max_linear) if math.isfinite(v) else 0.0
        self.cmd_w = _clamp(w, self.limits.max_angular) if math.isfinite(w) else 0.0
        self.cmd_time = t

    def target(self, t: float) -> tuple[float, float]:
        """The commanded (v, w) in force at time t: (0, 0) when none or stale."""
        if self.cmd_time is None or t - self.cmd_time > self.limits.cmd_timeout:
            return 0.0, 0.0
        return self.cmd_v, self.cmd_w

    def update(self, t: float, dt: float) -> tuple[float, float]:
        """The (v, w) to apply from t to t + dt, within the acceleration limits."""
        tv, tw = self.target(t)
        self.v = _toward(self.v, tv, self.limits.max_linear_accel * dt)
        self.w = _toward(self.w, tw, self.limits.max_angular_accel * dt)
        return self.v, self.w

    def stop(self) -> None:
        """Forget the velocity (after a teleport or when the body is blocked)."""
        self.v = self.w = 0.0


def world_velocity(v: float, w: float, yaw: float) -> tuple[float, float, float]:
    """(vx, vy, wz) in the map frame of a robot heading `yaw` moving at (v, w)."""
    return v * math.cos(yaw), v * math.sin(yaw), w
