"""A kinematic grid world for exercising the navigation stack without ROS or a physics
engine: maps drawn as text or boxes, an example two-room house with regions, a
ray-casting laser and wheel odometry with noise and drift. The unit tests and
bench/navigation.py drive the planner, follower and filter through it."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from mrs_synthesis.maps.occupancy import OccupancyMap
from mrs_synthesis.maps.regions import Region, RegionMap

from .costmap import Costmap
from .follower import FollowerConfig, PurePursuit
from .mcl import MonteCarloLocalizer, Scan
from .planner import GridPlanner
from .pose2d import PoseLike, compose, wrap

Floats = npt.NDArray[np.float64]


def grid_from_text(text: str, resolution: float = 0.05,
                   origin: Sequence[float] = (0.0, 0.0, 0.0), scale: int = 1) -> OccupancyMap:
    """An OccupancyMap from rows of text ('#' occupied, '?' unknown, anything else free);
    the first text row is the top of the map. Each character becomes scale x scale cells."""
    rows = [line for line in text.strip("\n").splitlines()]
    width = max(len(r) for r in rows)
    chars = np.array([list(r.ljust(width)) for r in rows])
    data = np.zeros(chars.shape, dtype=np.int8)
    data[chars == "#"] = 100
    data[chars == "?"] = -1
    data = np.kron(data, np.ones((scale, scale), dtype=np.int8))
    return OccupancyMap(np.flipud(data), resolution, origin)


def draw_box(data: npt.NDArray[np.int8], resolution: float, x0: float, y0: float, x1: float,
             y1: float, value: int = 100) -> None:
    """Fill the cells of map-frame box [x0, x1] x [y0, y1] [m] (origin at 0, 0)."""
    c0, c1 = int(round(x0 / resolution)), int(round(x1 / resolution))
    r0, r1 = int(round(y0 / resolution)), int(round(y1 / resolution))
    data[r0:r1, c0:c1] = value


def house(resolution: float = 0.05) -> tuple[OccupancyMap, RegionMap]:
    """A 6 m x 4 m house of two rooms joined by a 0.8 m door, with a table in the right
    room and a nook walled off in the left one (so no two places look alike); regions
    Left, Right and Nook."""
    res = resolution
    data = np.zeros((int(round(4.0 / res)), int(round(6.0 / res))), dtype=np.int8)
    for box in [(0, 0, 6, 0.05), (0, 3.95, 6, 4), (0, 0, 0.05, 4), (5.95, 0, 6, 4),
                (2.5, 0, 2.55, 1.6), (2.5, 2.4, 2.55, 4),      # the wall with the door
                (3.8, 2.6, 4.3, 3.0),                          # a table
                (0, 1.0, 0.8, 1.05), (0.75, 0.6, 0.8, 1.05)]:  # the nook's walls
        draw_box(data, res, *box)
    grid = OccupancyMap(data, res, (0.0, 0.0, 0.0))
    regions = RegionMap([
        Region("Left", [(0.05, 1.05), (2.5, 1.05), (2.5, 3.95), (0.05, 3.95)]),
        Region("Right", [(2.55, 0.05), (5.95, 0.05), (5.95, 3.95), (2.55, 3.95)]),
        Region("Nook", [(0.05, 0.05), (0.75, 0.05), (0.75, 1.0), (0.05, 1.0)]),
    ], map_path="")          # no map file: the grid above is the map
    return grid, regions


def ray_cast(grid: OccupancyMap, pose: PoseLike, angles: npt.ArrayLike, range_max: float,
             step: float | None = None) -> Floats:
    """True ranges [m] of beams at `angles` (robot frame) from `pose` (x, y, yaw) on `grid`
    (marching at a quarter cell; inf where nothing is hit within range_max)."""
    x, y, yaw = pose
    step = step or grid.resolution / 4.0
    t = np.arange(step, range_max + step, step)
    a = yaw + np.asarray(angles)
    px = x + np.cos(a)[:, None] * t[None, :]
    py = y + np.sin(a)[:, None] * t[None, :]
    ox, oy, _ = grid.origin
    cols = np.floor((px - ox) / grid.resolution).astype(int)
    rows = np.floor((py - oy) / grid.resolution).astype(int)
    inside = (rows >= 0) & (rows < grid.height) & (cols >= 0) & (cols < grid.width)
    hit = ~inside
    hit[inside] = grid.data[rows[inside], cols[inside]] > 50
    first = np.argmax(hit, axis=1)
    ranges = np.where(hit.any(axis=1), t[first], np.inf)
    return ranges


class Laser:
    """A 360-beam laser like a TurtleBot3's LDS-01: angles, range limits, noise."""

    def __init__(self, n_beams: int = 360, range_min: float = 0.12, range_max: float = 3.5,
                 sigma: float = 0.01) -> None:
        self.angle_min = 0.0
        self.angle_increment = 2 * math.pi / n_beams
        self.angles = self.angle_min + self.angle_increment * np.arange(n_beams)
        self.range_min = range_min
        self.range_max = range_max
        self.sigma = sigma

    def scan(self, grid: OccupancyMap, pose: PoseLike, rng: np.random.Generator) -> Floats:
        ranges = ray_cast(grid, pose, self.angles, self.range_max)
        noisy = ranges + rng.normal(0.0, self.sigma, ranges.shape)
        noisy[~np.isfinite(ranges)] = self.range_max + 1.0
        return noisy


class NoisyOdometry:
    """Wheel odometry: integrates true motion increments scaled by per-step errors
    (`trans_sigma` of the distance, `rot_sigma` of the rotation, plus `drift` [rad/m])."""

    def __init__(self, start: Sequence[float], rng: np.random.Generator, trans_sigma: float = 0.02,
                 rot_sigma: float = 0.02, drift: float = 0.01) -> None:
        self.pose = np.array(start, dtype=float)
        self.rng = rng
        self.trans_sigma, self.rot_sigma, self.drift = trans_sigma, rot_sigma, drift

    def move(self, d_trans: float, d_rot: float) -> Floats:
        """Apply one true motion increment (forward d_trans [m] then d_rot [rad])."""
        t = d_trans * (1.0 + self.rng.normal(0.0, self.trans_sigma))
        r = d_rot * (1.0 + self.rng.normal(0.0, self.rot_sigma)) + self.drift * abs(d_trans)
        x, y, yaw = self.pose
        self.pose = np.array([x + t * math.cos(yaw + r / 2), y + t * math.sin(yaw + r / 2),
                              yaw + r])
        return self.pose.copy()


def integrate(pose: PoseLike, v: float, w: float, dt: float) -> Floats:
    """Exact unicycle motion from `pose` under (v [m/s], w [rad/s]) for dt [s]."""
    x, y, yaw = pose
    if abs(w) < 1e-9:
        return np.array([x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw])
    r = v / w
    return np.array([x + r * (math.sin(yaw + w * dt) - math.sin(yaw)),
                     y - r * (math.cos(yaw + w * dt) - math.cos(yaw)), yaw + w * dt])


def drive_route(grid: OccupancyMap, start: Sequence[float], route: Sequence[Sequence[float]],
                localizer: MonteCarloLocalizer, rng: np.random.Generator, laser: Laser | None = None,
                odometry: NoisyOdometry | None = None, dt: float = 0.1,
                planner: GridPlanner | None = None, follower: PurePursuit | None = None,
                max_steps: int = 5000) -> tuple[Floats, Floats]:
    """Drive a robot from `start` (x, y, yaw) through the `route` points with the planner
    and pure pursuit steering on the true pose, feeding `localizer` (a
    MonteCarloLocalizer) one scan per step with the noisy odometry pose. Returns the
    localization error [m] (map -> odom composed with odometry, against the truth) at
    every step and the true poses."""
    laser = laser or Laser()
    odometry = odometry or NoisyOdometry((0.0, 0.0, 0.0), rng)
    planner = planner or GridPlanner(Costmap(grid, 0.15, 0.6, 4.0))
    follower = follower or PurePursuit(FollowerConfig())
    truth = np.array(start, dtype=float)
    errors: list[float] = []
    poses: list[Floats] = []
    for goal in route:
        follower.set_path(planner.plan(tuple(truth[:2]), goal).points)
        while not follower.done and len(errors) < max_steps:
            v, w = follower.command(truth, dt)
            new = integrate(truth, v, w, dt)
            step = math.copysign(math.hypot(*(new[:2] - truth[:2])), v)
            odometry.move(step, wrap(new[2] - truth[2]))
            truth = new
            ranges = laser.scan(grid, truth, rng)
            localizer.update(tuple(odometry.pose), Scan(
                ranges, laser.angle_min, laser.angle_increment, laser.range_min,
                laser.range_max))
            map_to_odom = localizer.map_to_odom()
            if map_to_odom is None:
                raise AssertionError("the localizer updates on its first scan")
            ox, oy, oyaw = odometry.pose
            estimate = compose(map_to_odom, (ox, oy, oyaw))
            errors.append(math.hypot(estimate[0] - truth[0], estimate[1] - truth[1]))
            poses.append(truth.copy())
    return np.array(errors), np.array(poses)
