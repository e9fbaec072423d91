"""Monte Carlo localization (Dellaert, Fox, Burgard and Thrun, "Monte Carlo Localization
for Mobile Robots", ICRA 1999; adaptive as in Fox, IJRR 2003), arranged as amcl arranges
it (ROS navigation, amcl 1.16, `AmclNode::laserReceived`):

1. the filter updates only after `update_min_d` [m] or `update_min_a` [rad] of odometry
   motion since its last update (and on the first scan, and after a reset);
2. predict: every particle moves by the odometry motion (`motion_model`);
3. weight: the likelihood field scores the scan (`likelihood_field`);
4. resample every `resample_interval` updates, and with `selective_resampling` only when
   the effective sample size is below half the set (`resampling`: low-variance, KLD
   count between `min_particles` and `max_particles`), with amcl's random-pose recovery
   when `recovery_alpha_slow`/`_fast` are set;
5. estimate: the particles are clustered by 0.5 m x 0.5 m x 10 degree bins; the pose is
   the weighted mean of the heaviest cluster, the covariance that of the whole set
   (amcl's `pf_cluster_stats`).

Parameter names and defaults are amcl's, except `selective_resampling` (amcl: false) and
`resample_interval` (amcl: 2), which default here to resampling on a low effective sample
size at every update. The map -> odom transform is the estimate composed with the inverse
of the odometry pose of the scan it came from (REP 105).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from .likelihood_field import LikelihoodField, select_beams
from .motion_model import sample_odometry
from .pose2d import Pose, compose, inverse, wrap
from .resampling import BIN_SIZE, effective_sample_size, low_variance, resample

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap

Floats = npt.NDArray[np.float64]

# amcl's parameters (ROS wiki, amcl, "Parameters") that the localizer accepts but does not
# implement: each is ignored, with a warning at start-up, and this is what happens instead.
AMCL_UNIMPLEMENTED = {
    "use_map_topic": "the map always comes from the latched /map topic (or ~map), as with "
                     "use_map_topic true; the static_map service is not called",
    "first_map_only": "only the first map is used, as with first_map_only true",
    "gui_publish_rate": "particlecloud is published after every filter update, as with "
                        "amcl's default -1",
    "save_pose_rate": "the estimate is not saved to ~initial_pose_* and ~initial_cov_*",
    "laser_model_type": "always likelihood_field (amcl's default); beam and "
                        "likelihood_field_prob are not implemented",
    "laser_z_short": "a parameter of the beam model only, unused by the likelihood field",
    "laser_z_max": "a parameter of the beam model only, unused by the likelihood field",
    "laser_lambda_short": "a parameter of the beam model only, unused by the likelihood field",
    "do_beamskip": "no beam skipping (amcl's default false)",
    "beam_skip_distance": "no beam skipping",
    "beam_skip_threshold": "no beam skipping",
    "beam_skip_error_threshold": "no beam skipping",
    "odom_model_type": "always diff (amcl's default); omni and the -corrected models are "
                       "not implemented",
    "odom_alpha5": "a parameter of the omni model only",
    "force_update_after_initialpose": "the first scan after an initialpose always updates "
                                      "the filter, as with true (amcl's default false)",
    "force_update_after_set_map": "the map is never replaced (no set_map service)",
}


@dataclass(frozen=True)
class MclConfig:
    min_particles: int = 100
    max_particles: int = 5000
    kld_err: float = 0.01
    kld_z: float = 0.99
    odom_alpha1: float = 0.2
    odom_alpha2: float = 0.2
    odom_alpha3: float = 0.2
    odom_alpha4: float = 0.2
    laser_z_hit: float = 0.95
    laser_z_rand: float = 0.05
    laser_sigma_hit: float = 0.2
    laser_likelihood_max_dist: float = 2.0
    laser_max_beams: int = 30
    laser_min_range: float = -1.0     # -1: the scan's own range_min
    laser_max_range: float = -1.0     # -1: the scan's own range_max
    update_min_d: float = 0.2         # [m]
    update_min_a: float = math.pi / 6  # [rad]
    resample_interval: int = 1
    selective_resampling: bool = True
    recovery_alpha_slow: float = 0.0
    recovery_alpha_fast: float = 0.0
    initial_pose_x: float = 0.0
    initial_pose_y: float = 0.0
    initial_pose_a: float = 0.0
    initial_cov_xx: float = 0.5 * 0.5
    initial_cov_yy: float = 0.5 * 0.5
    initial_cov_aa: float = (math.pi / 12) ** 2

    def check(self) -> MclConfig:
        """Raise ValueError naming the first inconsistent parameter."""
        if not 1 <= self.min_particles <= self.max_particles:
            raise ValueError(f"need 1 <= min_particles <= max_particles, got "
                             f"{self.min_particles} and {self.max_particles}")
        for name in ("laser_sigma_hit", "laser_likelihood_max_dist", "kld_err"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        if self.laser_max_beams < 2 or self.resample_interval < 1:
            raise ValueError("laser_max_beams must be >= 2 and resample_interval >= 1")
        return self


@dataclass(frozen=True)
class Scan:
    """A laser scan: `ranges` [m], beam i at `angle_min + i * angle_increment` [rad] in the
    laser frame, the sensor's `range_min`/`range_max` [m], and `laser_pose` (x, y, yaw) of
    the laser in the robot frame."""

    ranges: npt.ArrayLike
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    laser_pose: Pose = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Estimate:
    """The filter's belief: `pose` (x, y, yaw) in the map frame, `covariance` 3 x 3 over
    (x, y, yaw), `particles` in the set, `clusters` found."""

    pose: Pose
    covariance: Floats
    particles: int
    clusters: int


class MonteCarloLocalizer:
    """The particle filter of one robot on one map (`grid`: an OccupancyMap)."""

    def __init__(self, grid: OccupancyMap, config: MclConfig = MclConfig(),
                 rng: np.random.Generator | None = None) -> None:
        self.config = config.check()
        self.grid = grid
        self.rng = rng if rng is not None else np.random.default_rng()
        c = config
        self.field = LikelihoodField(grid, c.laser_z_hit, c.laser_z_rand, c.laser_sigma_hit,
                                     c.laser_likelihood_max_dist)
        self._free_cells = np.argwhere(np.asarray(grid.data) == 0)
        self.w_slow = self.w_fast = 0.0
        self.estimate: Estimate                  # set by reset_gaussian below
        self.odom_at_update: Pose | None = None  # odometry pose of the last filter update
        self.updates = 0
        self.reset_gaussian((c.initial_pose_x, c.initial_pose_y, c.initial_pose_a),
                            np.diag([c.initial_cov_xx, c.initial_cov_yy, c.initial_cov_aa]))

    # -- initialisation -----------------------------------------------------------------
    def reset_gaussian(self, mean: Sequence[float], covariance: npt.ArrayLike) -> None:
        """max_particles drawn around `mean` (x, y, yaw) with 3 x 3 `covariance`; the next
        scan updates the filter whatever the motion (amcl's handling of /initialpose).
        A mean or covariance that `pose_problem` refuses raises ValueError and changes
        nothing: the filter keeps its belief."""
        problem = pose_problem(mean, covariance)
        if problem:
            raise ValueError(problem)
        cov = np.asarray(covariance, dtype=float)
        draws = self.rng.multivariate_normal(np.zeros(3), cov, self.config.max_particles,
                                             method="eigh")
        self.particles: Floats = np.asarray(mean, dtype=float) + draws
        self.particles[:, 2] = wrap(self.particles[:, 2])
        self._reset_weights()

    def reset_uniform(self) -> None:
        """max_particles spread uniformly over the map's free cells with random headings
        (the `global_localization` service)."""
        self.particles = self._uniform(self.config.max_particles)
        self._reset_weights()

    def _uniform(self, n: int) -> Floats:
        if len(self._free_cells) == 0:
            raise ValueError("the map has no free cell to spread particles over")
        cells = self._free_cells[self.rng.integers(len(self._free_cells), size=n)]
        offsets = self.rng.random((n, 2))
        rows, cols = cells[:, 0] + offsets[:, 0], cells[:, 1] + offsets[:, 1]
        ox, oy, oyaw = self.grid.origin
        dx, dy = cols * self.grid.resolution, rows * self.grid.resolution
        c, s = math.cos(oyaw), math.sin(oyaw)
        yaw = self.rng.uniform(-math.pi, math.pi, n)
        return np.stack([ox + c * dx - s * dy, oy + s * dx + c * dy, yaw], axis=1)

    def _reset_weights(self) -> None:
        n = len(self.particles)
        self.weights: Floats = np.full(n, 1.0 / n)
        self.force_update = True
        self.resample_count = 0
        self.estimate = self._estimate()

    # -- the filter ---------------------------------------------------------------------
    def update(self, odom_pose: Sequence[float], scan: Scan) -> bool:
        """Feed one scan with the odometry pose (x, y, yaw in the odom frame) at its time.
        Returns whether the filter updated (enough motion, or a forced update); then
        `estimate` and `odom_at_update` are new. Modifies the particle set."""
        c = self.config
        x, y, yaw = (float(v) for v in odom_pose)
        odom_pose = (x, y, yaw)
        if self.odom_at_update is not None and not self.force_update:
            dx = odom_pose[0] - self.odom_at_update[0]
            dy = odom_pose[1] - self.odom_at_update[1]
            da = abs(wrap(odom_pose[2] - self.odom_at_update[2]))
            if math.hypot(dx, dy) < c.update_min_d and da < c.update_min_a:
                return False
            alphas = (c.odom_alpha1, c.odom_alpha2, c.odom_alpha3, c.odom_alpha4)
            sample_odometry(self.particles, self.odom_at_update, odom_pose, alphas, self.rng)
        self.force_update = False
        self.odom_at_update = odom_pose
        self._weigh(scan)
        self.resample_count += 1
        if self.resample_count % c.resample_interval == 0 and (
                not c.selective_resampling
                or effective_sample_size(self.weights) < 0.5 * len(self.weights)):
            self._resample()
        self.estimate = self._estimate()
        self.updates += 1
        return True

    def _weigh(self, scan: Scan) -> None:
        c = self.config
        ranges = np.asarray(scan.ranges, dtype=float)
        beams = select_beams(len(ranges), c.laser_max_beams)
        range_max = c.laser_max_range if c.laser_max_range > 0 else scan.range_max
        range_min = c.laser_min_range if c.laser_min_range > 0 else scan.range_min
        r = ranges[beams]
        r = np.where(r < range_min, range_max, r)  # below range_min: no reading (skipped)
        angles = scan.angle_min + scan.angle_increment * beams
        factors = self.field.weights(self.particles, r, angles, scan.laser_pose, range_max)
        weights = self.weights * factors
        total = float(weights.sum())
        if total <= 0 or not math.isfinite(total):
            weights = np.ones(len(weights))
            total = float(len(weights))
        w_avg = total / len(weights)
        if self.w_slow == 0.0:
            self.w_slow = self.w_fast = w_avg
        else:
            self.w_slow += c.recovery_alpha_slow * (w_avg - self.w_slow)
            self.w_fast += c.recovery_alpha_fast * (w_avg - self.w_fast)
        self.weights = weights / total

    def _resample(self) -> None:
        c = self.config
        new = resample(self.particles, self.weights, self.rng, c.min_particles,
                       c.max_particles, c.kld_err, c.kld_z)
        if c.recovery_alpha_slow > 0 and c.recovery_alpha_fast > 0 and self.w_slow > 0:
            p_random = max(0.0, 1.0 - self.w_fast / self.w_slow)
            replace = self.rng.random(len(new)) < p_random
            if replace.any():
                new[replace] = self._uniform(int(replace.sum()))
                self.w_slow = self.w_fast = 0.0  # amcl resets them after injecting
        self.particles = new
        self.weights = np.full(len(new), 1.0 / len(new))

    def _estimate(self) -> Estimate:
        labels, count = cluster(self.particles)
        w = self.weights
        mass = np.bincount(labels, weights=w, minlength=count)
        best = labels == int(np.argmax(mass))
        pose = weighted_pose(self.particles[best], w[best])
        return Estimate(pose, weighted_covariance(self.particles, w), len(w), count)

    def map_to_odom(self) -> Pose | None:
        """The map -> odom transform (x, y, yaw) implied by the last update, or None
        before the first one."""
        if self.odom_at_update is None:
            return None
        return compose(self.estimate.pose, inverse(self.odom_at_update))

    def draw(self, n: int) -> Floats:
        """n particles drawn by weight (for publishing a particle cloud)."""
        n = min(n, len(self.particles))
        return self.particles[low_variance(self.weights, n, self.rng)]


def pose_problem(mean: npt.ArrayLike, covariance: npt.ArrayLike, tolerance: float = 1e-9) -> str:
    """Why (x, y, yaw) `mean` with 3 x 3 `covariance` cannot start a filter, or "": a value
    that is not finite, a covariance that is not symmetric or has a negative variance
    (beyond `tolerance`)."""
    m = np.asarray(mean, dtype=float)
    cov = np.asarray(covariance, dtype=float)
    if m.shape != (3,) or cov.shape != (3, 3):
        return f"a pose is (x, y, yaw) with a 3 x 3 covariance, got shapes {m.shape} and {cov.shape}"
    if not np.isfinite(m).all():
        return f"the pose ({', '.join(f'{v:g}' for v in m)}) is not finite"
    if not np.isfinite(cov).all():
        return "the covariance is not finite"
    if not np.allclose(cov, cov.T, atol=tolerance):
        return "the covariance is not symmetric"
    if np.linalg.eigvalsh(cov).min() < -tolerance:
        return "the covariance is not positive semi-definite"
    return ""


def cluster(particles: Floats) -> tuple[npt.NDArray[np.int32], int]:
    """(labels, count): particles grouped by connected occupied histogram bins (26-
    neighbourhood, no wrap of the heading, as amcl's kd-tree clustering)."""
    keys = np.floor(particles / np.asarray(BIN_SIZE)).astype(np.int64)
    keys -= keys.min(axis=0)
    occupied = np.zeros(tuple(keys.max(axis=0) + 1), dtype=bool)
    occupied[keys[:, 0], keys[:, 1], keys[:, 2]] = True
    labels, count = ndimage.label(occupied, structure=np.ones((3, 3, 3)))
    return labels[keys[:, 0], keys[:, 1], keys[:, 2]] - 1, count


def weighted_pose(particles: Floats, weights: Floats) -> Pose:
    """Weighted mean (x, y) and circular mean heading."""
    total = float(weights.sum())
    x = float(weights @ particles[:, 0]) / total
    y = float(weights @ particles[:, 1]) / total
    yaw = math.atan2(float(weights @ np.sin(particles[:, 2])),
                     float(weights @ np.cos(particles[:, 2])))
    return x, y, yaw


def weighted_covariance(particles: Floats, weights: Floats) -> Floats:
    """amcl's set covariance: x, y (co)variances and the circular heading variance
    -2 ln R (R the mean resultant length); cross terms with the heading are 0."""
    total = float(weights.sum())
    w = weights / total
    xy = particles[:, :2]
    mean = w @ xy
    d = xy - mean
    cov = np.zeros((3, 3))
    cov[:2, :2] = (d * w[:, None]).T @ d
    r = math.hypot(float(w @ np.cos(particles[:, 2])), float(w @ np.sin(particles[:, 2])))
    cov[2, 2] = -2.0 * math.log(max(r, 1e-12))
    return cov
