"""The odometry motion model of a differential-drive robot, sampled for many particles
at once (Thrun, Burgard and Fox, *Probabilistic Robotics*, 2005, Table 5.6
`sample_motion_model_odometry`), with amcl's details (ROS navigation, amcl 1.16,
`AMCLOdom::UpdateAction`, `ODOM_MODEL_DIFF`):

- the motion between two odometry poses is decomposed into a rotation `rot1` towards the
  direction of travel, a translation `trans` and a rotation `rot2`; `rot1` is 0 below
  1 cm of travel;
- the rotations' noise uses the smaller of the angle and its difference to pi, so driving
  backwards is not read as two half turns;
- standard deviations: rot1 ~ sqrt(a1 rot1^2 + a2 trans^2), trans ~ sqrt(a3 trans^2 +
  a4 rot1^2 + a4 rot2^2), rot2 ~ sqrt(a1 rot2^2 + a2 trans^2), with amcl's odom_alpha1..4
  (a1 rotation from rotation, a2 rotation from translation, a3 translation from
  translation, a4 translation from rotation).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import overload

import numpy as np
import numpy.typing as npt

Floats = npt.NDArray[np.float64]


@overload
def angle_diff(a: float, b: float) -> np.float64: ...
@overload
def angle_diff(a: Floats, b: float | Floats) -> Floats: ...
def angle_diff(a: float | Floats, b: float | Floats) -> np.float64 | Floats:
    """a - b wrapped to [-pi, pi) (arrays or floats)."""
    return (np.asarray(a) - b + math.pi) % (2.0 * math.pi) - math.pi


def decompose(old: Sequence[float], new: Sequence[float]) -> tuple[float, float, float]:
    """(rot1, trans, rot2) of the odometry motion from pose `old` to pose `new`."""
    dx, dy = new[0] - old[0], new[1] - old[1]
    trans = math.hypot(dx, dy)
    rot1 = 0.0 if trans < 0.01 else float(angle_diff(math.atan2(dy, dx), old[2]))
    rot2 = float(angle_diff(angle_diff(new[2], old[2]), rot1))
    return rot1, trans, rot2


def sample_odometry(particles: Floats, old: Sequence[float], new: Sequence[float],
                    alphas: Sequence[float], rng: np.random.Generator) -> None:
    """Move every particle (N x 3 array of x, y, yaw; modified in place) by the odometry
    motion from `old` to `new` (odometry-frame poses) with noise drawn from `rng`.
    `alphas` = (odom_alpha1, odom_alpha2, odom_alpha3, odom_alpha4)."""
    a1, a2, a3, a4 = alphas
    rot1, trans, rot2 = decompose(old, new)
    rot1_noise = min(abs(rot1), abs(float(angle_diff(rot1, math.pi))))
    rot2_noise = min(abs(rot2), abs(float(angle_diff(rot2, math.pi))))
    n = len(particles)
    sd_rot1 = math.sqrt(a1 * rot1_noise ** 2 + a2 * trans ** 2)
    sd_trans = math.sqrt(a3 * trans ** 2 + a4 * rot1_noise ** 2 + a4 * rot2_noise ** 2)
    sd_rot2 = math.sqrt(a1 * rot2_noise ** 2 + a2 * trans ** 2)
    rot1_hat = rot1 - rng.normal(0.0, 1.0, n) * sd_rot1
    trans_hat = trans - rng.normal(0.0, 1.0, n) * sd_trans
    rot2_hat = rot2 - rng.normal(0.0, 1.0, n) * sd_rot2
    heading = particles[:, 2] + rot1_hat
    particles[:, 0] += trans_hat * np.cos(heading)
    particles[:, 1] += trans_hat * np.sin(heading)
    particles[:, 2] = angle_diff(heading + rot2_hat, 0.0)
