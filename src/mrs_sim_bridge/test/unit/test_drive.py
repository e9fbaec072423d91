"""Differential-drive limits: speed clamp, acceleration ramp, command timeout."""

import math

import pytest

from mrs_sim_bridge.drive import DiffDrive, DriveLimits, world_velocity

LIMITS = DriveLimits(max_linear=0.5, max_angular=2.0, max_linear_accel=1.0,
                     max_angular_accel=4.0, cmd_timeout=0.5)


def run(drive, t0, t1, dt=0.01):
    out = None
    t = t0
    while t < t1 - 1e-12:
        out = drive.update(t, dt)
        t += dt
    return out


def test_speed_is_clamped_and_ramped():
    d = DiffDrive(LIMITS)
    d.command(2.0, -5.0, 0.0)
    assert (d.cmd_v, d.cmd_w) == (0.5, -2.0)
    v, w = d.update(0.0, 0.01)
    assert v == pytest.approx(0.01) and w == pytest.approx(-0.04), (v, w)
    v, w = run(d, 0.01, 0.45)
    assert v == pytest.approx(0.45) and w == pytest.approx(-1.8), (v, w)
    d.command(2.0, -5.0, 0.45)
    v, w = run(d, 0.45, 0.9)
    assert (v, w) == (0.5, -2.0)


def test_a_stale_command_stops_the_robot():
    d = DiffDrive(LIMITS)
    d.command(0.5, 0.0, 0.0)
    run(d, 0.0, 0.5)
    assert d.v == pytest.approx(0.5)
    assert d.target(0.5) == (0.5, 0.0)
    assert d.target(0.51) == (0.0, 0.0)
    v, _ = run(d, 0.5, 1.02)                 # decelerates at 1 m/s^2 once stale
    assert v == pytest.approx(0.0, abs=1e-9), v


def test_no_command_means_standing_still():
    d = DiffDrive(LIMITS)
    assert d.update(0.0, 0.01) == (0.0, 0.0)


def test_non_finite_commands_count_as_zero():
    d = DiffDrive(LIMITS)
    d.command(float("nan"), float("inf"), 0.0)
    assert (d.cmd_v, d.cmd_w) == (0.0, 0.0)


def test_limits_are_checked():
    with pytest.raises(ValueError, match="max_linear_accel"):
        DriveLimits(max_linear_accel=0).check()


def test_world_velocity():
    vx, vy, wz = world_velocity(1.0, 0.3, math.pi / 2)
    assert (round(vx, 12), round(vy, 12), wz) == (0.0, 1.0, 0.3)
