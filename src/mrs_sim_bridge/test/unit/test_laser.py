"""Laser: beam geometry and the LaserScan conventions for misses and near returns."""

import math

import numpy as np
import pytest

from mrs_sim_bridge.laser import Laser, LaserConfig


def test_geometry_of_a_full_circle():
    c = LaserConfig(beams=360)
    assert c.angle_increment == pytest.approx(math.pi / 180)
    assert c.angle_max == pytest.approx(math.pi - math.pi / 180)
    laser = Laser(c, np.random.default_rng(0))
    origins, ends = laser.rays(1.0, 2.0, math.pi / 2)
    assert origins.shape == (360, 3) and (origins[:, 2] == c.height).all()
    front = ends[180]                         # angle 0 of the scanner = robot heading (north)
    assert front == pytest.approx([1.0, 2.0 + c.range_max, c.height])
    back = ends[0]                            # angle -pi
    assert back == pytest.approx([1.0, 2.0 - c.range_max, c.height])


def test_misses_are_plus_inf_and_near_returns_minus_inf():
    c = LaserConfig(beams=4, range_min=0.1, range_max=10.0, noise=0.0)
    laser = Laser(c, np.random.default_rng(0))
    got = laser.measure(np.array([1.0, 0.5, 0.005, 0.999]) * c.range_max)
    assert got.dtype == np.float32
    assert got[0] == np.inf and got[2] == -np.inf, got
    assert got[1] == pytest.approx(5.0) and got[3] == pytest.approx(9.99)


def test_noise_is_gaussian_and_kept_within_the_range():
    c = LaserConfig(beams=10000, range_min=0.1, range_max=10.0, noise=0.05)
    laser = Laser(c, np.random.default_rng(1))
    fractions = np.full(10000, 0.4)
    fractions[:10] = 0.9999
    got = laser.measure(fractions * c.range_max)
    assert got[10:].mean() == pytest.approx(4.0, abs=0.002)
    assert got[10:].std() == pytest.approx(0.05, rel=0.05)
    assert got.max() <= 10.0


def test_config_is_checked():
    with pytest.raises(ValueError, match="range_min"):
        LaserConfig(range_min=5.0, range_max=2.0).check()
    with pytest.raises(ValueError, match="beams"):
        LaserConfig(beams=0).check()
