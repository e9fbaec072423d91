"""A 2-D laser scanner: beam geometry and ranges with Gaussian noise.

The scanner sits at the robot's centre, `height` above the floor, and sweeps `beams`
beams evenly from `angle_min`, counter-clockwise (REP 103), `angle_increment` apart. Each
ray runs from the centre to `range_max`; the first wall or robot it meets gives the range
(never the robot itself): the walls and the other robots, vertical cylinders, are met by
`raycast.ScanCaster`; `rays` gives the same beams for PyBullet's ray test.
Ranges as REP 117 and the LaserScan message say: a miss is +inf (> range_max), a return
nearer than range_min is -inf, a hit is true range + N(0, noise^2), kept within
[range_min, range_max].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

Floats = npt.NDArray[np.float64]


@dataclass(frozen=True)
class LaserConfig:
    beams: int = 360
    range_min: float = 0.12          # [m]
    range_max: float = 8.0           # [m]
    noise: float = 0.01              # [m] standard deviation
    height: float = 0.2              # [m] above the floor (base_link -> base_scan z)
    angle_min: float = -math.pi      # [rad]
    fov: float = 2 * math.pi         # [rad] field of view; beams cover [min, min + fov)

    def check(self) -> LaserConfig:
        """Raise ValueError naming the first setting that is out of range."""
        if not (isinstance(self.beams, int) and 1 <= self.beams <= 16384):
            raise ValueError(f"beams must be an integer in 1..16384, got {self.beams!r}")
        if not 0 <= self.range_min < self.range_max:
            raise ValueError("range_min and range_max must satisfy 0 <= range_min < range_max, got "
                             f"{self.range_min}, {self.range_max}")
        if not (math.isfinite(self.noise) and self.noise >= 0):
            raise ValueError(f"noise must be >= 0, got {self.noise}")
        if not 0 < self.fov <= 2 * math.pi:
            raise ValueError(f"fov must be in (0, 2 pi], got {self.fov}")
        return self

    @property
    def angle_increment(self) -> float:
        return self.fov / self.beams

    @property
    def angle_max(self) -> float:
        return self.angle_min + (self.beams - 1) * self.angle_increment


class Laser:
    """Ray geometry and range conversion for one scanner configuration (shared by robots)."""

    def __init__(self, config: LaserConfig, rng: np.random.Generator) -> None:
        self.config = config.check()
        self.rng = rng
        self.angles = config.angle_min + config.angle_increment * np.arange(config.beams)
        self._origins = np.empty((config.beams, 3))
        self._ends = np.empty((config.beams, 3))

    def rays(self, x: float, y: float, yaw: float) -> tuple[Floats, Floats]:
        """(origins, ends): N x 3 arrays of the rays of a scan from pose (x, y, yaw). The
        arrays are reused by the next call."""
        c = self.config
        a = self.angles + yaw
        o, e = self._origins, self._ends
        o[:, 0], o[:, 1], o[:, 2] = x, y, c.height
        e[:, 0] = x + c.range_max * np.cos(a)
        e[:, 1] = y + c.range_max * np.sin(a)
        e[:, 2] = c.height
        return o, e

    def measure(self, true: npt.NDArray[np.float64]) -> npt.NDArray[np.float32]:
        """float32 ranges [m] from the true distances [m] along the beams (`range_max`
        where a beam meets nothing): with the noise, +inf beyond range, -inf too near."""
        c = self.config
        true = np.asarray(true, dtype=np.float64)
        out = true.astype(np.float32)
        hit = true < c.range_max
        if c.noise > 0:
            noisy = true + c.noise * self.rng.standard_normal(len(true))
            out = np.clip(noisy, c.range_min, c.range_max).astype(np.float32)
        out[~hit] = np.inf
        out[hit & (true < c.range_min)] = -np.inf
        return out

