"""Path following by pure pursuit (Coulter, "Implementation of the Pure Pursuit Path
Tracking Algorithm", CMU-RI-TR-92-01, 1992) for a differential-drive robot, within its
speed and acceleration limits.

Each step: project the robot onto the path (searching forward from the last projection,
so a path that doubles back is not short-cut), take the point one lookahead distance
further along the path, and drive on the arc through it: curvature `2 y / (x^2 + y^2)`
with (x, y) that point in the robot frame. When the point lies more than
`rotate_in_place_angle` off the heading the robot turns on the spot first. Speed is capped
so the robot can stop at the goal with its deceleration limit, and so the turn rate stays
within its limit; then both commands are limited in change per step by the accelerations.
At the goal position a pose goal's heading is reached by turning in place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .pose2d import PoseLike, wrap

Floats = npt.NDArray[np.float64]


@dataclass(frozen=True)
class FollowerConfig:
    max_vel_x: float = 0.22             # [m/s]
    max_vel_theta: float = 2.0          # [rad/s]
    acc_lim_x: float = 1.0              # [m/s^2]
    acc_lim_theta: float = 3.0          # [rad/s^2]
    lookahead: float = 0.3              # [m]
    rotate_in_place_angle: float = 0.9  # heading error that stops forward motion [rad]
    turn_gain: float = 2.5              # turn rate per heading error when turning [1/s]
    xy_goal_tolerance: float = 0.08     # [m]
    yaw_goal_tolerance: float = 0.15    # [rad]


def _limit(value: float, last: float, rate: float, dt: float, bound: float) -> float:
    value = min(max(value, -bound), bound)
    step = rate * dt
    return min(max(value, last - step), last + step)


class PurePursuit:
    """Follows one path at a time (`set_path`); `command(pose, dt)` gives (v, w).

    Attributes after each command: `cross_track` (distance from the path [m]),
    `remaining` (path length left [m]), `done` (goal reached, robot told to stop).
    """

    def __init__(self, config: FollowerConfig = FollowerConfig()) -> None:
        self.config = config
        self.points: Floats | None = None
        self.goal_yaw: float | None = None
        self.last = (0.0, 0.0)
        self.cross_track = 0.0
        self.remaining = 0.0
        self.done = False

    def set_path(self, points: npt.ArrayLike, goal_yaw: float | None = None) -> None:
        """Follow `points` (N x 2 map-frame waypoints, first near the robot); with
        `goal_yaw` [rad], finish facing it. Keeps the current velocities (a replanned path
        continues smoothly)."""
        pts = np.asarray(points, dtype=float)
        if len(pts) == 1:
            pts = np.vstack([pts, pts])
        self.points = pts
        seg = np.diff(pts, axis=0)
        self._seg = seg
        self._seg_len = np.linalg.norm(seg, axis=1)
        self._cum = np.concatenate([[0.0], np.cumsum(self._seg_len)])
        self._index = 0
        self._s = 0.0
        self.goal_yaw = goal_yaw
        self.done = False
        self.remaining = float(self._cum[-1])

    def stop(self) -> None:
        """Forget the path and the velocities (the robot is told to stop)."""
        self.points = None
        self.last = (0.0, 0.0)

    def _path(self) -> Floats:
        if self.points is None:
            raise AssertionError("no path set (set_path)")
        return self.points

    def _project(self, x: float, y: float) -> tuple[float, float]:
        """Arc length [m] of the closest path point at or after the last projection (within
        a window ahead), and the distance to it."""
        window = self._s + 2.0 * self.config.lookahead + 1.0
        last = int(np.searchsorted(self._cum, window, side="right"))
        idx = np.arange(self._index, max(min(last, len(self._seg)), self._index + 1))
        a = self._path()[idx]
        d = self._seg[idx]
        length2 = np.maximum(self._seg_len[idx] ** 2, 1e-12)
        t = np.clip(((x - a[:, 0]) * d[:, 0] + (y - a[:, 1]) * d[:, 1]) / length2, 0.0, 1.0)
        px, py = a[:, 0] + t * d[:, 0], a[:, 1] + t * d[:, 1]
        dist = np.hypot(px - x, py - y)
        k = int(np.argmin(dist))
        self._index = int(idx[k])
        self._s = float(self._cum[idx[k]] + t[k] * self._seg_len[idx[k]])
        return self._s, float(dist[k])

    def _point_at(self, s: float) -> Floats:
        """The path point at arc length s (clamped to the path)."""
        s = min(max(s, 0.0), self._cum[-1])
        i = min(int(np.searchsorted(self._cum, s, side="right")) - 1, len(self._seg) - 1)
        t = (s - self._cum[i]) / self._seg_len[i] if self._seg_len[i] > 0 else 0.0
        return self._path()[i] + t * self._seg[i]

    def ahead(self, distance: float, skip: float = 0.0) -> Floats:
        """The path polyline (M x 2) from `skip` [m] past the robot's projection to
        `distance` [m] past it."""
        end = float(self._cum[-1])
        s0, s1 = min(self._s + skip, end), min(self._s + distance, end)
        if s1 <= s0:
            return np.zeros((0, 2))
        inner = self._path()[(self._cum > s0) & (self._cum < s1)]
        return np.vstack([self._point_at(s0), inner, self._point_at(s1)])

    def command(self, pose: PoseLike, dt: float) -> tuple[float, float]:
        """The velocity command (v [m/s], w [rad/s]) for the robot at `pose` (x, y, yaw) in
        the map frame, `dt` [s] after the previous command. Updates `cross_track`,
        `remaining`, `done`."""
        if self.points is None:
            raise AssertionError("command() before set_path()")
        x, y, yaw = pose
        s, self.cross_track = self._project(x, y)
        goal = self.points[-1]
        to_goal = math.hypot(goal[0] - x, goal[1] - y)
        self.remaining = float(self._cum[-1] - s)
        if self.remaining < 1e-6:  # projected onto the end: what is left is the gap
            self.remaining = to_goal
        if to_goal <= self.config.xy_goal_tolerance:
            v, w = self._finish(yaw)
        else:
            v, w = self._pursue(x, y, yaw, s, to_goal)
        return self._output(v, w, dt)

    def _pursue(self, x: float, y: float, yaw: float, s: float,
                to_goal: float) -> tuple[float, float]:
        c = self.config
        tx, ty = self._point_at(s + c.lookahead)
        if math.hypot(tx - x, ty - y) < 0.5 * c.lookahead:
            tx, ty = self._path()[-1]  # near the end: aim at the goal itself
        dx, dy = tx - x, ty - y
        lx = math.cos(yaw) * dx + math.sin(yaw) * dy
        ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
        alpha = math.atan2(ly, lx)
        if abs(alpha) > c.rotate_in_place_angle:
            return 0.0, math.copysign(min(c.max_vel_theta, c.turn_gain * abs(alpha)), alpha)
        curvature = 2.0 * ly / max(lx * lx + ly * ly, 1e-9)
        # stop at the goal with half the deceleration limit; never crawl below 2 cm/s
        stopping = math.sqrt(c.acc_lim_x * max(to_goal - c.xy_goal_tolerance, 0.0))
        v = min(c.max_vel_x, max(stopping, 0.02))
        v *= max(0.0, 1.0 - abs(alpha) / c.rotate_in_place_angle) ** 0.5
        if abs(curvature) * v > c.max_vel_theta:
            v = c.max_vel_theta / abs(curvature)
        return v, v * curvature

    def _finish(self, yaw: float) -> tuple[float, float]:
        c = self.config
        if self.goal_yaw is None:
            self.done = True
            return 0.0, 0.0
        err = wrap(self.goal_yaw - yaw)
        if abs(err) <= c.yaw_goal_tolerance:
            self.done = True
            return 0.0, 0.0
        return 0.0, math.copysign(min(c.max_vel_theta, max(c.turn_gain * abs(err), 0.3)), err)

    def _output(self, v: float, w: float, dt: float) -> tuple[float, float]:
        c = self.config
        if self.done:
            self.last = (0.0, 0.0)
            return self.last
        v = _limit(v, self.last[0], c.acc_lim_x, dt, c.max_vel_x)
        w = _limit(w, self.last[1], c.acc_lim_theta, dt, c.max_vel_theta)
        self.last = (v, w)
        return v, w
