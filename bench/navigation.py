"""Navigation benchmark: localization error along a route, filter update time against
particles and beams, planning time against grid size.

- `route`: the simulator core of mrs_sim_bridge (PyBullet, no ROS; the bridge's default
  odometry and laser noise) runs R1 of src/mrs_mission/test/data/nav_home.scenario.yaml
  through the regions of maps/home (Gate, Outside, Postbox, Dustbin, Yard), closed loop:
  the navigator steers on the localizer's pose. The error is |localized - true| position
  at every ground-truth step (50 Hz), over three seeds; `peer` is the same run's wheel
  odometry alone. Localizer settings: those of the rostest (see README, Navigation);
  `route,amcl_defaults` repeats it with amcl's defaults.
- `particles=P,beams=B`: one filter update (motion of 0.25 m, past `update_min_d`,
  likelihood field, resampling to exactly P, clustering) on the home map, median of
  repeats; `peer` is the same update of the C++ filter of `localizer_cpp`
  (`mcl_cpp.CppLocalizer`, called through ctypes, whose few microseconds are in it).
- `grid=N`: a plan corner to corner across an N x N map of rooms and doors (0.05 m
  cells), the costmap and graph built beforehand (`plan_s`, the navigator's replanning
  case) and from a fresh planner (`first_plan_s`, the graph built in the call); `peer`
  is the pure-Python A* on the same grid, checked to find the same cost.
"""

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from common import Results  # noqa: E402

from mrs_executor.navigation.costmap import Costmap  # noqa: E402
from mrs_executor.navigation.follower import FollowerConfig  # noqa: E402
from mrs_executor.navigation.mcl import MclConfig, MonteCarloLocalizer, Scan  # noqa: E402
from mrs_executor.navigation.mcl_cpp import CppLocalizer  # noqa: E402
from mrs_executor.navigation.navigator import Goal, Navigator, NavigatorConfig  # noqa: E402
from mrs_executor.navigation.planner import GridPlanner  # noqa: E402
from mrs_executor.navigation.pose2d import compose  # noqa: E402
from mrs_synthesis.maps.occupancy import OccupancyMap  # noqa: E402

SCENARIO = ROOT / "src/mrs_mission/test/data/nav_home.scenario.yaml"
ROUTE = ("Gate", "Outside", "Postbox", "Dustbin", "Yard")
TUNED = dict(laser_max_beams=60, laser_sigma_hit=0.1, update_min_d=0.1, update_min_a=0.2,
             odom_alpha1=0.05, odom_alpha2=0.05, odom_alpha3=0.05, odom_alpha4=0.05,
             initial_cov_xx=0.01, initial_cov_yy=0.01, initial_cov_aa=0.01)


def drive_route(mcl_params, seed):
    """Localization and odometry errors [m] at every ground-truth step of the route."""
    from mrs_sim_bridge.scenario import load_scenario
    from mrs_sim_bridge.simulation import SimConfig, Simulation

    scenario = load_scenario(str(SCENARIO))
    sim = Simulation(scenario, SimConfig(seed=seed, ground_truth_rate=50.0))
    robot = sim.robots[0]
    x0, y0, yaw0 = robot.spec.pose
    mcl = MonteCarloLocalizer(scenario.occupancy, MclConfig(
        initial_pose_x=x0, initial_pose_y=y0, initial_pose_a=yaw0, **mcl_params),
        np.random.default_rng(seed))
    costmaps = [Costmap(scenario.occupancy, 0.23, 0.55, 5.0) for _ in range(2)]
    navigator = Navigator(costmaps[0], costmaps[1], scenario.regions, NavigatorConfig(),
                          FollowerConfig(max_vel_x=0.4))
    laser = sim.laser.config
    errors, odom_errors = [], []
    try:
        for region in ROUTE:
            navigator.start(Goal(region=region), sim.time)
            next_control, outcome = sim.time, None
            while outcome is None and sim.time < 600.0:
                step = sim.step()
                for _, ranges in step.scans:
                    mcl.update(robot.odometry.pose, Scan(ranges, laser.angle_min,
                               laser.angle_increment, laser.range_min, laser.range_max))
                map_to_odom = mcl.map_to_odom()  # None until the first scan
                pose = compose(map_to_odom, robot.odometry.pose) if map_to_odom else \
                    mcl.estimate.pose
                if step.ground_truth:
                    errors.append(math.hypot(pose[0] - robot.x, pose[1] - robot.y))
                    dead = compose((x0, y0, yaw0), robot.odometry.pose)
                    odom_errors.append(math.hypot(dead[0] - robot.x, dead[1] - robot.y))
                if sim.time >= next_control:
                    next_control += 0.1
                    std = math.sqrt(max(np.linalg.eigvalsh(mcl.estimate.covariance[:2, :2])))
                    s = navigator.step(sim.time, pose, std)
                    sim.command(robot.name, s.v, s.w)
                    outcome = s.outcome
            if outcome is None or not outcome.success:
                raise RuntimeError(f"route leg to {region} failed: {outcome}")
    finally:
        sim.close()
    return np.array(errors), np.array(odom_errors)


def bench_route(results, case, params, seeds=(0, 1, 2)):
    runs = [drive_route(params, seed) for seed in seeds]
    err = np.concatenate([e for e, _ in runs])
    odom = np.concatenate([o for _, o in runs])
    n = f"{len(seeds)} seeds, {len(err)} samples"
    results.add(case, "loc_error_mean_m", float(err.mean()), "m", peer="odometry",
                peer_value=float(odom.mean()), note=n)
    results.add(case, "loc_error_max_m", float(err.max()), "m", peer="odometry",
                peer_value=float(odom.max()), note=n)


def bench_update(results):
    from mrs_sim_bridge.scenario import load_scenario
    from mrs_sim_bridge.simulation import SimConfig, Simulation

    scenario = load_scenario(str(SCENARIO))
    sim = Simulation(scenario, SimConfig())
    ranges = sim.scan(sim.robots[0])
    sim.close()
    laser = sim.laser.config
    scan = Scan(ranges, laser.angle_min, laser.angle_increment, laser.range_min,
                laser.range_max)
    x0, y0, _ = scenario.robots[0].pose
    for particles in (100, 500, 1000, 2000, 5000):
        for beams in (30, 60, 180):
            config = MclConfig(min_particles=particles, max_particles=particles,
                               laser_max_beams=beams, initial_pose_x=x0, initial_pose_y=y0,
                               initial_cov_xx=0.01, initial_cov_yy=0.01,
                               selective_resampling=False)
            python = update_ms(MonteCarloLocalizer(scenario.occupancy, config,
                                                   np.random.default_rng(0)), scan)
            cpp = update_ms(CppLocalizer(scenario.occupancy, config, seed=0), scan)
            results.add(f"particles={particles},beams={beams}", "update_ms", python, "ms",
                        peer="localizer_cpp", peer_value=cpp)


def update_ms(mcl, scan, repeats=30):
    """The median time [ms] of a filter update, the odometry 0.25 m away each time."""
    mcl.update((0.0, 0.0, 0.0), scan)
    times = []
    for k in range(1, repeats + 1):
        t = time.perf_counter()
        updated = mcl.update((0.25 * (k % 2), 0.0, 0.0), scan)
        times.append(time.perf_counter() - t)
        if not updated:
            raise AssertionError("the filter did not update after 0.25 m")
    return 1000 * statistics.median(times)


def rooms(n, resolution=0.05):
    """An n x n map: a grid of rooms (about 5 m) with walls 0.1 m thick and 1 m doors."""
    data = np.zeros((n, n), dtype=np.int8)
    data[[0, -1], :] = 100
    data[:, [0, -1]] = 100
    room, door = int(5.0 / resolution), int(1.0 / resolution)
    rng = np.random.default_rng(n)
    for k in range(room, n - 2, room):
        data[k:k + 2, :] = 100
        data[:, k:k + 2] = 100
    for k in range(room, n - 2, room):
        for j in range(0, n - 2, room):
            a = j + 2 + int(rng.integers(0, max(room - door - 4, 1)))
            data[k:k + 2, a:a + door] = 0      # a door in each horizontal wall segment
            b = j + 2 + int(rng.integers(0, max(room - door - 4, 1)))
            data[b:b + door, k:k + 2] = 0      # and in each vertical one
    return OccupancyMap(data, resolution, (0.0, 0.0, 0.0))


def bench_plan(results):
    for n in (100, 250, 500, 1000):
        grid = rooms(n)
        costmap = Costmap(grid, 0.23, 0.55, 5.0)
        start = costmap.cell_to_world(8, 8)
        goal = costmap.cell_to_world(n - 9, n - 9)
        fresh = GridPlanner(costmap)
        t = time.perf_counter()
        plan = fresh.plan(start, goal)
        first = time.perf_counter() - t
        steady = []
        for _ in range(3):
            t = time.perf_counter()
            fresh.plan(start, goal)
            steady.append(time.perf_counter() - t)
        other = "astar"
        peer = GridPlanner(costmap, search=other)
        peer.plan(start, goal)  # builds its graph
        t = time.perf_counter()
        reference = peer.plan(start, goal)
        peer_s = time.perf_counter() - t
        if abs(reference.cost - plan.cost) > 1e-6 * plan.cost:
            raise RuntimeError(f"grid={n}: searches disagree ({plan.cost} vs {reference.cost})")
        note = f"{fresh.search}, path {plan.length:.1f} m, {n * n} cells"
        results.add(f"grid={n}", "plan_s", min(steady), "s", peer=other, peer_value=peer_s,
                    note=note)
        results.add(f"grid={n}", "first_plan_s", first, "s", note=note)


def main():
    results = Results("navigation")
    bench_route(results, "route", TUNED)
    bench_route(results, "route,amcl_defaults", {})
    bench_update(results)
    bench_plan(results)
    results.write()


if __name__ == "__main__":
    main()
