"""Drawing a map with its regions and their adjacency to a PNG (matplotlib, no display)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import MrsError
from .adjacency import cell_centres, rasterize

if TYPE_CHECKING:
    from .occupancy import OccupancyMap
    from .regions import RegionMap


def anchor_points(occupancy: OccupancyMap, regions: RegionMap) -> dict[str, tuple[float, float]]:
    """name -> (x, y) [m]: a point of each region where a robot fits (the cell of the
    region's configuration space nearest the mean of those cells), for labels and edges."""
    raster = rasterize(occupancy, regions)
    xs, ys = cell_centres(occupancy)
    points: dict[str, tuple[float, float]] = {}
    for i, region in enumerate(regions.regions):
        cells = (raster.labels == i) & raster.cspace
        if not cells.any():
            cells = raster.labels == i
        if not cells.any():
            x0, y0, x1, y1 = region.bounds
            points[region.name] = ((x0 + x1) / 2, (y0 + y1) / 2)
            continue
        px, py = xs[cells], ys[cells]
        k = np.argmin((px - px.mean()) ** 2 + (py - py.mean()) ** 2)
        points[region.name] = (float(px[k]), float(py[k]))
    return points


def draw_map(occupancy: OccupancyMap, regions: RegionMap, out_path: str, title: str | None = None) -> str:
    """Write a PNG of `occupancy` with the polygons, names and adjacency of `regions`.

    Raises `MrsError` when matplotlib is missing (an optional dependency: the extra `draw`).
    """
    try:
        import matplotlib
    except ImportError:
        raise MrsError("drawing a map needs the `matplotlib` package "
                       "(pip install 'mrs_synthesis[draw]')") from None
    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    from matplotlib.patches import Polygon

    width, height = occupancy.size
    ox, oy, _ = occupancy.origin
    shade = np.where(occupancy.data > 50, 0.0, np.where(occupancy.data < 0, 0.6, 1.0))
    fig, ax = plt.subplots(figsize=(max(4.0, width / 2), max(3.0, height / 2) + 0.6), dpi=100)
    ax.imshow(shade, cmap="gray", vmin=0, vmax=1, origin="lower",
              extent=(ox, ox + width, oy, oy + height), interpolation="nearest")
    colours = plt.get_cmap("tab20")
    for i, region in enumerate(regions.regions):
        ax.add_patch(Polygon(region.polygon, closed=True, facecolor=colours(i % 20),
                             edgecolor=colours(i % 20), alpha=0.35, linewidth=1.5))
    points = anchor_points(occupancy, regions)
    adjacency = regions.adjacency or {}
    for name, others in adjacency.items():
        for other in others:
            if name < other:
                (x0, y0), (x1, y1) = points[name], points[other]
                ax.plot([x0, x1], [y0, y1], color="tab:red", linewidth=1.2, zorder=3)
    for name, (x, y) in points.items():
        ax.plot([x], [y], "o", color="tab:red", markersize=4, zorder=4)
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8,
                    zorder=5)
    ax.set_xlim(ox, ox + width)
    ax.set_ylim(oy, oy + height)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"{len(regions.regions)} regions, robot radius "
                 f"{regions.robot_radius:g} m; lines: adjacent")
    fig.tight_layout()
    fig.savefig(out_path)
    plt.close(fig)
    return out_path



