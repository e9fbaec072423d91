"""The likelihood-field model of a laser range finder (Thrun, Burgard and Fox,
*Probabilistic Robotics*, 2005, Table 6.3 `likelihood_field_range_finder_model`), as amcl
evaluates it (ROS navigation, amcl 1.16, `AMCLLaser::LikelihoodFieldModel`), vectorised
over particles x beams.

The distance from every map cell to the nearest occupied cell is computed once (a
Euclidean distance transform, capped at `laser_likelihood_max_dist`; cells off the map
count as that far). A beam ending at distance z from the nearest obstacle scores
`pz = z_hit exp(-z^2 / (2 sigma_hit^2)) + z_rand / range_max`; beams at or beyond the
scan's range_max (misses) are skipped; a particle's weight is multiplied by
`1 + sum(pz^3)`, amcl's ad hoc combination of beams, which tolerates unmodelled
obstacles better than the product of the pz.

Beams used: every `step`-th with `step = (count - 1) // (laser_max_beams - 1)`, as amcl.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy import ndimage

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap

Floats = npt.NDArray[np.float64]


def select_beams(count: int, max_beams: int) -> npt.NDArray[np.int_]:
    """Indices of the beams amcl evaluates out of `count`."""
    if max_beams <= 1:
        return np.array([0])
    step = max((count - 1) // (max_beams - 1), 1)
    return np.arange(0, count, step)


class LikelihoodField:
    """The precomputed field of one map.

    Attributes: `distance` (metres to the nearest occupied cell, capped), `hit` (the
    z_hit Gaussian term per cell, float32), `hit_outside` (its value off the map).
    """

    def __init__(self, grid: OccupancyMap, z_hit: float = 0.95, z_rand: float = 0.05,
                 sigma_hit: float = 0.2, max_dist: float = 2.0) -> None:
        self.z_hit, self.z_rand, self.sigma_hit, self.max_dist = z_hit, z_rand, sigma_hit, max_dist
        self.resolution = grid.resolution
        self.origin = grid.origin
        self.shape = grid.data.shape
        occupied = np.asarray(grid.data) > 50
        if occupied.any():
            dist = ndimage.distance_transform_edt(~occupied, sampling=grid.resolution)
        else:
            dist = np.full(self.shape, max_dist)
        self.distance = np.minimum(dist, max_dist)
        denom = 2.0 * sigma_hit * sigma_hit
        self.hit = (z_hit * np.exp(-self.distance ** 2 / denom)).astype(np.float32)
        self.hit_outside = np.float32(z_hit * math.exp(-max_dist ** 2 / denom))
        # one padded flat table: index 0 is "off the map"
        self._table = np.concatenate([[self.hit_outside], self.hit.ravel()]).astype(np.float32)

    def to_grid_frame(self, poses: Floats) -> tuple[Floats, Floats, Floats]:
        """Poses (N x 3, map frame) in the grid's frame (origin at cell (0, 0)'s corner)."""
        ox, oy, yaw = self.origin
        x, y = poses[:, 0] - ox, poses[:, 1] - oy
        if not yaw:
            return x, y, poses[:, 2]
        c, s = math.cos(-yaw), math.sin(-yaw)
        return c * x - s * y, s * x + c * y, poses[:, 2] - yaw

    def weights(self, particles: Floats, ranges: npt.ArrayLike, angles: npt.ArrayLike,
                laser_pose: Sequence[float], range_max: float) -> Floats:
        """The factor `1 + sum(pz^3)` for every particle (N x 3, map frame).

        `ranges`, `angles`: the beams to use [m, rad in the laser frame]; beams with
        range >= range_max or not finite are skipped. `laser_pose`: (x, y, yaw) of the
        laser in the robot frame.
        """
        ranges = np.asarray(ranges, dtype=float)
        angles = np.asarray(angles, dtype=float)
        keep = np.isfinite(ranges) & (ranges < range_max)
        if not keep.any():
            return np.ones(len(particles))
        r, a = ranges[keep], angles[keep] + laser_pose[2]
        x, y, yaw = self.to_grid_frame(particles)
        c, s = np.cos(yaw), np.sin(yaw)
        lx = x + c * laser_pose[0] - s * laser_pose[1]
        ly = y + s * laser_pose[0] + c * laser_pose[1]
        rc, rs = r * np.cos(a), r * np.sin(a)
        hx = lx[:, None] + c[:, None] * rc[None, :] - s[:, None] * rs[None, :]
        hy = ly[:, None] + s[:, None] * rc[None, :] + c[:, None] * rs[None, :]
        inv = 1.0 / self.resolution
        col = np.floor(hx * inv).astype(np.int64)
        row = np.floor(hy * inv).astype(np.int64)
        rows, cols = self.shape
        inside = (row >= 0) & (row < rows) & (col >= 0) & (col < cols)
        flat = np.where(inside, row * cols + col + 1, 0)
        pz = self._table[flat] + np.float32(self.z_rand / range_max)
        return 1.0 + (pz * pz * pz).sum(axis=1, dtype=np.float64)
