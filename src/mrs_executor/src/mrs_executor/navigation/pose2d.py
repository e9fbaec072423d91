"""Planar rigid transforms as (x, y, yaw) tuples [m, m, rad]: `compose(a, b)` is a then b
(b expressed in a's frame), `inverse(a)`; yaw from and to quaternions about z."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, TypeVar, Union

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

Pose = tuple[float, float, float]     # (x, y, yaw) [m, m, rad]
Angle = TypeVar("Angle", float, "npt.NDArray[np.float64]")   # an angle or an array of them
PoseLike = Union[Sequence[float], "npt.NDArray[np.float64]"]  # (x, y, yaw) as given to a function


def wrap(angle: Angle) -> Angle:
    """The angle in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def compose(a: Pose, b: Pose) -> Pose:
    """The pose b (given in frame a) in a's parent frame."""
    ax, ay, ayaw = a
    bx, by, byaw = b
    c, s = math.cos(ayaw), math.sin(ayaw)
    return ax + c * bx - s * by, ay + s * bx + c * by, wrap(ayaw + byaw)


def inverse(a: Pose) -> Pose:
    """The transform undoing a."""
    ax, ay, ayaw = a
    c, s = math.cos(ayaw), math.sin(ayaw)
    return -c * ax - s * ay, s * ax - c * ay, wrap(-ayaw)


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Yaw of a quaternion (the rotation about z; roll and pitch ignored)."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by yaw about z."""
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)
