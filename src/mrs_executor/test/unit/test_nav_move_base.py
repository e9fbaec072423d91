"""What the move_base interface rests on, ROS-free: a region's pose goal is the point the
navigator itself drives to for that region (`goals.pose_goal`), a pose goal in a region
keeps to the regions as a region goal does, make_plan's tolerance, and costmap_2d's
OccupancyGrid values."""

import math

import numpy as np
import pytest
from test_nav_navigator import make, run, three_rooms

from mrs_executor.navigation import InvalidGoalError, NoPathError
from mrs_executor.navigation import navigator as nav
from mrs_executor.navigation.costmap import Costmap, occupancy_values
from mrs_executor.navigation.goals import pose_goal
from mrs_executor.navigation.gridworld import house
from mrs_executor.navigation.navigator import Goal
from mrs_executor.navigation.planner import GridPlanner


def navigator_target(grid, regions, region, start):
    """The point the navigator plans to for a region goal, after its first step."""
    navigator = make(grid, regions)
    assert navigator.start(Goal(region=region), 0.0) is None
    step = navigator.step(0.0, np.array(start, dtype=float), 0.02)
    assert step.outcome is None, step
    return navigator.target


CASES = [  # (world, region, start): adjacent regions, and one
    # not adjacent to the start (the navigator then plans across the others)
    ("house", "Right", (1.0, 2.0, 0.0)), ("house", "Nook", (1.0, 2.0, 0.0)),
    ("house", "Left", (5.0, 1.0, 3.0)), ("house", "Left", (0.4, 0.4, 0.0)),
    ("house", "Right", (0.4, 0.4, 0.0)),  # not adjacent
    ("three_rooms", "B", (1.5, 2.6, 0.0)), ("three_rooms", "C", (1.0, 1.0, 0.0)),
]


@pytest.mark.parametrize("world, region, start", CASES)
def test_pose_goal_is_the_navigators_point(world, region, start):
    grid, regions = house() if world == "house" else three_rooms()
    want = navigator_target(grid, regions, region, start)
    costmap = Costmap(grid, 0.15, 0.6, 4.0)      # make()'s costmap, never marked
    x, y, yaw = pose_goal(costmap, regions, region, start, margin=0.4)
    assert (x, y) == want, ((x, y), want)
    assert costmap.allowed is None                # the restriction is lifted again
    if math.dist((x, y), start[:2]) > 1e-6:
        assert yaw == pytest.approx(math.atan2(y - start[1], x - start[0])), yaw
    else:
        assert yaw == start[2]


def test_pose_goal_restores_a_restriction_and_names_unknown_regions():
    grid, regions = three_rooms()
    costmap = Costmap(grid, 0.15, 0.6, 4.0)
    allowed = np.ones(costmap.shape, dtype=bool)
    allowed[:, :10] = False
    costmap.restrict(allowed)
    pose_goal(costmap, regions, "B", (1.5, 2.6, 0.0))
    assert costmap.allowed is allowed
    with pytest.raises(InvalidGoalError, match="unknown region 'D'; regions: A, B, C"):
        pose_goal(costmap, regions, "D", (1.5, 2.6, 0.0))


def test_a_pose_goal_in_a_region_keeps_to_the_regions():
    """The pose the executor sends move_base for B, from the top of A: the navigator's
    path goes round the bottom as for the region goal, not through C (and through C with
    keep_to_regions false)."""
    grid, regions = three_rooms()
    start = (1.5, 2.6, 0.0)
    target = pose_goal(Costmap(grid, 0.15, 0.6, 4.0), regions, "B", start)
    for keep, crosses in ((True, False), (False, True)):
        navigator = make(grid, regions, keep_to_regions=keep)
        seen = set()

        def where(t, pose, seen=seen):
            seen.add(regions.region_at(pose[0], pose[1]))
            return pose

        outcome, pose, _ = run(navigator, start, Goal(pose=target), each_step=where)
        assert outcome.reason == nav.SUCCEEDED, outcome
        assert math.dist(pose[:2], target[:2]) <= 0.08 and regions["B"].contains(*pose[:2])
        assert ("C" in seen) is crosses, (keep, seen)
        assert navigator.costmap.allowed is None


def test_pose_goal_of_a_region_no_robot_fits():
    grid, regions = house()
    costmap = Costmap(grid, 0.9, 0.9, 4.0)     # a robot wider than the nook
    with pytest.raises(NoPathError) as err:
        pose_goal(costmap, regions, "Nook", (1.0, 2.0, 0.0))
    assert err.value.reason in (NoPathError.GOAL_BLOCKED, NoPathError.START_BLOCKED), err.value


def test_plan_near_moves_a_goal_in_a_wall_within_the_tolerance():
    grid, _ = house()
    costmap = Costmap(grid, 0.15, 0.6, 4.0)
    planner = GridPlanner(costmap)
    wall = (2.52, 1.0)                             # in the wall between the rooms
    with pytest.raises(NoPathError) as err:
        planner.plan_near((1.0, 2.0), wall, 0.0)
    assert err.value.reason == NoPathError.GOAL_BLOCKED
    plan = planner.plan_near((1.0, 2.0), wall, 0.5)
    end = plan.points[-1]
    assert math.dist(end, wall) <= 0.5, end
    assert costmap.cost_at(*end) < 253, end
    with pytest.raises(NoPathError) as err:
        planner.plan_near((1.0, 2.0), wall, 0.05)      # no free cell that near
    assert err.value.reason == NoPathError.GOAL_BLOCKED


def test_occupancy_values_are_costmap_2ds():
    cost = np.array([[0, 1, 128, 200], [252, 253, 254, 255]], dtype=np.uint8)
    # costmap_2d: 0 -> 0, 253 -> 99, 254 -> 100, 255 -> -1, else 1 + 97 (c - 1) / 251
    want = np.array([[0, 1, 50, 77], [98, 99, 100, -1]], dtype=np.int8)
    got = occupancy_values(cost)
    assert got.dtype == np.int8 and np.array_equal(got, want), got
