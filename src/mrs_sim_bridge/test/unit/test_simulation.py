"""The physical world: walls stop robots at their radius, robots do not pass through each
other, the laser reads the true distances, outputs fall due at their rates."""

import math
from pathlib import Path

import numpy as np
import pytest

from mrs_sim_bridge.laser import LaserConfig
from mrs_sim_bridge.odometry import OdometryNoise
from mrs_sim_bridge.scenario import load_scenario
from mrs_sim_bridge.simulation import NS, Pacer, Schedule, SimConfig, Simulation, StartGate

DATA = Path(__file__).resolve().parent.parent / "data"
EXACT = SimConfig(laser=LaserConfig(noise=0.0), odom_noise=OdometryNoise.exact())


@pytest.fixture
def box():
    sim = Simulation(load_scenario(DATA / "box.scenario.yaml"), EXACT)
    yield sim
    sim.close()


def drive(sim, commands, seconds):
    """Step `seconds`, re-sending `commands` {robot: (v, w)} every 0.1 s."""
    steps = int(round(seconds / sim.dt))
    every = int(round(0.1 / sim.dt))
    for k in range(steps):
        if k % every == 0:
            for name, (v, w) in commands.items():
                sim.command(name, v, w)
        sim.step()


def test_the_map_becomes_four_wall_rectangles(box):
    assert len(box.world.rectangles) == 4, box.world.rectangles
    assert len(box.world.wall_ids) == 4 and box.world.mesh_id is None   # built when needed
    box.world.cast_rays(np.zeros((1, 3)), np.ones((1, 3)))
    assert box.world.mesh_id is not None


def test_a_robot_driven_at_a_wall_stops_at_its_radius(box):
    drive(box, {"R1": (0.5, 0.0)}, 16.0)
    r = box.robot("R1")
    gap = 7.9 - r.x                             # centre to the wall's inner face [m]
    assert gap == pytest.approx(0.2, abs=0.01), gap
    assert abs(r.y - 1.0) < 1e-6 and abs(r.yaw) < 1e-6, (r.y, r.yaw)
    front = box.scan(r)[180]                    # beam at angle 0 looks ahead
    assert front == pytest.approx(gap, abs=1e-3), (front, gap)
    assert math.hypot(r.vx, r.vy) < 0.01


def test_two_robots_cannot_pass_through_each_other(box):
    drive(box, {"R2": (0.5, 0.0), "R3": (0.5, 0.0)}, 10.0)
    r2, r3 = box.robot("R2"), box.robot("R3")
    assert r3.x - r2.x == pytest.approx(0.45, abs=0.01), (r2.x, r3.x)   # radii 0.2 + 0.25
    assert r2.x > 2.5 and r3.x < 4.5            # both moved before they met
    front2 = box.scan(r2)[180]
    assert front2 == pytest.approx(r3.x - r2.x - 0.25, abs=2e-3), front2


def test_a_robot_cannot_push_through_a_standing_one(box):
    box.teleport("R3", 4.0, 3.0, math.pi / 2)   # R3 stands across R2's way
    drive(box, {"R2": (0.5, 0.0), "R3": (0.0, 0.0)}, 8.0)
    r2, r3 = box.robot("R2"), box.robot("R3")
    assert math.hypot(r3.x - r2.x, r3.y - r2.y) >= 0.44, (r2.x, r3.x)
    assert r2.x < r3.x


def test_an_oblique_approach_slides_along_the_wall_but_never_through(box):
    box.teleport("R1", 6.0, 1.0, math.radians(30))
    drive(box, {"R1": (0.5, 0.0)}, 10.0)
    r = box.robot("R1")
    assert r.x <= 7.9 - 0.2 + 0.01, r.x
    assert r.y <= 3.9 - 0.2 + 0.01, r.y


def ray_distance(x, y, a, box, circles):
    """Distance from (x, y) along angle a to the inner faces of `box` (xmin, ymin, xmax,
    ymax) or the nearest of `circles` [(cx, cy, r)]."""
    c, s = math.cos(a), math.sin(a)
    xmin, ymin, xmax, ymax = box
    ts = [t for t in ((xmax - x) / c if c else math.inf, (xmin - x) / c if c else math.inf,
                      (ymax - y) / s if s else math.inf, (ymin - y) / s if s else math.inf)
          if t > 0]
    for cx, cy, r in circles:
        b = c * (cx - x) + s * (cy - y)
        d2 = (cx - x) ** 2 + (cy - y) ** 2 - b * b
        if b > 0 and d2 < r * r:
            ts.append(b - math.sqrt(r * r - d2))
    return min(ts)


def test_every_beam_reads_the_distance_to_the_walls_and_robots(box):
    box.teleport("R1", 2.0, 1.5, 0.3)
    r = box.robot("R1")
    ranges = box.scan(r)
    circles = [(o.x, o.y, o.spec.radius) for o in box.robots if o is not r]
    inner = (0.1, 0.1, 7.9, 3.9)                 # the cells' borders, exactly
    expected = np.array([ray_distance(r.x, r.y, a, inner, circles)
                         for a in box.laser.angles + r.yaw])
    walls = np.array([ray_distance(r.x, r.y, a, inner, []) for a in box.laser.angles + r.yaw])
    on_robot = expected < walls
    assert np.count_nonzero(on_robot) > 20       # some beams end on R2 and R3
    err = np.abs(ranges - expected)              # float32 ranges
    assert err.max() < 1e-5, err.max()


def test_misses_read_inf():
    cfg = SimConfig(laser=LaserConfig(range_max=1.0, noise=0.0))
    sim = Simulation(load_scenario(DATA / "box.scenario.yaml"), cfg)
    try:
        ranges = sim.scan(sim.robot("R1"))         # R1 at (1, 1): walls 0.9 m W and S
        assert ranges[180] == np.inf               # the east wall is 6.9 m away
        assert ranges[0] == pytest.approx(0.9, abs=1e-3)
    finally:
        sim.close()


def test_a_stale_command_stops_the_robot(box):
    box.command("R1", 0.5, 0.0)
    for _ in range(300):
        box.step()
    r = box.robot("R1")
    # ramps up to 0.5 m/s in the 0.5 s the command is fresh (0.125 m), then decelerates
    # at 1 m/s^2 (another 0.125 m) and stands
    assert r.x - 1.0 == pytest.approx(0.25, abs=0.01), r.x
    assert math.hypot(r.vx, r.vy) < 1e-6


def test_outputs_fall_due_at_their_rates(box):
    counts = {"clock": 0, "odom": 0, "truth": 0, "scans": 0, "sensors": 0}
    for _ in range(200):                           # 2 s at 100 Hz
        step = box.step()
        counts["clock"] += step.clock
        counts["odom"] += step.odom
        counts["truth"] += step.ground_truth
        counts["scans"] += len(step.scans)
        counts["sensors"] += len(step.sensors)
    assert box.time_ns == 2 * NS
    # scans: R1 at 0.1, 0.2, ... 2.0 s (20), R2 from 0.13 s (19), R3 from 0.17 s (19);
    # sensors: the initial valuation and 4 steady ones (0.5 s apart) of 3 robots
    assert counts == {"clock": 200, "odom": 100, "truth": 20, "scans": 58, "sensors": 15}, counts


def test_scans_of_the_robots_are_spread_over_the_period(box):
    first = {}
    for _ in range(30):
        step = box.step()
        for index, _ranges in step.scans:
            first.setdefault(index, step.time_ns)
    assert first == {0: 100_000_000, 1: 130_000_000, 2: 170_000_000}, first


def test_odometry_follows_the_robot(box):
    drive(box, {"R1": (0.5, 0.5)}, 3.0)
    r = box.robot("R1")
    ox, oy, oyaw = r.odometry.pose
    # exact odometry: the pose relative to the start pose (1, 1, 0)
    assert (ox, oy) == pytest.approx((r.x - 1.0, r.y - 1.0), abs=1e-3)
    assert oyaw == pytest.approx(r.yaw, abs=1e-6)


def test_schedule_and_pacer():
    s = Schedule(50.0)
    due = [s.due(k * 10_000_000) for k in range(6)]
    assert due == [True, False, True, False, True, False]
    slept = []
    now = [0.0]
    pacer = Pacer(2.0, clock=lambda: now[0], sleep=slept.append)
    pacer.wait(0.0)
    now[0] = 0.1
    pacer.wait(1.0)                 # 1 s of sim at 2x wants 0.5 s of wall time
    assert slept == [pytest.approx(0.4)], slept
    Pacer(0.0, clock=lambda: 0.0, sleep=slept.append).wait(10.0)
    assert len(slept) == 1


def test_the_pacer_changes_its_factor_from_the_instant_it_is_told():
    """The start-up pace (1x) until the team has started, then the mission's cap (4x) from
    that instant: the seconds run at 1x are not made up for by running faster."""
    slept, now = [], [0.0]
    pacer = Pacer(1.0, clock=lambda: now[0], sleep=slept.append)
    pacer.wait(0.0)
    now[0] = 0.5
    pacer.wait(1.0)                 # 1 s of sim at 1x: 0.5 s more of wall time
    assert slept == [pytest.approx(0.5)]
    now[0] = 1.0
    pacer.set_factor(4.0)
    pacer.wait(1.0)                 # counts from here
    now[0] = 1.1
    pacer.wait(3.0)                 # 2 s of sim at 4x want 0.5 s of wall time
    assert slept[1:] == [pytest.approx(0.4)]
    pacer.set_factor(0.0)
    pacer.wait(100.0)
    assert len(slept) == 2


def test_the_start_gate_opens_once_every_executor_has_started():
    gate = StartGate(["/R1/status", "/R2/status"])
    assert not gate.open
    assert gate.report("/R1/status", False) is False     # still waiting for its region
    assert gate.report("/R1/status", True) is False      # R2 has not started
    assert gate.report("/R3/status", True) is False      # not a topic the gate waits for
    assert gate.report("/R2/status", True) is True       # this one opens it
    assert gate.open
    assert gate.report("/R2/status", True) is False      # once
    assert StartGate([]).open


def test_config_is_checked():
    with pytest.raises(ValueError, match="odom_rate"):
        SimConfig(odom_rate=500.0).check()
    with pytest.raises(ValueError, match="height of the laser"):
        SimConfig(laser=LaserConfig(height=0.05)).check()
