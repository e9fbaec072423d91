"""Pure pursuit on a kinematic robot: it reaches the goal, stays near the path and keeps
within its speed and acceleration limits."""

import math

import numpy as np
import pytest

from mrs_executor.navigation.follower import FollowerConfig, PurePursuit
from mrs_executor.navigation.gridworld import integrate
from mrs_executor.navigation.pose2d import wrap

DT = 0.05  # control period [s]


def drive(follower, pose, steps=2000):
    """Run the follower on an exact unicycle; returns poses and commands."""
    poses, commands = [np.array(pose, dtype=float)], []
    for _ in range(steps):
        v, w = follower.command(poses[-1], DT)
        commands.append((v, w))
        if follower.done:
            break
        poses.append(integrate(poses[-1], v, w, DT))
    return np.array(poses), np.array(commands)


def distance_to_polyline(p, points):
    best = math.inf
    for a, b in zip(points, points[1:]):
        d = b - a
        t = np.clip(np.dot(p - a, d) / max(np.dot(d, d), 1e-12), 0, 1)
        best = min(best, float(np.linalg.norm(a + t * d - p)))
    return best


L_PATH = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.5]])


def test_follows_an_l_shaped_path_to_its_goal():
    config = FollowerConfig()
    follower = PurePursuit(config)
    follower.set_path(L_PATH)
    poses, commands = drive(follower, (0.0, 0.0, 0.0))
    assert follower.done, poses[-1]
    assert np.linalg.norm(poses[-1][:2] - L_PATH[-1]) <= config.xy_goal_tolerance, poses[-1]
    deviation = max(distance_to_polyline(p[:2], L_PATH) for p in poses)
    assert deviation < 0.12, deviation  # the corner is cut by less than the lookahead
    # Travel time near the ideal: 3.5 m at 0.22 m/s is 15.9 s.
    assert len(commands) * DT < 22.0, len(commands) * DT


def test_commands_stay_within_limits():
    config = FollowerConfig(max_vel_x=0.3, max_vel_theta=1.5, acc_lim_x=0.8, acc_lim_theta=2.0)
    follower = PurePursuit(config)
    follower.set_path(L_PATH)
    _, commands = drive(follower, (0.0, 0.0, 0.0))
    v, w = commands[:-1, 0], commands[:-1, 1]
    assert np.abs(v).max() <= 0.3 + 1e-12 and np.abs(w).max() <= 1.5 + 1e-12
    assert np.abs(np.diff(v)).max() <= 0.8 * DT + 1e-12, np.abs(np.diff(v)).max()
    assert np.abs(np.diff(w)).max() <= 2.0 * DT + 1e-12, np.abs(np.diff(w)).max()
    assert (v >= 0).all(), v.min()


def test_turns_in_place_towards_a_path_behind_it():
    follower = PurePursuit(FollowerConfig())
    follower.set_path(np.array([[0.0, 0.0], [-2.0, 0.0]]))
    poses, commands = drive(follower, (0.0, 0.0, 0.0))
    first = commands[:10]
    assert (first[:, 0] == 0).all() and (first[:, 1] != 0).all(), first
    assert follower.done and abs(poses[-1][0] + 2.0) < 0.1, poses[-1]


@pytest.mark.parametrize("goal_yaw", [math.pi / 2, -2.5])
def test_pose_goal_ends_facing_its_heading(goal_yaw):
    config = FollowerConfig()
    follower = PurePursuit(config)
    follower.set_path(np.array([[0.0, 0.0], [1.0, 0.5]]), goal_yaw=goal_yaw)
    poses, _ = drive(follower, (0.0, 0.0, 0.0))
    assert follower.done
    assert abs(wrap(poses[-1][2] - goal_yaw)) <= config.yaw_goal_tolerance, poses[-1]


def test_reports_cross_track_and_remaining_distance():
    follower = PurePursuit(FollowerConfig())
    follower.set_path(L_PATH)
    follower.command((1.0, 0.3, 0.0), DT)
    assert follower.cross_track == pytest.approx(0.3), follower.cross_track
    assert follower.remaining == pytest.approx(2.5), follower.remaining
