"""The C++ particle filter of `localizer_cpp` (cpp/mcl) from Python, through the C
functions of `libmrs_mcl.so` (cpp/mcl/mcl_c.cpp) and ctypes: `CppLocalizer` has the
interface of `mcl.MonteCarloLocalizer` (update, map_to_odom, estimate, particles, the
resets), so the Python filter's tests and benchmarks run on it as they are
(test/unit/test_mcl_cpp.py, bench/navigation.py). catkin_make builds the library into the
devel space's `lib`, which `setup.bash` puts on LD_LIBRARY_PATH.
"""

from __future__ import annotations

import ctypes
import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from mrs_synthesis.node_edge import load_library

from .mcl import MclConfig, Scan, pose_problem

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap

LIBRARY = "libmrs_mcl.so"
Floats = npt.NDArray[np.float64]
_DOUBLES = ctypes.POINTER(ctypes.c_double)


def _declare(lib: Any) -> None:
    lib.mrs_mcl_param.restype = ctypes.c_char_p
    lib.mrs_mcl_unimplemented.restype = ctypes.c_char_p
    lib.mrs_mcl_filter_new.restype = ctypes.c_void_p


def library() -> Any:
    """The loaded library (once per process); FileNotFoundError when it is not built."""
    return load_library(LIBRARY, _declare)


def doubles(values: npt.ArrayLike) -> tuple[Floats, Any]:
    """(a contiguous float64 copy of `values`, a pointer to it); keep the array alive."""
    a = np.ascontiguousarray(values, dtype=np.float64)
    return a, a.ctypes.data_as(_DOUBLES)


def grid_args(grid: OccupancyMap) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    """(the grid's arguments of the C functions, the arrays they point to)."""
    data = np.ascontiguousarray(grid.data, dtype=np.int8)
    origin, origin_p = doubles(grid.origin)
    return (grid.width, grid.height, ctypes.c_double(grid.resolution), origin_p,
            data.ctypes.data_as(ctypes.c_void_p)), (data, origin)


@dataclass(frozen=True)
class CppEstimate:
    """The C++ filter's belief, as `mcl.Estimate` without the cluster count."""

    pose: tuple[float, float, float]
    covariance: Floats
    particles: int


class CppLocalizer:
    """The C++ filter of one robot on `grid` with `config` (every field passed; amcl's
    defaults when None), its random draws seeded by `seed`. ValueError for a config or
    map it refuses."""

    def __init__(self, grid: OccupancyMap, config: MclConfig | None = None, seed: int = 0) -> None:
        self._lib = library()
        config = config or MclConfig()
        given = {f.name: getattr(config, f.name) for f in dataclasses.fields(MclConfig)}
        names = (ctypes.c_char_p * len(given))(*[n.encode() for n in given])
        values, values_p = doubles([float(v) for v in given.values()])
        args, self._keep = grid_args(grid)
        error = ctypes.create_string_buffer(256)
        self._handle = self._lib.mrs_mcl_filter_new(*args, len(given), names, values_p,
                                                    ctypes.c_ulonglong(seed), error, 256)
        if not self._handle:
            raise ValueError(error.value.decode())
        self.updates = 0

    def __del__(self) -> None:
        if getattr(self, "_handle", None):
            self._lib.mrs_mcl_filter_free(ctypes.c_void_p(self._handle))
            self._handle = None

    def update(self, odom_pose: Sequence[float], scan: Scan) -> bool:
        """One scan with the odometry pose of its time; whether the filter updated."""
        if len(odom_pose) != 3 or len(scan.laser_pose) != 3:
            raise ValueError("a pose is (x, y, yaw)")
        odom, odom_p = doubles(odom_pose)
        ranges, ranges_p = doubles(scan.ranges)
        laser, laser_p = doubles(scan.laser_pose)
        updated = bool(self._lib.mrs_mcl_filter_update(
            ctypes.c_void_p(self._handle), odom_p, len(ranges), ranges_p,
            ctypes.c_double(scan.angle_min), ctypes.c_double(scan.angle_increment),
            ctypes.c_double(scan.range_min), ctypes.c_double(scan.range_max), laser_p))
        self.updates += updated
        return updated

    def reset_gaussian(self, mean: Sequence[float], covariance: npt.ArrayLike) -> None:
        """As MonteCarloLocalizer.reset_gaussian: ValueError (pose_problem's words) and no
        change for a pose or covariance it refuses."""
        if np.shape(mean) != (3,) or np.shape(covariance) != (3, 3):
            raise ValueError(pose_problem(mean, covariance))     # the shapes, in its words
        m, mean_p = doubles(mean)
        c, cov_p = doubles(np.asarray(covariance, dtype=float).reshape(9))
        self._reset(mean_p, cov_p)

    def reset_uniform(self) -> None:
        """The particles over the map's free cells (ValueError when it has none)."""
        self._reset(None, None)

    def _reset(self, mean_p: Any, cov_p: Any) -> None:
        error = ctypes.create_string_buffer(256)
        if self._lib.mrs_mcl_filter_reset(ctypes.c_void_p(self._handle), mean_p, cov_p,
                                          error, 256) != 0:
            raise ValueError(error.value.decode())

    def _state(self, with_particles: bool) -> tuple[CppEstimate, Floats]:
        pose, pose_p = doubles(np.zeros(3))
        cov, cov_p = doubles(np.zeros(9))
        handle = ctypes.c_void_p(self._handle)
        n = self._lib.mrs_mcl_filter_state(handle, pose_p, cov_p, None, 0)
        particles, particles_p = doubles(np.zeros(3 * n if with_particles else 0))
        if with_particles:
            self._lib.mrs_mcl_filter_state(handle, pose_p, cov_p, particles_p, n)
        estimate = CppEstimate((float(pose[0]), float(pose[1]), float(pose[2])),
                               cov.reshape(3, 3), int(n))
        return estimate, particles.reshape(-1, 3)

    @property
    def estimate(self) -> CppEstimate:
        return self._state(False)[0]

    @property
    def particles(self) -> Floats:
        """A copy of the particle set (N x 3: x, y, yaw)."""
        return self._state(True)[1]

    def map_to_odom(self) -> tuple[float, float, float] | None:
        """The map -> odom transform of the last update, or None before the first."""
        out, out_p = doubles(np.zeros(3))
        if not self._lib.mrs_mcl_filter_map_to_odom(ctypes.c_void_p(self._handle), out_p):
            return None
        return float(out[0]), float(out[1]), float(out[2])
