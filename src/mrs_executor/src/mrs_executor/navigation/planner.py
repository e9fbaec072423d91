"""The global planner: from a point to a point of a costmap, as move_base's global planner
does it, with the searches of `astar` and `dijkstra` and the shortening of `lineofsight`.

A start inside the inflated zone (the robot was pushed near a wall, or localization
moved it there) escapes to the nearest passable cell within `escape_radius` (move_base
clears the robot's footprint from the costmap before planning for the same reason). A goal
in the inflated zone is a `NoPathError` (GOAL_BLOCKED).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from . import NoPathError
from .astar import astar
from .costmap import Costmap
from .dijkstra import CompiledGraph, dijkstra
from .gridgraph import Cell, GridGraph
from .lineofsight import shorten
from .pose2d import PoseLike

SEARCHES = ("dijkstra", "astar")


@dataclass(frozen=True)
class Plan:
    """A planned path: `points` (N x 2 map-frame waypoints [m], first the start, last the
    goal), `cells` (the 8-connected grid path), `cost` (its weighted length [m])."""

    points: npt.NDArray[np.float64]
    cells: list[Cell] = field(repr=False)
    cost: float

    @property
    def length(self) -> float:
        """Geometric length of the waypoint polyline [m]."""
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())


class GridPlanner:
    """Plans on `costmap` (re-reading it whenever its `version` changes).

    `search`: "dijkstra" (compiled and bounded, `dijkstra.dijkstra`; the default) or
    "astar" (pure Python, `astar.astar`). Both return optimal costs (the unit tests hold
    both to a brute-force Dijkstra); bench/navigation.py measures the compiled search
    faster at every grid size from 100 x 100 cells up, hence the default.
    """

    def __init__(self, costmap: Costmap, cost_factor: float = 3.0, search: str = "dijkstra",
                 escape_radius: float | None = None) -> None:
        if search not in SEARCHES:
            raise ValueError(f"unknown search {search!r}; valid: {', '.join(SEARCHES)}")
        self.costmap = costmap
        self.cost_factor = cost_factor
        self.search = search
        self.escape_radius = (costmap.inscribed_radius + 2 * costmap.resolution
                              if escape_radius is None else escape_radius)
        self._graph: GridGraph | None = None
        self._compiled: CompiledGraph | None = None

    def graph(self) -> GridGraph:
        """The grid graph of the current costs (cached per costmap version)."""
        if self._graph is None or self._graph.version != self.costmap.version:
            self._graph = GridGraph(self.costmap, self.cost_factor)
            self._compiled = None
        return self._graph

    def _search(self, graph: GridGraph, start: Cell, goal: Cell) -> list[Cell]:
        if self.search == "astar":
            return astar(graph, start, goal)
        if self._compiled is None or self._compiled.version != graph.version:
            self._compiled = CompiledGraph(graph)
        return dijkstra(graph, start, goal, self._compiled)

    def plan(self, start: PoseLike, goal: PoseLike) -> Plan:
        """A `Plan` from map-frame point `start` (x, y) to `goal` (x, y) [m].

        Raises `NoPathError` with reason OUTSIDE_MAP, START_BLOCKED, GOAL_BLOCKED or
        UNREACHABLE.
        """
        graph = self.graph()
        s = self._cell(start, "start")
        g = self._cell(goal, "goal")
        if not graph.passable(*g):
            raise NoPathError(NoPathError.GOAL_BLOCKED, f"at ({goal[0]:.2f}, {goal[1]:.2f})")
        if not graph.passable(*s):
            s = self._escape(graph, s, start)
        cells = self._search(graph, s, g)
        kept = shorten(self.costmap.cost, cells)
        points = self.costmap.cells_to_world([r for r, _ in kept], [c for _, c in kept])
        points[0] = start
        points[-1] = goal
        return Plan(points=points, cells=cells, cost=graph.path_cost(cells))

    def plan_near(self, start: PoseLike, goal: PoseLike,
                  tolerance: float = 0.0) -> Plan:
        """As `plan`, but a goal in collision is replaced by the passable cell nearest to
        it within `tolerance` [m] (move_base's `make_plan` tolerance); 0: `plan` itself."""
        try:
            return self.plan(start, goal)
        except NoPathError as exc:
            if exc.reason != NoPathError.GOAL_BLOCKED or not tolerance > 0:
                raise
        row, col = self._nearest_passable(self._cell(goal, "goal"), goal, tolerance,
                                          NoPathError.GOAL_BLOCKED)
        return self.plan(start, self.costmap.cell_to_world(row, col))

    def _cell(self, xy: PoseLike, what: str) -> Cell:
        row, col = self.costmap.world_to_cell(*xy)
        if not self.costmap.contains(row, col):
            raise NoPathError(NoPathError.OUTSIDE_MAP, f"{what} ({xy[0]:.2f}, {xy[1]:.2f})")
        return row, col

    def _escape(self, graph: GridGraph, cell: Cell, xy: PoseLike) -> Cell:
        """The passable cell nearest to `cell` within the escape radius."""
        return self._nearest_passable(cell, xy, self.escape_radius, NoPathError.START_BLOCKED)

    def _nearest_passable(self, cell: Cell, xy: PoseLike, radius: float,
                          reason: str) -> Cell:
        """The passable cell nearest to `cell` (the cell of point `xy`) within `radius`
        [m]; NoPathError(`reason`) when there is none."""
        reach = int(math.ceil(radius / self.costmap.resolution))
        r0, c0 = max(cell[0] - reach, 0), max(cell[1] - reach, 0)
        r1 = min(cell[0] + reach + 1, self.costmap.shape[0])
        c1 = min(cell[1] + reach + 1, self.costmap.shape[1])
        window = self.costmap.traversable()[r0:r1, c0:c1]
        rows, cols = np.nonzero(window)
        if len(rows) == 0:
            raise NoPathError(reason, f"at ({xy[0]:.2f}, {xy[1]:.2f})")
        d2 = (rows + r0 - cell[0]) ** 2 + (cols + c0 - cell[1]) ** 2
        k = int(np.argmin(d2))
        if d2[k] * self.costmap.resolution ** 2 > radius ** 2:
            raise NoPathError(reason, f"at ({xy[0]:.2f}, {xy[1]:.2f})")
        return int(rows[k] + r0), int(cols[k] + c0)
