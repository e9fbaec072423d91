"""Wheel odometry with noise and drift, as a differential drive's encoders report it.

Each physics step the true motion of the body, seen from its pose at the start of the
step, is reduced to what wheel encoders measure: the distance travelled forward ds [m] and
the rotation dth [rad] (sideways sliding along a wall is not seen, as with real wheels).
Both are corrupted, then integrated with the midpoint rule in the odometry frame, which
starts at the robot's start pose as (0, 0, 0) (REP 105).

Errors, after the odometry error model of Borenstein and Feng (1996, "Measurement and
correction of systematic odometry errors in mobile robots") with random errors that grow
with the square root of the distance, so they do not depend on the step size:

    ds'  = ds (1 + scale_error) + N(0, sigma_trans^2 |ds|)
    dth' = dth (1 + rot_scale_error) + yaw_drift ds
           + N(0, sigma_rot^2 |dth| + sigma_rot_per_m^2 |ds|)

`scale_error` is a wheel-radius error, `rot_scale_error` a wheel-base error, `yaw_drift` an
unequal-wheel-radii error [rad/m]; `sigma_trans` [m/sqrt(m)], `sigma_rot` [rad/sqrt(rad)]
and `sigma_rot_per_m` [rad/sqrt(m)] are the random parts. The defaults (1 % scale, 2 %
rotation scale, 0.3 deg/m drift and a few cm per sqrt(m) of noise) are in the range
reported for real small bases: after 20 m the pose is off by decimetres to a metre, so a
robot needs a localizer.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

NORMAL_BLOCK = 4096


@dataclass(frozen=True)
class OdometryNoise:
    scale_error: float = 0.01         # [1] forward distance scale error
    rot_scale_error: float = 0.02     # [1] rotation scale error
    yaw_drift: float = 0.005          # [rad/m] heading drift per metre forward
    sigma_trans: float = 0.02         # [m/sqrt(m)]
    sigma_rot: float = 0.03           # [rad/sqrt(rad)]
    sigma_rot_per_m: float = 0.01     # [rad/sqrt(m)]

    def check(self) -> OdometryNoise:
        """Raise ValueError naming the first parameter that is not finite (the sigmas must
        also be >= 0)."""
        for name in ("scale_error", "rot_scale_error", "yaw_drift", "sigma_trans",
                     "sigma_rot", "sigma_rot_per_m"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"{name} must be a finite number, got {value!r}")
            if name.startswith("sigma") and value < 0:
                raise ValueError(f"{name} must be >= 0, got {value!r}")
        return self

    @classmethod
    def exact(cls) -> OdometryNoise:
        """No noise and no drift: odometry equals the true motion."""
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def wrap(angle: float) -> float:
    """The angle in (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


class Odometry:
    """The odometry of one robot: `pose` (x, y, yaw) in its odom frame, `twist` (v, w) of
    the last step, `travelled` [m] and `turned` [rad] (absolute sums), and the accumulated
    variances `var_trans` [m^2] and `var_rot` [rad^2] of the random errors."""

    def __init__(self, start: Iterable[float], noise: OdometryNoise,
                 rng: np.random.Generator) -> None:
        self.noise = noise
        self.rng = rng
        x, y, yaw = (float(v) for v in start)
        self.last_true = (x, y, yaw)
        self.pose = (0.0, 0.0, 0.0)
        self.twist = (0.0, 0.0)
        self.travelled = 0.0
        self.turned = 0.0
        self.var_trans = 0.0
        self.var_rot = 0.0
        self._normals: list[float] = []

    def measure(self, x: float, y: float, yaw: float) -> tuple[float, float]:
        """(ds, dth): what the encoders see of the motion from the last true pose to this
        one, before errors."""
        x0, y0, yaw0 = self.last_true
        ds = (x - x0) * math.cos(yaw0) + (y - y0) * math.sin(yaw0)
        return ds, wrap(yaw - yaw0)

    def update(self, x: float, y: float, yaw: float, dt: float) -> None:
        """Advance with the true pose at the end of a step of dt [s]; updates `pose`."""
        ds, dth = self.measure(x, y, yaw)
        self.last_true = (x, y, yaw)
        if ds == 0.0 and dth == 0.0:            # standing: the encoders see nothing
            self.twist = (0.0, 0.0)
            return
        n = self.noise
        var_s = n.sigma_trans ** 2 * abs(ds)
        var_th = n.sigma_rot ** 2 * abs(dth) + n.sigma_rot_per_m ** 2 * abs(ds)
        e_s, e_th = self._normal(), self._normal()
        ds_m = ds * (1.0 + n.scale_error) + math.sqrt(var_s) * e_s
        dth_m = dth * (1.0 + n.rot_scale_error) + n.yaw_drift * ds + math.sqrt(var_th) * e_th
        ox, oy, oyaw = self.pose
        mid = oyaw + dth_m / 2.0
        self.pose = (ox + ds_m * math.cos(mid), oy + ds_m * math.sin(mid), wrap(oyaw + dth_m))
        self.twist = (ds_m / dt, dth_m / dt) if dt > 0 else (0.0, 0.0)
        self.travelled += abs(ds)
        self.turned += abs(dth)
        self.var_trans += var_s
        self.var_rot += var_th

    def _normal(self) -> float:
        """A standard normal number (drawn from the generator in blocks, for speed)."""
        if not self._normals:
            self._normals = self.rng.standard_normal(NORMAL_BLOCK).tolist()
        return self._normals.pop()

    def reset(self, x: float, y: float, yaw: float) -> None:
        """Restart the encoders' reference at true pose (x, y, yaw) (after a teleport)."""
        self.last_true = (float(x), float(y), float(yaw))


def make_rng(seed: int, index: int) -> np.random.Generator:
    """The random generator of robot number `index` for a run seeded with `seed`."""
    return np.random.default_rng([int(seed), int(index)])
