"""The C++ particle filter of `localizer_cpp` (cpp/mcl, loaded as libmrs_mcl.so) beside the
Python one (mrs_executor.navigation.mcl): the same parameters and defaults, the same
likelihood field and weights, clusters, estimate and KLD bound to rounding, the same
refusals of bad initial poses and of bad configs; the spread of a Gaussian reset. The
Python filter's own tests on the synthetic house (converging, tracking, global
localization, the kidnapped robot) run on the C++ filter too, in test_nav_mcl.py. The
library is loaded through `mrs_executor.navigation.mcl_cpp`; catkin_make builds it, and
without it these tests fail, they do not skip."""

import ctypes
import dataclasses
import math

import numpy as np
import pytest
from test_nav_mcl import TUNED

from mrs_executor.navigation.gridworld import house
from mrs_executor.navigation.likelihood_field import LikelihoodField
from mrs_executor.navigation.mcl import (
    AMCL_UNIMPLEMENTED,
    MclConfig,
    cluster,
    pose_problem,
    weighted_covariance,
    weighted_pose,
)
from mrs_executor.navigation.mcl_cpp import CppLocalizer, doubles, grid_args, library
from mrs_executor.navigation.resampling import kld_limit
from mrs_synthesis.maps.occupancy import OccupancyMap

LIB = library()     # FileNotFoundError without catkin_make: these tests fail, never skip
arr = doubles


# -- the same parameters -------------------------------------------------------------------
def test_the_parameters_and_defaults_are_the_python_filters():
    kinds = {0: int, 1: float, 2: bool}
    got = {}
    i = 0
    while True:
        kind, value = ctypes.c_int(), ctypes.c_double()
        name = LIB.mrs_mcl_param(i, ctypes.byref(kind), ctypes.byref(value))
        if name is None:
            break
        got[name.decode()] = (kinds[kind.value], value.value)
        i += 1
    want = {f.name: (type(f.default), float(f.default)) for f in dataclasses.fields(MclConfig)}
    assert got.keys() == want.keys()
    for name, (kind, default) in want.items():
        assert got[name][0] is kind, name
        assert got[name][1] == pytest.approx(default, rel=1e-15), name


def test_amcls_unimplemented_parameters_are_the_python_nodes():
    names = []
    while (name := LIB.mrs_mcl_unimplemented(len(names))) is not None:
        names.append(name.decode())
    assert sorted(names) == sorted(AMCL_UNIMPLEMENTED)


# -- the same arithmetic -------------------------------------------------------------------
def field_both(grid, particles, ranges, angles, laser, range_max, **model):
    py = LikelihoodField(grid, **model)
    args, keep = grid_args(grid)
    p, p_p = arr(particles)
    r, r_p = arr(ranges)
    a, a_p = arr(angles)
    la, la_p = arr(laser)
    distance, distance_p = arr(np.zeros(grid.width * grid.height))
    factors, factors_p = arr(np.zeros(len(particles)))
    LIB.mrs_mcl_field(*args, ctypes.c_double(model["z_hit"]), ctypes.c_double(model["z_rand"]),
                      ctypes.c_double(model["sigma_hit"]), ctypes.c_double(model["max_dist"]),
                      len(particles), p_p, len(ranges), r_p, a_p, la_p,
                      ctypes.c_double(range_max), distance_p, factors_p)
    want = py.weights(particles, ranges, angles, laser, range_max)
    return py, distance.reshape(grid.height, grid.width), factors, want


@pytest.mark.parametrize("origin", [None, (-1.3, 0.7, 0.4)])
def test_the_likelihood_field_and_the_weights_are_the_python_ones(origin):
    grid, _ = house()
    if origin is not None:
        grid = OccupancyMap(grid.data, grid.resolution, origin)
    rng = np.random.default_rng(20)
    particles = np.column_stack([rng.uniform(-1, 7, 400), rng.uniform(-1, 5, 400),
                                 rng.uniform(-math.pi, math.pi, 400)])
    ranges = rng.uniform(0.1, 4.0, 90)
    ranges[[3, 17]] = np.nan, np.inf          # skipped, as beams at or past range_max
    ranges[40] = 3.5
    angles = np.linspace(-math.pi, math.pi, 90, endpoint=False)
    model = dict(z_hit=0.9, z_rand=0.1, sigma_hit=0.15, max_dist=1.0)
    py, distance, factors, want = field_both(grid, particles, ranges, angles, (0.1, -0.05, 0.2),
                                             3.5, **model)
    np.testing.assert_allclose(distance, py.distance, rtol=0, atol=1e-9)
    assert py.distance.max() == pytest.approx(1.0) and py.distance.min() == 0.0
    np.testing.assert_allclose(factors, want, rtol=1e-6)
    assert factors.std() > 0.5    # the particles really score differently


def test_the_clusters_and_the_estimate_are_the_python_ones():
    rng = np.random.default_rng(21)
    groups = [((1.0, 1.0, 0.1), 0.05, 300), ((4.0, 2.0, -2.9), 0.2, 200),
              ((4.3, 2.2, 3.0), 0.1, 100), ((2.0, 4.0, 1.0), 0.6, 400)]
    particles = np.vstack([np.asarray(mean) + rng.normal(0, sd, (n, 3)) for mean, sd, n in groups])
    particles[:, 2] = (particles[:, 2] + math.pi) % (2 * math.pi) - math.pi
    weights = rng.random(len(particles))
    weights /= weights.sum()
    p, p_p = arr(particles)
    w, w_p = arr(weights)
    labels = np.zeros(len(particles), dtype=np.int32)
    pose, pose_p = arr(np.zeros(3))
    cov, cov_p = arr(np.zeros(9))
    count = LIB.mrs_mcl_estimate(len(particles), p_p, w_p,
                                 labels.ctypes.data_as(ctypes.POINTER(ctypes.c_int)), pose_p, cov_p)
    want_labels, want_count = cluster(particles)
    assert count == want_count and count > 3
    assert labels.tolist() == want_labels.tolist()
    mass = np.bincount(want_labels, weights=weights)
    best = want_labels == int(np.argmax(mass))
    assert pose == pytest.approx(weighted_pose(particles[best], weights[best]), abs=1e-12)
    np.testing.assert_allclose(cov.reshape(3, 3), weighted_covariance(particles, weights),
                               atol=1e-12)


def test_the_kld_bound_is_the_python_one():
    for k in range(0, 700, 7):
        assert LIB.mrs_mcl_kld_limit(k, 100, 5000, ctypes.c_double(0.01),
                                     ctypes.c_double(0.99)) == kld_limit(k, 100, 5000, 0.01, 0.99), k


NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize("mean, cov", [
    ((NAN, 1.0, 0.0), np.eye(3) * 0.01), ((1.0, 1.0, INF), np.eye(3) * 0.01),
    ((-NAN, 3.0, -INF), np.eye(3) * 0.01),         # printf writes "-nan": Python "nan"
    ((1.0, 1.0, 0.0), np.diag([0.01, NAN, 0.01])), ((1.0, 1.0, 0.0), np.diag([0.01, -0.5, 0.01])),
    ((1.0, 1.0, 0.0), [[0.01, 0.5, 0], [0, 0.01, 0], [0, 0, 0.01]]),
    ((1.0, 1.0, 0.0), [[0.01, 0.02, 0], [0.02, 0.01, 0], [0, 0, 0.01]]),  # indefinite
    ((1.0, 1.0, 0.0), [[0.04, 0.01, 0], [0.01, 0.02, 0], [0, 0, 0.01]]),  # fine
    ((1.0, 1.0, 0.0), np.zeros((3, 3)))])
def test_a_pose_is_refused_for_the_python_filters_reason(mean, cov):
    m, m_p = arr(mean)
    c, c_p = arr(np.asarray(cov, dtype=float).reshape(9))
    out = ctypes.create_string_buffer(256)
    LIB.mrs_mcl_pose_problem(m_p, c_p, out, 256)
    assert out.value.decode() == pose_problem(mean, cov)


# -- the whole filter (the Python filter's own tests run on both: test_nav_mcl.py) ----------
@pytest.mark.parametrize("bad", [dict(min_particles=500, max_particles=200),
                                 dict(laser_sigma_hit=0.0), dict(kld_err=-1e-07),
                                 dict(laser_likelihood_max_dist=-2.5), dict(laser_max_beams=1)])
def test_a_bad_config_is_refused_with_the_python_filters_words(bad):
    grid, _ = house()
    with pytest.raises(ValueError) as python:
        MclConfig(**bad).check()
    with pytest.raises(ValueError) as cpp:
        CppLocalizer(grid, MclConfig(**bad))
    assert str(cpp.value) == str(python.value)


@pytest.mark.parametrize("v", [0.0, -0.0, 1.0, 0.1, 2.5, -3.75, 1e-4, 1e-5, 1.5e-05, 123456.0,
                               1234567.5, 1e15, 1e16, 1.2345e16, 1 / 3, 2 / 3, 5e-324, 1.7976931348623157e308,
                               0.30000000000000004, 100.0, 1e22, float("inf"), -float("inf"),
                               float("nan")])
def test_numbers_are_written_as_python_writes_them(v):
    out = ctypes.create_string_buffer(64)
    LIB.mrs_mcl_python_repr(ctypes.c_double(v), out, 64)
    assert out.value.decode() == repr(v)


def test_the_gaussian_reset_has_the_given_covariance_and_a_bad_one_changes_nothing():
    grid, _ = house()
    mcl = CppLocalizer(grid, MclConfig(max_particles=20000, **TUNED), seed=13)
    cov = np.array([[0.04, 0.015, 0.0], [0.015, 0.02, 0.0], [0.0, 0.0, 0.01]])
    mcl.reset_gaussian((2.0, 2.0, 3.1), cov)
    p = mcl.particles
    assert p[:, :2].mean(axis=0) == pytest.approx((2.0, 2.0), abs=0.005)
    np.testing.assert_allclose(np.cov(p[:, :2].T), cov[:2, :2], atol=0.002)
    assert (np.abs(p[:, 2]) <= math.pi).all() and (p[:, 2] < 0).any()  # wrapped about pi
    before = mcl.particles
    with pytest.raises(ValueError, match="^the covariance is not symmetric$"):
        mcl.reset_gaussian((1.0, 1.0, 0.0), [[0.01, 0.5, 0], [0, 0.01, 0], [0, 0, 0.01]])
    assert np.array_equal(mcl.particles, before)
