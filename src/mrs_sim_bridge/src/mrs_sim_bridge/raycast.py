"""The laser's beams in C: walls on the occupancy grid and the other robots as circles,
through the C functions of `libmrs_raycast.so` (cpp/raycast.cpp) and ctypes.

A beam walks the grid cell by cell to the border of the first occupied cell: the walls of
the bridge's PyBullet world (world.py) are those cells, so the ranges are the ray tests'
against them, less the 0.5 mm by which each PyBullet box is grown (`world.SEAM_OVERLAP`),
at a fifth of the time (docs/simulation.md, "Laser"). The robots are circles, met where
a beam first crosses one (not the one it starts in). catkin_make builds the library into
the devel space's `lib`, which `setup.bash` puts on LD_LIBRARY_PATH.
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from mrs_synthesis.node_edge import load_library

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap

LIBRARY = "libmrs_raycast.so"
_DOUBLES = ctypes.POINTER(ctypes.c_double)


def _declare(lib: Any) -> None:
    lib.mrs_grid_new.restype = ctypes.c_void_p
    lib.mrs_grid_new.argtypes = (ctypes.c_int, ctypes.c_int, ctypes.c_double, _DOUBLES,
                                 ctypes.c_void_p)
    lib.mrs_grid_free.argtypes = (ctypes.c_void_p,)
    lib.mrs_scan_distances.argtypes = (ctypes.c_void_p, ctypes.c_double, ctypes.c_double,
                                       _DOUBLES, ctypes.c_int, _DOUBLES, ctypes.c_int,
                                       ctypes.c_double, _DOUBLES)


def library() -> Any:
    """The loaded library (once per process); FileNotFoundError when it is not built."""
    return load_library(LIBRARY, _declare)


class ScanCaster:
    """The true distances along a scan's beams on one map (`occupancy`'s occupied cells;
    None: no walls)."""

    def __init__(self, occupancy: OccupancyMap | None) -> None:
        self._grid = None
        self._lib = library()
        if occupancy is not None:
            cells = np.ascontiguousarray(occupancy.occupied, dtype=np.uint8)
            origin = np.ascontiguousarray(occupancy.origin, dtype=np.float64)
            height, width = cells.shape
            self._grid = self._lib.mrs_grid_new(width, height, occupancy.resolution,
                                                origin.ctypes.data_as(_DOUBLES),
                                                cells.ctypes.data_as(ctypes.c_void_p))

    def distances(self, x: float, y: float, angles: npt.ArrayLike,
                  circles: Sequence[tuple[float, float, float]], limit: float
                  ) -> npt.NDArray[np.float64]:
        """The distance [m] from (x, y) along each map-frame angle of `angles` [rad] to the
        first wall or circle (cx, cy, r) it meets, `limit` [m] where it meets none within
        it; a circle that contains (x, y) is not seen."""
        a = np.ascontiguousarray(angles, dtype=np.float64)
        c = np.ascontiguousarray(circles, dtype=np.float64).reshape(-1, 3)
        out = np.empty(len(a))
        self._lib.mrs_scan_distances(self._grid, float(x), float(y), a.ctypes.data_as(_DOUBLES),
                                     len(a), c.ctypes.data_as(_DOUBLES), len(c), float(limit),
                                     out.ctypes.data_as(_DOUBLES))
        return out

    def close(self) -> None:
        if self._grid is not None:
            self._lib.mrs_grid_free(self._grid)
            self._grid = None

    def __del__(self) -> None:
        self.close()
