"""Monte Carlo localization: the motion and laser models against their formulas, the
resampler, and the whole filter converging and tracking on a synthetic house, the
filter's tests run on the Python filter and on the C++ one of localizer_cpp alike."""

import math

import numpy as np
import pytest

from mrs_executor.navigation.gridworld import Laser, NoisyOdometry, drive_route, house
from mrs_executor.navigation.likelihood_field import LikelihoodField, select_beams
from mrs_executor.navigation.mcl import MclConfig, MonteCarloLocalizer, Scan, cluster
from mrs_executor.navigation.mcl_cpp import CppLocalizer
from mrs_executor.navigation.motion_model import decompose, sample_odometry
from mrs_executor.navigation.pose2d import compose
from mrs_executor.navigation.resampling import kld_count, kld_limit, low_variance

# Parameters for the synthetic world's noise (amcl's defaults assume far worse odometry).
TUNED = dict(odom_alpha1=0.05, odom_alpha2=0.05, odom_alpha3=0.05, odom_alpha4=0.05,
             laser_max_beams=60, laser_sigma_hit=0.1, update_min_d=0.1, update_min_a=0.2)


# -- motion model -------------------------------------------------------------------------
def test_noise_free_motion_is_exact():
    particles = np.array([[1.0, 2.0, 0.5], [0.0, 0.0, -1.0]])
    old, new = (0.0, 0.0, 0.0), (1.0, 1.0, math.pi / 2)
    sample_odometry(particles, old, new, (0, 0, 0, 0), np.random.default_rng(0))
    # Each particle moves by the same motion in its own frame: sqrt(2) at +45 degrees.
    for start, got in zip([(1.0, 2.0, 0.5), (0.0, 0.0, -1.0)], particles):
        want = compose(start, (1.0, 1.0, math.pi / 2))
        assert got == pytest.approx(want, abs=1e-12), (got, want)


def test_translation_noise_has_amcls_spread():
    rng = np.random.default_rng(1)
    particles = np.zeros((20000, 3))
    sample_odometry(particles, (0, 0, 0), (1.0, 0, 0), (0.0, 0.0, 0.1, 0.0), rng)
    assert particles[:, 0].std() == pytest.approx(math.sqrt(0.1), rel=0.03)
    assert np.abs(particles[:, 1]).max() == 0.0 and np.abs(particles[:, 2]).max() == 0.0


def test_driving_backwards_is_not_two_half_turns():
    rot1, trans, rot2 = decompose((0, 0, 0), (-0.5, 0, 0))
    assert (abs(rot1), trans, abs(rot2)) == pytest.approx((math.pi, 0.5, math.pi)), (rot1, rot2)
    particles = np.zeros((5000, 3))
    sample_odometry(particles, (0, 0, 0), (-0.5, 0, 0), (0.2, 0.0, 0.0, 0.0),
                    np.random.default_rng(2))
    # the rotation noise uses min(|rot|, |rot - pi|) = 0: no heading spread at all
    assert particles[:, 0] == pytest.approx(-0.5) and np.abs(particles[:, 1]).max() < 1e-12


# -- laser model --------------------------------------------------------------------------
def test_select_beams_is_amcls():
    assert select_beams(360, 30).tolist() == list(range(0, 360, 12))
    assert len(select_beams(360, 60)) == 60 and select_beams(10, 60).tolist() == list(range(10))


def test_likelihood_of_one_beam_is_the_formula():
    grid, _ = house()
    field = LikelihoodField(grid, z_hit=0.9, z_rand=0.1, sigma_hit=0.2, max_dist=2.0)
    # From (1.0, 2.0) facing -x the left wall's cells begin at x = 0.05 (cell centre 0.025).
    particles = np.array([[1.0, 2.0, math.pi], [1.0, 2.0 + 0.5, math.pi]])
    hit = 1.0 - 0.025 - 0.0
    w = field.weights(particles, [hit, 9.0], [0.0, 0.5], (0.0, 0.0, 0.0), range_max=3.5)
    pz = 0.9 * 1.0 + 0.1 / 3.5  # ends in the wall's cell centre column: z = 0
    assert w[0] == pytest.approx(1.0 + pz ** 3, rel=1e-6), w
    assert w[1] == pytest.approx(w[0], rel=1e-6)  # the same wall 0.5 m higher
    z = float(field.distance[40, 12])  # a beam 0.6 m short ends in column 12 (x = 0.625)
    assert z == pytest.approx(0.6), z
    w_short = field.weights(particles[:1], [hit - 0.6], [0.0], (0.0, 0.0, 0.0), 3.5)
    pz_short = 0.9 * math.exp(-z * z / 0.08) + 0.1 / 3.5
    assert w_short[0] == pytest.approx(1.0 + pz_short ** 3, rel=1e-5), (w_short, z)


def test_true_pose_scores_best():
    grid, _ = house()
    field = LikelihoodField(grid, sigma_hit=0.1)
    laser = Laser(n_beams=60, sigma=0.0)
    truth = (1.5, 2.5, 0.3)
    ranges = laser.scan(grid, truth, np.random.default_rng(0))
    offsets = [(0, 0, 0), (0.1, 0, 0), (0, -0.1, 0), (0, 0, 0.1), (0.3, 0.3, 0)]
    poses = np.array([np.add(truth, o) for o in offsets])
    w = field.weights(poses, ranges, laser.angles, (0.0, 0.0, 0.0), laser.range_max)
    assert int(np.argmax(w)) == 0 and (w[1:] < w[0]).all(), w


# -- resampling ---------------------------------------------------------------------------
def test_low_variance_copies_in_proportion():
    idx = low_variance(np.array([0.5, 0.25, 0.125, 0.125]), 8, np.random.default_rng(3))
    assert np.bincount(idx, minlength=4).tolist() == [4, 2, 1, 1]


def test_kld_limit_is_amcls_formula():
    # (k - 1) / (2 err) * (1 - 2/(9(k-1)) + sqrt(2/(9(k-1))) z)^3, ceil, clipped
    assert kld_limit(10, 100, 5000, 0.01, 0.99) == 651
    assert kld_limit(50, 100, 5000, 0.01, 0.99) == 2936
    assert kld_limit(2, 100, 5000, 0.01, 0.99) == 100       # clipped to min_particles
    assert kld_limit(500, 100, 5000, 0.01, 0.99) == 5000    # clipped to max_particles


def test_kld_count_follows_the_spread():
    rng = np.random.default_rng(4)
    tight = np.array([[1.2, 1.2, 0.05]]) + rng.normal(0, 0.01, (3000, 3))
    wide = rng.uniform([0, 0, -math.pi], [20, 20, math.pi], (3000, 3))
    w = np.full(3000, 1 / 3000)
    assert kld_count(tight, w, rng, 100, 3000, 0.01, 0.99) == 101
    assert kld_count(wide, w, rng, 100, 3000, 0.01, 0.99) == 3000


def test_cluster_separates_two_groups():
    a = np.array([[1.0, 1.0, 0.0]]) + np.zeros((10, 3))
    b = np.array([[4.0, 1.0, 0.0]]) + np.zeros((5, 3))
    labels, count = cluster(np.vstack([a, b]))
    assert count == 2 and len(set(labels[:10])) == 1 and labels[0] != labels[-1], labels


# -- the filter: the Python one and the C++ one of localizer_cpp (test_mcl_cpp.py) ---------
@pytest.fixture(params=["python", "cpp"])
def localizer(request):
    """`make(grid, config, seed)`: a MonteCarloLocalizer, or the C++ filter (CppLocalizer,
    the same interface) with its own generator seeded alike."""
    def make(grid, config, seed):
        if request.param == "python":
            return MonteCarloLocalizer(grid, config, np.random.default_rng(seed))
        return CppLocalizer(grid, config, seed=seed)
    return make


def scan_at(grid, pose, rng):
    laser = Laser()
    return Scan(laser.scan(grid, pose, rng), laser.angle_min, laser.angle_increment,
                laser.range_min, laser.range_max)


def test_updates_only_after_enough_motion(localizer):
    grid, _ = house()
    mcl = localizer(grid, MclConfig(initial_pose_x=1.0, initial_pose_y=2.0), 5)
    rng = np.random.default_rng(6)
    assert mcl.update((0.0, 0.0, 0.0), scan_at(grid, (1.0, 2.0, 0.0), rng))  # first scan
    assert not mcl.update((0.15, 0.0, 0.0), scan_at(grid, (1.15, 2.0, 0.0), rng))
    assert not mcl.update((0.15, 0.0, 0.5), scan_at(grid, (1.15, 2.0, 0.5), rng))
    assert mcl.update((0.21, 0.0, 0.0), scan_at(grid, (1.21, 2.0, 0.0), rng))  # 0.2 m
    assert mcl.update((0.21, 0.0, 0.6), scan_at(grid, (1.21, 2.0, 0.6), rng))  # pi/6
    assert mcl.updates == 3, mcl.updates


def test_converges_from_a_wrong_initial_guess(localizer):
    grid, _ = house()
    start = (1.2, 2.2, 0.4)
    config = MclConfig(initial_pose_x=1.55, initial_pose_y=1.9, initial_pose_a=0.65, **TUNED)
    mcl = localizer(grid, config, 7)
    assert math.dist(mcl.estimate.pose[:2], start[:2]) > 0.4
    assert mcl.estimate.particles == 5000
    rng = np.random.default_rng(8)
    errors, _ = drive_route(grid, start, [(2.0, 3.2)], mcl, rng, laser=Laser(n_beams=120))
    assert errors[0] > 0.2, errors[:5]
    assert errors[-10:].max() < 0.05, errors[-10:]
    assert np.trace(mcl.estimate.covariance[:2, :2]) < 0.01, mcl.estimate.covariance
    assert mcl.estimate.particles < 1000, mcl.estimate.particles  # KLD shrank the set


def test_tracks_a_noisy_route(localizer):
    grid, _ = house()
    rng = np.random.default_rng(9)
    start = (1.0, 2.0, 0.0)
    config = MclConfig(initial_pose_x=1.2, initial_pose_y=1.8, initial_pose_a=0.15, **TUNED)
    mcl = localizer(grid, config, 10)
    odometry = NoisyOdometry((0.0, 0.0, 0.0), rng, trans_sigma=0.05, rot_sigma=0.05,
                             drift=0.02)
    route = [(5.0, 1.0), (5.0, 3.4), (1.5, 3.3), (0.4, 0.4)]  # both rooms and the nook
    errors, poses = drive_route(grid, start, route, mcl, rng, laser=Laser(n_beams=120),
                                odometry=odometry)
    assert math.dist(poses[-1][:2], route[-1]) < 0.1, poses[-1]
    # Odometry alone drifts far off over this route; the filter does not.
    settled = errors[20:]  # 2 s to converge from the wrong guess
    assert settled.mean() < 0.05 and settled.max() < 0.15, (settled.mean(), settled.max())


def test_global_localization_finds_the_robot(localizer):
    grid, _ = house()
    mcl = localizer(grid, MclConfig(**TUNED), 11)
    mcl.reset_uniform()
    spread = np.trace(mcl.estimate.covariance[:2, :2])
    assert spread > 1.0, mcl.estimate.covariance  # the whole house
    cells = np.floor((mcl.particles[:, :2] - grid.origin[:2]) / grid.resolution).astype(int)
    assert (grid.data[cells[:, 1], cells[:, 0]] == 0).all()   # on free cells only
    rng = np.random.default_rng(12)
    errors, _ = drive_route(grid, (4.5, 1.2, 2.0), [(4.8, 3.3), (2.0, 3.0)], mcl, rng,
                            laser=Laser(n_beams=120))
    assert errors[-20:].max() < 0.1, errors[-20:]


@pytest.mark.parametrize("recovery, recovers", [
    ({}, False), ({"recovery_alpha_slow": 0.001, "recovery_alpha_fast": 0.1}, True)])
def test_kidnapped_robot_needs_amcls_random_particles(recovery, recovers, localizer):
    grid, _ = house()
    rng = np.random.default_rng(3)
    config = MclConfig(initial_pose_x=1.0, initial_pose_y=2.0, initial_cov_xx=0.01,
                       initial_cov_yy=0.01, **TUNED, **recovery)
    mcl = localizer(grid, config, 4)
    odometry = NoisyOdometry((0.0, 0.0, 0.0), rng)
    before, _ = drive_route(grid, (1.0, 2.0, 0.0), [(2.0, 3.0)], mcl, rng,
                            laser=Laser(n_beams=120), odometry=odometry)
    assert before[-1] < 0.05, before[-1]
    # carried into the right room: the odometry does not see it
    after, _ = drive_route(grid, (4.8, 1.0, 1.5), [(5.0, 3.3), (3.2, 3.3), (3.2, 0.6), (5.0, 1.0)],
                           mcl, rng, laser=Laser(n_beams=120), odometry=odometry)
    assert after[0] > 3.0, after[0]
    final = after[-20:].max()
    assert (final < 0.1) if recovers else (final > 1.0), final


# -- bad initial poses (issue 14) -----------------------------------------------------------
NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize("mean, cov, problem", [
    ((NAN, 1.0, 0.0), np.eye(3) * 0.01, "the pose (nan, 1, 0) is not finite"),
    ((1.0, 1.0, INF), np.eye(3) * 0.01, "the pose (1, 1, inf) is not finite"),
    ((1.0, 1.0, 0.0), np.diag([0.01, NAN, 0.01]), "the covariance is not finite"),
    ((1.0, 1.0, 0.0), np.diag([0.01, -0.5, 0.01]), "the covariance is not positive semi-definite"),
    ((1.0, 1.0, 0.0), [[0.01, 0.5, 0], [0, 0.01, 0], [0, 0, 0.01]], "the covariance is not symmetric"),
    ((1.0, 1.0), np.eye(3), "a pose is (x, y, yaw) with a 3 x 3 covariance"),
])
def test_a_bad_initial_pose_is_refused_and_the_belief_kept(mean, cov, problem, localizer):
    grid, _ = house()
    mcl = localizer(grid, MclConfig(initial_pose_x=2.0, initial_pose_y=2.0, max_particles=300,
                                    **TUNED), 3)
    before = mcl.particles.copy(), mcl.estimate.pose
    with pytest.raises(ValueError) as info:
        mcl.reset_gaussian(mean, cov)
    assert str(info.value).startswith(problem), str(info.value)
    assert np.array_equal(mcl.particles, before[0]) and mcl.estimate.pose == before[1]
    mcl.reset_gaussian((3.0, 2.0, 0.0), np.zeros((3, 3)))         # a known pose is fine
    assert mcl.estimate.pose == pytest.approx((3.0, 2.0, 0.0))
