"""A map with its regions, loaded together, checked, and with the regions' adjacency.

A map_server file ``NAME.yaml`` has its regions in ``NAME.regions.yaml`` beside it; a
regions file names its map (`map:`). Either may be given.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from ..errors import FileError
from .adjacency import adjacency_from_raster, rasterize
from .checks import region_problems
from .occupancy import load_map
from .regions import load_regions

if TYPE_CHECKING:
    from .occupancy import OccupancyMap
    from .regions import RegionMap

REGIONS_SUFFIX = ".regions.yaml"


def regions_path_for(map_path: str | os.PathLike[str]) -> str:
    """The regions file that belongs to map_server file `map_path`."""
    root, ext = os.path.splitext(str(map_path))
    return root + REGIONS_SUFFIX


def load_world(path: str | os.PathLike[str],
               robot_radius: float | None = None) -> tuple[OccupancyMap, RegionMap]:
    """(OccupancyMap, RegionMap) from a map file or a regions file; `RegionMap.adjacency`
    is filled in. A missing or malformed file, or regions that fail the checks of
    `checks` (overlap, all wall, unreachable), raise a one-line `FileError`.
    `robot_radius` [m] overrides the regions file's."""
    path = str(path)
    if path.endswith(REGIONS_SUFFIX):
        regions = load_regions(path)
        occupancy = load_map(regions.map_path)
    else:
        if not os.path.exists(path):
            raise FileError(path, "no such map file")
        regions_file = regions_path_for(path)
        if not os.path.exists(regions_file):
            raise FileError(path, f"the map has no regions file (expected {regions_file})")
        regions = load_regions(regions_file)
        if os.path.realpath(regions.map_path) != os.path.realpath(path):
            raise FileError(regions_file, f"its map is '{regions.map_path}', not '{path}'")
        occupancy = load_map(path)
    if robot_radius is not None:
        regions.robot_radius = float(robot_radius)
    raster = rasterize(occupancy, regions)
    adjacency = adjacency_from_raster(raster, regions.names)
    problems = region_problems(occupancy, regions, raster, adjacency)
    if problems:
        raise FileError(regions.path, "; ".join(problems))
    regions.adjacency = adjacency
    return occupancy, regions
