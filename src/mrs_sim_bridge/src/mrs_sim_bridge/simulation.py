"""The whole simulated world, ROS-free: physics, drives, odometry, lasers, scenario.

`Simulation(scenario, config)` builds the PyBullet world from the scenario's map and puts
its robots at their start poses. Each `step()` advances simulated time by one physics step
of 1 / physics_rate seconds and returns a `Step` saying what fell due at the new time: the
clock, odometry and ground truth (all robots at once), the scans that were taken (robots'
scans are spread over the scan period), the sensor valuations to publish (on change and at
sensor_rate) and the events. The scenario (objects, effects, sensors) is evaluated at
scenario_rate. Time is counted in integer nanoseconds so that rates never drift.

`command(robot, v, w)` and `set_actions(robot, values)` feed it what the robots' software
sends (cmd_vel, props). The ROS node (`ros_bridge.py`) is a thin layer over this class,
and so are the tests and the benchmark.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from .drive import DiffDrive, world_velocity
from .geometry import RegionIndex
from .laser import Laser, LaserConfig
from .objects import Event, ObjectSet
from .odometry import Odometry, OdometryNoise, make_rng
from .raycast import ScanCaster
from .rules import Rules
from .scenario import RobotSpec, Scenario, wall_clearance
from .world import World

NS = 1_000_000_000
BODY_CLEARANCE = 0.05    # [m] from a robot body's top to the laser plane (> Bullet's margin)


@dataclass(frozen=True)
class SimConfig:
    physics_rate: float = 100.0        # [Hz]
    clock_rate: float = 100.0          # [Hz] of simulated time
    odom_rate: float = 50.0            # [Hz] odometry and its tf
    ground_truth_rate: float = 10.0    # [Hz]
    scan_rate: float = 10.0            # [Hz]
    sensor_rate: float = 2.0           # [Hz] steady re-publishing of sensor valuations
    scenario_rate: float = 20.0        # [Hz] objects, effects and sensors are evaluated
    laser: LaserConfig = LaserConfig()
    odom_noise: OdometryNoise = OdometryNoise()
    seed: int = 0
    gui: bool = False

    RATES: ClassVar[tuple[str, ...]] = (
        "clock_rate", "odom_rate", "ground_truth_rate", "scan_rate", "sensor_rate",
        "scenario_rate")

    def check(self) -> SimConfig:
        """Raise ValueError naming the first bad setting."""
        if not (math.isfinite(self.physics_rate) and 1 <= self.physics_rate <= 10000):
            raise ValueError(f"physics_rate must be in 1..10000 Hz, got {self.physics_rate}")
        for name in self.RATES:
            rate = getattr(self, name)
            if not (math.isfinite(rate) and 0 < rate <= self.physics_rate):
                raise ValueError(f"{name} must be in (0, physics_rate={self.physics_rate:g}] Hz, "
                                 f"got {rate}")
        self.laser.check()
        if self.laser.height < 2 * BODY_CLEARANCE:
            raise ValueError(f"height of the laser must be >= {2 * BODY_CLEARANCE:g} m, "
                             f"got {self.laser.height}")
        self.odom_noise.check()
        return self


class Schedule:
    """Falls due every `period_ns` nanoseconds, first at `first_ns` (the first step at or
    after it)."""

    def __init__(self, rate: float, first_ns: float = 0) -> None:
        self.period_ns = int(round(NS / rate))
        self.next_ns = int(first_ns)

    def due(self, now_ns: int) -> bool:
        if now_ns < self.next_ns:
            return False
        self.next_ns += self.period_ns
        if self.next_ns <= now_ns:          # a rate above the step rate: once per step
            self.next_ns = now_ns + self.period_ns
        return True


@dataclass
class RobotState:
    """One robot: its scenario entry, drive, odometry and latest true state (map frame)."""
    spec: RobotSpec
    index: int
    drive: DiffDrive
    odometry: Odometry
    scans: Schedule
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    wz: float = 0.0

    @property
    def name(self) -> str:
        return self.spec.name

    def body_twist(self) -> tuple[float, float, float]:
        """(forward, lateral, turn) true velocity in the robot's frame [m/s, m/s, rad/s]."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return c * self.vx + s * self.vy, -s * self.vx + c * self.vy, self.wz


@dataclass
class Step:
    """What fell due at simulated time `time_ns` (the end of the step)."""
    time_ns: int = 0
    clock: bool = False
    odom: bool = False
    ground_truth: bool = False
    scans: list[tuple[int, npt.NDArray[np.float32]]] = field(
        default_factory=list)                      # [(robot index, float32 ranges)]
    sensors: list[tuple[int, dict[str, bool]]] = field(
        default_factory=list)                      # [(robot index, {name: bool})]
    events: list[Event] = field(default_factory=list)

    @property
    def time(self) -> float:
        return self.time_ns / NS


class Simulation:
    """The world of one scenario; see the module docstring."""

    def __init__(self, scenario: Scenario, config: SimConfig = SimConfig()) -> None:
        self.scenario = scenario
        self.config = config.check()
        self.dt_ns = int(round(NS / config.physics_rate))
        self.dt = self.dt_ns / NS
        self.time_ns = 0
        self.steps = 0
        self.world = World(scenario.occupancy, self.dt, gui=config.gui)
        self.caster = ScanCaster(scenario.occupancy)      # the laser's beams, in C
        self.regions = RegionIndex(scenario.regions)
        self.laser = Laser(config.laser, make_rng(config.seed, 10_000))
        n = len(scenario.robots)
        scan_period = NS / config.scan_rate
        self.robots: list[RobotState] = []
        for i, spec in enumerate(scenario.robots):
            x, y, yaw = spec.pose
            # the body stays below the laser plane (see world.py)
            body = min(spec.height, config.laser.height - BODY_CLEARANCE)
            self.world.add_robot(x, y, yaw, spec.radius, spec.height, body, _color(i))
            offset = int(round(i * scan_period / n / self.dt_ns)) * self.dt_ns
            first = int(round(scan_period)) + offset
            robot = RobotState(spec, i, DiffDrive(spec.limits),
                               Odometry(spec.pose, config.odom_noise, make_rng(config.seed, i)),
                               Schedule(config.scan_rate, first))
            robot.x, robot.y, robot.yaw = x, y, yaw
            self.robots.append(robot)
        self.by_name = {r.name: r for r in self.robots}
        self.robot_xy = {r.name: (r.x, r.y) for r in self.robots}
        occupancy = scenario.occupancy

        def is_clear(x: float, y: float) -> bool:
            if occupancy is None:
                raise AssertionError("the scenario has no map to place an object in")
            return occupancy.is_free_point(x, y) and wall_clearance(occupancy, x, y, 0.1) is None

        self.objects = ObjectSet(scenario.objects, self.regions.region_at, is_clear)
        self.rules = Rules(scenario, self.objects, self.regions, self.robot_xy)
        self.markers = {o.id: self.world.add_marker(0.12, _object_color(o.type))
                        for o in self.objects.objects}
        self.sensor_values: dict[str, dict[str, bool]] = {}   # by robot, set by _tick
        c = config
        self.schedules = {name: Schedule(getattr(c, name), NS / getattr(c, name))
                          for name in SimConfig.RATES if name != "scan_rate"}
        self._pending = Step()
        self._tick(self._pending, force_sensors=True)

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self.time_ns / NS

    def robot(self, name: str) -> RobotState:
        return self.by_name[name]

    # -- inputs ------------------------------------------------------------------------

    def command(self, name: str, v: float, w: float) -> None:
        """A velocity command (forward [m/s], turn [rad/s]) for robot `name`, now."""
        self.by_name[name].drive.command(float(v), float(w), self.time)

    def set_actions(self, name: str, values: Mapping[str, object]) -> None:
        """The action values {proposition: bool} that robot `name` publishes."""
        self.rules.set_actions(name, values)

    def teleport(self, name: str, x: float, y: float, yaw: float) -> None:
        """Put robot `name` at (x, y, yaw) at rest; its odometry does not see the jump
        (like a robot carried by hand, the kidnapped-robot case of localization)."""
        r = self.by_name[name]
        self.world.teleport(r.index, x, y, yaw)
        r.x, r.y, r.yaw, r.vx, r.vy, r.wz = x, y, yaw, 0.0, 0.0, 0.0
        r.drive.stop()
        r.odometry.reset(x, y, yaw)
        self.robot_xy[name] = (x, y)

    # -- stepping ----------------------------------------------------------------------

    def step(self) -> Step:
        """Advance one physics step; returns the `Step` of what fell due."""
        out, self._pending = self._pending, Step()
        t, dt = self.time, self.dt
        world = self.world
        for r in self.robots:
            v, w = r.drive.update(t, dt)
            # heading at mid-step: the step's straight motion is the chord of the arc
            world.set_velocity(r.index, *world_velocity(v, w, r.yaw + 0.5 * w * dt))
        world.step()
        self.time_ns += self.dt_ns
        self.steps += 1
        now = self.time_ns
        for r in self.robots:
            r.x, r.y, r.yaw, r.vx, r.vy, r.wz = world.state(r.index)
            r.odometry.update(r.x, r.y, r.yaw, dt)
            self.robot_xy[r.name] = (r.x, r.y)
        out.time_ns = now
        s = self.schedules
        out.clock = s["clock_rate"].due(now)
        out.odom = s["odom_rate"].due(now)
        out.ground_truth = s["ground_truth_rate"].due(now)
        for r in self.robots:
            if r.scans.due(now):
                out.scans.append((r.index, self.scan(r)))
        if s["scenario_rate"].due(now):
            self._tick(out, force_sensors=s["sensor_rate"].due(now))
        elif s["sensor_rate"].due(now):
            out.sensors.extend((r.index, self.sensor_values[r.name]) for r in self.robots)
        return out

    def scan(self, robot: RobotState) -> npt.NDArray[np.float32]:
        """The ranges of one scan of `robot` (a RobotState) from its current pose: the
        walls (the map's occupied cells, which are the world's) and the other robots as
        circles, by `raycast.ScanCaster`; PyBullet's own ray test (`World.cast_rays`) gives
        the same walls 0.5 mm nearer at five times the cost."""
        laser = self.laser
        circles = [(o.x, o.y, o.spec.radius) for o in self.robots if o is not robot]
        true = self.caster.distances(robot.x, robot.y, laser.angles + robot.yaw, circles,
                                     laser.config.range_max)
        return laser.measure(true)

    def _tick(self, out: Step, force_sensors: bool) -> None:
        """The scenario at the current time: objects, effects, then sensors."""
        t = self.time
        out.events.extend(self.objects.update(t, 1.0 / self.config.scenario_rate, self.robot_xy))
        out.events.extend(self.rules.apply(t))
        for r in self.robots:
            values = self.rules.sensor_values(r.name)
            if force_sensors or values != self.sensor_values.get(r.name):
                out.sensors.append((r.index, values))
            self.sensor_values[r.name] = values
        if self.world.gui:
            for obj in self.objects.objects:
                z = 0.1 if obj.present else -10.0
                self.world.move_marker(self.markers[obj.id], obj.x, obj.y, z + 0.3 * bool(obj.holder))

    def close(self) -> None:
        self.world.close()
        self.caster.close()


class StartGate:
    """Whether every executor of the team has started (`report`): chosen its initial
    state, or halted. Until then the bridge paces time at its start-up factor, so that a
    robot whose nodes are still connecting, or whose localizer has not answered yet,
    misses no simulated second of its mission however fast the rest could run."""

    def __init__(self, topics: Sequence[str]) -> None:
        self.waiting = set(topics)

    @property
    def open(self) -> bool:
        return not self.waiting

    def report(self, topic: str, started: bool) -> bool:
        """The executor on status `topic` has `started` or not; True when this report
        opens the gate."""
        if started and topic in self.waiting:
            self.waiting.discard(topic)
            return not self.waiting
        return False


class Pacer:
    """Holds simulated time to at most `real_time_factor` times wall time (0: no cap)."""

    def __init__(self, real_time_factor: float, clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], object] = time.sleep) -> None:
        self.factor = float(real_time_factor)
        self.clock, self.sleep = clock, sleep
        self.start_wall: float | None = None
        self.start_sim = 0.0

    def set_factor(self, real_time_factor: float) -> None:
        """Pace at `real_time_factor` from the next `wait` on (0: no cap), counting from
        that instant: the time already run is not made up for."""
        if float(real_time_factor) != self.factor:
            self.factor, self.start_wall = float(real_time_factor), None

    def wait(self, sim_time: float) -> None:
        """Sleep until wall time has caught up with `sim_time` [s] at the factor."""
        if self.factor <= 0:
            return
        if self.start_wall is None:
            self.start_wall, self.start_sim = self.clock(), sim_time
            return
        ahead = (sim_time - self.start_sim) / self.factor - (self.clock() - self.start_wall)
        if ahead > 0.001:
            self.sleep(ahead)


def _color(i: int) -> tuple[float, float, float, float]:
    palette = [(0.2, 0.4, 0.9, 1), (0.9, 0.3, 0.2, 1), (0.2, 0.7, 0.3, 1),
               (0.8, 0.6, 0.1, 1), (0.6, 0.3, 0.8, 1)]
    return palette[i % len(palette)]


def _object_color(kind: str) -> tuple[float, float, float, float]:
    return {"waste": (0.45, 0.3, 0.1, 1), "mail": (1, 1, 1, 1),
            "thief": (0, 0, 0, 1)}.get(kind, (1, 0, 1, 1))
