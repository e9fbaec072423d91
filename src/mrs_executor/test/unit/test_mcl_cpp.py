"""The C++ particle filter of `localizer_cpp` (cpp/mcl, loaded as libmrs_mcl.so) beside the
Python one (mrs_executor.navigation.mcl): the same parameters and defaults, the same
likelihood field and weights, clusters, estimate and KLD bound to rounding, the same
refusals of bad initial poses; and the whole C++ filter passing the Python filter's own
tests on the synthetic house (converging, tracking, global localization, the kidnapped
robot). The library is loaded through `mrs_executor.navigation.mcl_cpp`; catkin_make
builds it, and without it these tests fail, they do not skip."""

import ctypes
import dataclasses
import math

import numpy as np
import pytest
from test_nav_mcl import TUNED

from mrs_executor.navigation.gridworld import Laser, NoisyOdometry, drive_route, house
from mrs_executor.navigation.likelihood_field import LikelihoodField
from mrs_executor.navigation.mcl import (
    AMCL_UNIMPLEMENTED,
    MclConfig,
    Scan,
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


# -- the whole filter: the Python filter's tests (test_nav_mcl) on the C++ one ---------------
def scan_at(grid, pose, rng):
    laser = Laser()
    return Scan(laser.scan(grid, pose, rng), laser.angle_min, laser.angle_increment,
                laser.range_min, laser.range_max)


def test_a_bad_config_is_refused_with_the_python_filters_words():
    grid, _ = house()
    with pytest.raises(ValueError, match=r"^need 1 <= min_particles <= max_particles, got 500 and 200$"):
        CppLocalizer(grid, MclConfig(min_particles=500, max_particles=200))
    with pytest.raises(ValueError, match="^laser_sigma_hit must be positive, got 0$"):
        CppLocalizer(grid, MclConfig(laser_sigma_hit=0.0))


def test_updates_only_after_enough_motion():
    grid, _ = house()
    mcl = CppLocalizer(grid, MclConfig(initial_pose_x=1.0, initial_pose_y=2.0), seed=5)
    rng = np.random.default_rng(6)
    assert mcl.update((0.0, 0.0, 0.0), scan_at(grid, (1.0, 2.0, 0.0), rng))
    assert not mcl.update((0.15, 0.0, 0.0), scan_at(grid, (1.15, 2.0, 0.0), rng))
    assert not mcl.update((0.15, 0.0, 0.5), scan_at(grid, (1.15, 2.0, 0.5), rng))
    assert mcl.update((0.21, 0.0, 0.0), scan_at(grid, (1.21, 2.0, 0.0), rng))
    assert mcl.update((0.21, 0.0, 0.6), scan_at(grid, (1.21, 2.0, 0.6), rng))
    assert mcl.updates == 3


def test_converges_from_a_wrong_initial_guess():
    grid, _ = house()
    start = (1.2, 2.2, 0.4)
    config = MclConfig(initial_pose_x=1.55, initial_pose_y=1.9, initial_pose_a=0.65, **TUNED)
    mcl = CppLocalizer(grid, config, seed=7)
    assert math.dist(mcl.estimate.pose[:2], start[:2]) > 0.4
    assert mcl.estimate.particles == 5000
    rng = np.random.default_rng(8)
    errors, _ = drive_route(grid, start, [(2.0, 3.2)], mcl, rng, laser=Laser(n_beams=120))
    assert errors[0] > 0.2, errors[:5]
    assert errors[-10:].max() < 0.05, errors[-10:]
    assert np.trace(mcl.estimate.covariance[:2, :2]) < 0.01, mcl.estimate.covariance
    assert mcl.estimate.particles < 1000, mcl.estimate.particles


def test_tracks_a_noisy_route():
    grid, _ = house()
    rng = np.random.default_rng(9)
    config = MclConfig(initial_pose_x=1.2, initial_pose_y=1.8, initial_pose_a=0.15, **TUNED)
    mcl = CppLocalizer(grid, config, seed=10)
    odometry = NoisyOdometry((0.0, 0.0, 0.0), rng, trans_sigma=0.05, rot_sigma=0.05, drift=0.02)
    route = [(5.0, 1.0), (5.0, 3.4), (1.5, 3.3), (0.4, 0.4)]
    errors, poses = drive_route(grid, (1.0, 2.0, 0.0), route, mcl, rng, laser=Laser(n_beams=120),
                                odometry=odometry)
    assert math.dist(poses[-1][:2], route[-1]) < 0.1, poses[-1]
    settled = errors[20:]
    assert settled.mean() < 0.05 and settled.max() < 0.15, (settled.mean(), settled.max())


def test_global_localization_finds_the_robot():
    grid, _ = house()
    mcl = CppLocalizer(grid, MclConfig(**TUNED), seed=11)
    mcl.reset_uniform()
    assert np.trace(mcl.estimate.covariance[:2, :2]) > 1.0, mcl.estimate.covariance
    particles = mcl.particles
    cells = np.floor((particles[:, :2] - grid.origin[:2]) / grid.resolution).astype(int)
    assert (grid.data[cells[:, 1], cells[:, 0]] == 0).all()   # on free cells only
    rng = np.random.default_rng(12)
    errors, _ = drive_route(grid, (4.5, 1.2, 2.0), [(4.8, 3.3), (2.0, 3.0)], mcl, rng,
                            laser=Laser(n_beams=120))
    assert errors[-20:].max() < 0.1, errors[-20:]


@pytest.mark.parametrize("recovery, recovers", [
    ({}, False), ({"recovery_alpha_slow": 0.001, "recovery_alpha_fast": 0.1}, True)])
def test_kidnapped_robot_needs_amcls_random_particles(recovery, recovers):
    grid, _ = house()
    rng = np.random.default_rng(3)
    config = MclConfig(initial_pose_x=1.0, initial_pose_y=2.0, initial_cov_xx=0.01,
                       initial_cov_yy=0.01, **TUNED, **recovery)
    mcl = CppLocalizer(grid, config, seed=4)
    odometry = NoisyOdometry((0.0, 0.0, 0.0), rng)
    before, _ = drive_route(grid, (1.0, 2.0, 0.0), [(2.0, 3.0)], mcl, rng,
                            laser=Laser(n_beams=120), odometry=odometry)
    assert before[-1] < 0.05, before[-1]
    after, _ = drive_route(grid, (4.8, 1.0, 1.5), [(5.0, 3.3), (3.2, 3.3), (3.2, 0.6), (5.0, 1.0)],
                           mcl, rng, laser=Laser(n_beams=120), odometry=odometry)
    assert after[0] > 3.0, after[0]
    final = after[-20:].max()
    assert (final < 0.1) if recovers else (final > 1.0), final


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
