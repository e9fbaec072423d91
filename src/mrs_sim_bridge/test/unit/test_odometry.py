"""Odometry: exact without errors, drifting with systematic errors, random errors that grow
with the square root of the distance whatever the step size."""

import math

import numpy as np
import pytest

from mrs_sim_bridge.odometry import Odometry, OdometryNoise, make_rng, wrap


def drive(odom, start, v, w, seconds, dt):
    """Integrate the exact unicycle motion from `start` and feed it to `odom`."""
    x, y, yaw = start
    for _ in range(int(round(seconds / dt))):
        if abs(w) > 1e-12:
            x += v / w * (math.sin(yaw + w * dt) - math.sin(yaw))
            y -= v / w * (math.cos(yaw + w * dt) - math.cos(yaw))
        else:
            x += v * dt * math.cos(yaw)
            y += v * dt * math.sin(yaw)
        yaw = wrap(yaw + w * dt)
        odom.update(x, y, yaw, dt)
    return x, y, yaw


def test_exact_odometry_is_the_true_motion_in_the_odom_frame():
    start = (2.0, 1.0, math.pi / 2)
    odom = Odometry(start, OdometryNoise.exact(), make_rng(0, 0))
    drive(odom, start, 0.5, 0.0, 4.0, 0.01)      # 2 m north in the map = 2 m ahead
    x, y, yaw = odom.pose
    assert (round(x, 9), round(y, 9), round(yaw, 9)) == (2.0, 0.0, 0.0), odom.pose
    assert odom.travelled == pytest.approx(2.0)
    drive(odom, (2.0, 3.0, math.pi / 2), 0.0, 1.0, math.pi / 2, 0.001)  # turn left 90 deg
    assert odom.pose[2] == pytest.approx(math.pi / 2, abs=1e-3), odom.pose
    assert odom.twist[0] == 0.0 and odom.twist[1] == pytest.approx(1.0)


def test_systematic_errors_scale_and_bend_the_path():
    noise = OdometryNoise(scale_error=0.02, rot_scale_error=0.0, yaw_drift=0.01, sigma_trans=0,
                          sigma_rot=0, sigma_rot_per_m=0)
    odom = Odometry((0, 0, 0), noise, make_rng(0, 0))
    drive(odom, (0, 0, 0), 0.5, 0.0, 20.0, 0.02)  # 10 m straight
    assert odom.pose[2] == pytest.approx(0.1, abs=1e-9)          # 0.01 rad/m * 10 m
    assert math.hypot(*odom.pose[:2]) == pytest.approx(10.2, rel=1e-3)
    assert odom.pose[1] > 0.4                                    # bent to the left


def test_sideways_motion_is_not_seen_by_the_encoders():
    odom = Odometry((0, 0, 0), OdometryNoise.exact(), make_rng(0, 0))
    odom.update(0.0, 0.3, 0.0, 0.1)                # pushed sideways along a wall
    assert odom.pose == (0.0, 0.0, 0.0), odom.pose


def final_errors(dt, runs=300):
    noise = OdometryNoise(0, 0, 0, sigma_trans=0.05, sigma_rot=0, sigma_rot_per_m=0.02)
    errs = []
    for k in range(runs):
        odom = Odometry((0, 0, 0), noise, make_rng(7, k))
        drive(odom, (0, 0, 0), 1.0, 0.0, 4.0, dt)
        errs.append((odom.pose[0] - 4.0, odom.pose[2]))
    return np.array(errs)


def test_random_error_grows_with_sqrt_distance_independent_of_step():
    fine, coarse = final_errors(0.01), final_errors(0.1)
    # expected std after 4 m: translation 0.05 * 2 = 0.1 m (plus a little from heading),
    # heading 0.02 * 2 = 0.04 rad
    for errs in (fine, coarse):
        assert errs[:, 0].std() == pytest.approx(0.1, rel=0.15), errs[:, 0].std()
        assert errs[:, 1].std() == pytest.approx(0.04, rel=0.15), errs[:, 1].std()


def test_noise_parameters_are_checked():
    with pytest.raises(ValueError, match="sigma_rot"):
        OdometryNoise(sigma_rot=-1).check()
    with pytest.raises(ValueError, match="yaw_drift"):
        OdometryNoise(yaw_drift=float("nan")).check()


def test_the_default_noise_needs_a_localizer():
    """A 20 m square loop with the default errors ends decimetres away from where the
    odometry believes it is (seeded, so the number is fixed)."""
    odom = Odometry((0, 0, 0), OdometryNoise(), make_rng(0, 0))
    pose = (0.0, 0.0, 0.0)
    for _ in range(4):
        pose = drive(odom, pose, 0.5, 0.0, 10.0, 0.02)
        pose = drive(odom, pose, 0.0, 0.5, math.pi, 0.02)
    true_x, true_y = pose[0], pose[1]
    # odom frame == map frame here (start at the origin)
    error = math.hypot(odom.pose[0] - true_x, odom.pose[1] - true_y)
    assert 0.2 < error < 3.0, error
