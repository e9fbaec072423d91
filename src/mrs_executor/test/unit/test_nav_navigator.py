"""The navigation state machine on a kinematic robot in the synthetic house: region and
pose goals, the typed failures, preemption and replanning."""

import math

import numpy as np
import pytest

from mrs_executor.navigation import navigator as nav
from mrs_executor.navigation.costmap import Costmap
from mrs_executor.navigation.goals import boundary_distance, region_goal
from mrs_executor.navigation.gridworld import draw_box, house, integrate
from mrs_executor.navigation.navigator import Goal, Navigator, NavigatorConfig
from mrs_executor.navigation.pose2d import wrap

DT = 0.1


def make(grid=None, regions=None, **config):
    if grid is None:
        grid, regions = house()
    costmaps = [Costmap(grid, 0.15, 0.6, 4.0) for _ in range(2)]
    return Navigator(costmaps[0], costmaps[1], regions, NavigatorConfig(**config))


def run(navigator, pose, goal, seconds=120.0, std=0.02, each_step=None):
    """Drive until the goal ends; returns (outcome, final pose, steps)."""
    t = 0.0
    assert navigator.start(goal, t) is None
    pose = np.array(pose, dtype=float)
    steps = []
    while t < seconds:
        if each_step:
            pose = each_step(t, pose)
        step = navigator.step(t, pose, std)
        steps.append(step)
        if step.outcome is not None:
            return step.outcome, pose, steps
        pose = integrate(pose, step.v, step.w, DT)
        t += DT
    raise AssertionError(f"no outcome after {seconds} s at {pose}")


@pytest.mark.parametrize("region, start", [
    ("Right", (1.0, 2.0, 0.0)), ("Nook", (1.0, 2.0, 0.0)), ("Left", (5.0, 1.0, 3.0))])
def test_region_goal_succeeds_inside_the_region(region, start):
    navigator = make()
    outcome, pose, steps = run(navigator, start, Goal(region=region))
    assert outcome.reason == nav.SUCCEEDED, outcome
    polygon = navigator.regions[region].polygon
    assert navigator.regions[region].contains(*pose[:2]), pose
    # 0.25 m inside, or half the depth of a region too small for that (the nook: 0.33 m)
    assert boundary_distance([pose[:2]], polygon)[0] >= 0.16, pose
    assert steps[-1].v == 0.0 and steps[-1].w == 0.0
    assert all(abs(s.v) <= 0.22 + 1e-9 for s in steps)
    feedback = [s.distance_remaining for s in steps if s.outcome is None and s.v > 0]
    assert feedback[0] > feedback[-1], feedback[:3]


def test_region_goal_point_is_deep_and_near():
    navigator = make()
    region = navigator.regions["Right"]
    x, y = region_goal(navigator.costmap, region, (1.0, 2.0), margin=0.4)
    depth = min(navigator.costmap.clearance_at(x, y), boundary_distance([(x, y)], region.polygon)[0])
    assert depth >= 0.4 - 1e-9, (x, y, depth)
    assert 2.9 < x < 3.1 and abs(y - 2.0) < 0.3, (x, y)  # just past the door


def test_pose_goal_reaches_position_and_heading():
    navigator = make()
    goal = (4.8, 3.4, -math.pi / 2)
    outcome, pose, _ = run(navigator, (1.0, 2.0, 0.0), Goal(pose=goal))
    assert outcome.reason == nav.SUCCEEDED, outcome
    assert math.dist(pose[:2], goal[:2]) <= 0.08 and abs(wrap(pose[2] - goal[2])) <= 0.15, pose


@pytest.mark.parametrize("goal, fragment", [
    (Goal(region="Kitchen"), "unknown region 'Kitchen'; regions: Left, Right, Nook"),
    (Goal(pose=(9.0, 1.0, 0.0)), "pose (9.00, 1.00) is outside the map"),
    (Goal(pose=(2.52, 1.0, 0.0)), "pose (2.52, 1.00) is in a wall"),
    (Goal(), "a goal needs a region name or a pose"),
])
def test_invalid_goals(goal, fragment):
    outcome = make().start(goal, 0.0)
    assert outcome.reason == nav.INVALID_GOAL and outcome.message == fragment, outcome


def test_unreachable_region_is_no_path():
    grid, regions = house()
    draw_box(grid.data, 0.05, 0.8, 0.0, 0.85, 1.05)  # close the nook's opening
    outcome, _, _ = run(make(grid, regions), (1.0, 2.0, 0.0), Goal(region="Nook"))
    assert outcome.reason == nav.NO_PATH, outcome
    assert "not connected" in outcome.message, outcome.message


DOOR = np.array([[2.52, y] for y in np.arange(1.6, 2.45, 0.05)])


def test_blocked_door_waits_then_gives_up():
    navigator = make(blocked_timeout=5.0)

    def block(t, pose):
        navigator.observe(DOOR)  # the laser keeps seeing something in the door
        return pose

    outcome, pose, steps = run(navigator, (1.0, 2.0, 0.0), Goal(region="Right"), each_step=block)
    assert outcome.reason == nav.BLOCKED, outcome
    assert outcome.message.startswith("path blocked for 5."), outcome.message
    assert all(s.v == 0.0 and s.w == 0.0 for s in steps), "must not drive while blocked"


def test_blocked_door_clears_and_the_robot_goes_on():
    navigator = make(blocked_timeout=10.0)

    def block_for_a_while(t, pose):
        navigator.observe(DOOR if t < 3.0 else np.zeros((0, 2)))
        return pose

    outcome, pose, steps = run(navigator, (1.0, 2.0, 0.0), Goal(region="Right"),
                               each_step=block_for_a_while)
    assert outcome.reason == nav.SUCCEEDED, outcome
    assert all(s.v == 0.0 for s in steps[:25]), "waited while the door was blocked"


def test_obstacle_on_the_path_forces_a_replan_around_it():
    navigator = make(planner_frequency=0.0)  # no periodic replanning: only the obstacle
    box = np.array([[x, y] for x in np.arange(3.6, 3.8, 0.05) for y in np.arange(1.2, 1.6, 0.05)])

    def obstacle(t, pose):
        navigator.observe(box if t >= 2.0 else np.zeros((0, 2)))
        # never closer than a TurtleBot3 burger's radius (0.105 m) plus 1.5 cm
        assert all(math.dist(pose[:2], p) > 0.12 for p in box), pose
        return pose

    outcome, _, steps = run(navigator, (2.0, 1.4, 0.0), Goal(pose=(4.5, 1.4, 0.0)),
                            each_step=obstacle)
    assert outcome.reason == nav.SUCCEEDED, outcome
    plans = [k * DT for k, s in enumerate(steps) if s.new_plan]
    assert plans[0] == 0.0 and len(plans) >= 2 and plans[1] >= 2.0, plans


def test_localization_lost():
    navigator = make(localization_timeout=2.0)
    outcome, _, steps = run(navigator, (1.0, 2.0, 0.0), Goal(region="Right"), std=0.8)
    assert outcome.reason == nav.LOCALIZATION_LOST, outcome
    assert outcome.message == "position std 0.80 m for 2.0 s", outcome.message
    assert all(s.v == 0.0 for s in steps)
    navigator = make(localization_timeout=1.0)
    navigator.start(Goal(region="Right"), 0.0)
    assert navigator.step(0.5, None, 0.0).outcome is None
    outcome = navigator.step(1.0, None, 0.0).outcome
    assert outcome.reason == nav.LOCALIZATION_LOST and outcome.message.startswith("no pose")


def test_cancel_stops_the_robot():
    navigator = make()
    navigator.start(Goal(region="Right"), 0.0)
    pose = np.array([1.0, 2.0, 0.0])
    for k in range(20):
        step = navigator.step(k * DT, pose, 0.02)
        pose = integrate(pose, step.v, step.w, DT)
    assert step.v > 0.1, step
    outcome = navigator.cancel()
    assert outcome.reason == nav.PREEMPTED, outcome
    after = navigator.step(2.0, pose, 0.02)
    assert (after.v, after.w, after.outcome) == (0.0, 0.0, None), after


def test_knocked_off_the_path_replans():
    navigator = make()
    moved = []

    def kidnap(t, pose):
        if not moved and t >= 4.0:
            moved.append(t)
            return np.array([1.0, 3.4, pose[2]])  # pushed 1 m sideways
        return pose

    outcome, _, steps = run(navigator, (1.0, 2.0, 0.0), Goal(region="Right"), each_step=kidnap)
    assert outcome.reason == nav.SUCCEEDED, outcome
    replans_after = [s for s in steps[41:45] if s.new_plan]
    assert replans_after, "the push must trigger a replan at once"


def three_rooms():
    """A 6 m x 4 m room: A (left) and B (right) joined at the bottom, under a wall at x = 3
    from y = 1 to y = 3, and C, the top strip, open to both: from the top of A the short
    way to B crosses C."""
    from mrs_synthesis.maps.occupancy import OccupancyMap
    from mrs_synthesis.maps.regions import Region, RegionMap
    res = 0.05
    data = np.zeros((int(round(4.0 / res)), int(round(6.0 / res))), dtype=np.int8)
    for box in [(0, 0, 6, 0.05), (0, 3.95, 6, 4), (0, 0, 0.05, 4), (5.95, 0, 6, 4),
                (2.95, 1.0, 3.05, 3.0)]:
        draw_box(data, res, *box)
    regions = RegionMap([Region("A", [(0, 0), (3, 0), (3, 3), (0, 3)]),
                         Region("B", [(3, 0), (6, 0), (6, 3), (3, 3)]),
                         Region("C", [(0, 3), (6, 3), (6, 4), (0, 4)])], map_path=None)
    return OccupancyMap(data, res, (0.0, 0.0, 0.0)), regions


def test_a_region_goal_keeps_to_the_start_and_goal_regions():
    """The synthesized controllers assume a move between adjacent regions crosses no
    third one: the path from A to B goes round the bottom, not through C."""
    grid, regions = three_rooms()
    for keep, crosses in ((True, False), (False, True)):
        navigator = make(grid, regions, keep_to_regions=keep)
        seen = set()

        def where(t, pose, seen=seen):
            seen.add(regions.region_at(pose[0], pose[1]))
            return pose

        outcome, pose, _ = run(navigator, (1.5, 2.6, 0.0), Goal(region="B"), each_step=where)
        assert outcome.reason == nav.SUCCEEDED and regions["B"].contains(*pose[:2]), outcome
        assert ("C" in seen) is crosses, (keep, seen)
        assert navigator.costmap.allowed is None        # lifted at the end of the goal


def test_a_goal_not_adjacent_to_the_start_is_planned_across_other_regions():
    """From the nook the right room is reached only through the left one (not adjacent):
    the navigator, unlike a synthesized controller, may be asked for it."""
    grid, regions = house()
    navigator = make(grid, regions)
    seen = set()
    outcome, pose, _ = run(navigator, (0.4, 0.4, 0.0), Goal(region="Right"),
                           each_step=lambda t, p: seen.add(regions.region_at(*p[:2])) or p)
    assert outcome.reason == nav.SUCCEEDED, outcome
    assert "Left" in seen and navigator.costmap.allowed is None, seen
