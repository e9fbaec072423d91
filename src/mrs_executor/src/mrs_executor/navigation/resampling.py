"""Resampling of a particle set: low-variance (systematic) resampling (Thrun, Burgard and
Fox, *Probabilistic Robotics*, 2005, Table 4.4) with the sample count chosen by KLD
sampling (Fox, "Adapting the Sample Size in Particle Filters Through KLD-Sampling",
IJRR 22(12), 2003), as amcl bounds it (`pf_resample_limit`, histogram bins of 0.5 m x
0.5 m x 10 degrees).

KLD sampling draws until the count exceeds the bound for the number k of histogram bins
the draws occupy. Vectorised: a candidate stream of max_particles draws in random order
gives k after each prefix, hence the first prefix length n above its bound; the new set
is then a low-variance sample of exactly n particles.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

Floats = npt.NDArray[np.float64]
Index = npt.NDArray[np.int64]

BIN_SIZE = (0.5, 0.5, math.radians(10.0))  # amcl's kd-tree cell [m, m, rad]


def effective_sample_size(weights: npt.ArrayLike) -> float:
    """1 / sum(w^2) of normalised weights."""
    return 1.0 / float(np.sum(np.square(weights)))


def low_variance(weights: Floats, n: int, rng: np.random.Generator) -> Index:
    """Indices of n particles drawn by systematic resampling of normalised `weights`."""
    positions = (rng.random() + np.arange(n)) / n
    cumulative = np.cumsum(weights)
    cumulative[-1] = 1.0
    return np.searchsorted(cumulative, positions, side="right").clip(0, len(weights) - 1)


def kld_limit(k: npt.ArrayLike, min_particles: int, max_particles: int, err: float,
              z: float) -> Index:
    """amcl's KLD bound on the sample count for k occupied bins (array or int). For one
    bin amcl returns max_particles; here the bound is min_particles, Fox's bound for a
    set that has converged into one bin (amcl's choice keeps 5000 particles there)."""
    k = np.asarray(k, dtype=float)
    km1 = np.maximum(k - 1.0, 1e-12)
    b = 2.0 / (9.0 * km1)
    x = 1.0 - b + np.sqrt(b) * z
    n = np.ceil(km1 / (2.0 * err) * x ** 3)
    n = np.where(k <= 1, min_particles, n)
    return np.clip(n, min_particles, max_particles).astype(np.int64)


def bin_keys(particles: Floats, bin_size: Sequence[float] = BIN_SIZE) -> Index:
    """One int64 key per particle naming its histogram bin."""
    k = np.floor(particles / np.asarray(bin_size)).astype(np.int64)
    k -= k.min(axis=0)
    span = k.max(axis=0) + 1
    return (k[:, 0] * span[1] + k[:, 1]) * span[2] + k[:, 2]


def kld_count(particles: Floats, weights: Floats, rng: np.random.Generator, min_particles: int,
              max_particles: int, err: float, z: float) -> int:
    """The KLD sample count for resampling `particles` with normalised `weights`."""
    stream = low_variance(weights, max_particles, rng)
    rng.shuffle(stream)
    keys = bin_keys(particles[stream])
    _, first = np.unique(keys, return_index=True)
    new_bin = np.zeros(max_particles, dtype=np.int64)
    new_bin[first] = 1
    occupied = np.cumsum(new_bin)  # bins occupied by the first 1, 2, ... draws
    count = np.arange(1, max_particles + 1)
    above = np.flatnonzero(count > kld_limit(occupied, min_particles, max_particles, err, z))
    return int(count[above[0]]) if len(above) else max_particles


def resample(particles: Floats, weights: Floats, rng: np.random.Generator, min_particles: int,
             max_particles: int, err: float, z: float) -> Floats:
    """A new particle set (copies of `particles` rows) of KLD-chosen size, by low-variance
    sampling; its weights are uniform."""
    n = kld_count(particles, weights, rng, min_particles, max_particles, err, z)
    return particles[low_variance(weights, n, rng)].copy()
