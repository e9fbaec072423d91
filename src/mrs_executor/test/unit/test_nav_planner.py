"""Costmap inflation, the two grid searches against a brute-force Dijkstra, path
shortening and the planner's typed failures."""

import math

import numpy as np
import pytest

from mrs_executor.navigation import NoPathError
from mrs_executor.navigation.astar import astar
from mrs_executor.navigation.costmap import INSCRIBED, LETHAL, Costmap, inflation_cost
from mrs_executor.navigation.dijkstra import dijkstra
from mrs_executor.navigation.gridgraph import GridGraph
from mrs_executor.navigation.gridworld import grid_from_text, house
from mrs_executor.navigation.lineofsight import segment_cells
from mrs_executor.navigation.planner import GridPlanner

SEARCHES = [astar, dijkstra]


def brute_force_costs(graph, start):
    """Dijkstra's algorithm the slow, obvious way: scan every node for the minimum."""
    rows, cols = graph.shape
    dist = {(r, c): math.inf for r in range(rows) for c in range(cols) if graph.passable(r, c)}
    dist[start] = 0.0
    done = set()
    while True:
        open_nodes = [(d, n) for n, d in dist.items() if n not in done and d < math.inf]
        if not open_nodes:
            return dist
        d, (r, c) = min(open_nodes)
        done.add((r, c))
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                n = (r + dr, c + dc)
                if (dr or dc) and n in dist:
                    step = math.sqrt(2.0) if dr and dc else 1.0
                    w = (graph.weight[graph.node(r, c)] + graph.weight[graph.node(*n)]) / 2
                    dist[n] = min(dist[n], d + step * w * graph.resolution)


def random_costmap(seed, size=14, density=0.25):
    rng = np.random.default_rng(seed)
    data = np.where(rng.random((size, size)) < density, 100, 0).astype(np.int8)
    from mrs_synthesis.maps.occupancy import OccupancyMap
    grid = OccupancyMap(data, 0.1, (0.0, 0.0, 0.0))
    return Costmap(grid, inscribed_radius=0.0, inflation_radius=0.3, cost_scaling_factor=3.0)


def test_inflation_cost_is_costmap_2ds():
    d = np.array([0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.51])
    got = inflation_cost(d, inscribed_radius=0.1, inflation_radius=0.5, cost_scaling_factor=3.0)
    want = [LETHAL, INSCRIBED, INSCRIBED, int(252 * math.exp(-0.3)), int(252 * math.exp(-0.6)),
            int(252 * math.exp(-1.2)), 0]
    assert got.tolist() == want, got


@pytest.mark.parametrize("search", SEARCHES, ids=lambda f: f.__name__)
@pytest.mark.parametrize("seed", range(8))
def test_search_costs_equal_brute_force_dijkstra(search, seed):
    costmap = random_costmap(seed)
    graph = GridGraph(costmap, cost_factor=3.0)
    free = [(r, c) for r in range(14) for c in range(14) if graph.passable(r, c)]
    start = free[0]
    reference = brute_force_costs(graph, start)
    checked = 0
    for goal in free[1::7]:
        if reference[goal] == math.inf:
            with pytest.raises(NoPathError) as err:
                search(graph, start, goal)
            assert err.value.reason == NoPathError.UNREACHABLE, err.value
            continue
        cells = search(graph, start, goal)
        assert cells[0] == start and cells[-1] == goal, cells
        assert graph.path_cost(cells) == pytest.approx(reference[goal], rel=1e-9), (goal, cells)
        checked += 1
    assert checked >= 3, checked


@pytest.mark.parametrize("search", SEARCHES, ids=lambda f: f.__name__)
def test_open_grid_path_length_is_octile(search):
    grid = grid_from_text("\n".join(["." * 30] * 20), resolution=0.1)
    graph = GridGraph(Costmap(grid, 0.0, 0.0), cost_factor=0.0)
    cells = search(graph, (2, 3), (17, 25))
    want = (22 - 15 + 15 * math.sqrt(2)) * 0.1  # 7 straight, 15 diagonal steps
    assert graph.path_cost(cells) == pytest.approx(want), cells


WALLED = """
..........
....#.....
....#.....
....#.....
....#.....
"""


@pytest.mark.parametrize("search", ["astar", "dijkstra"])
def test_no_path_is_a_typed_failure(search):
    closed = WALLED.replace("..........", "....#.....", 1)
    planner = GridPlanner(Costmap(grid_from_text(closed, resolution=0.1), 0.0, 0.0),
                          search=search)
    with pytest.raises(NoPathError) as err:
        planner.plan((0.15, 0.15), (0.85, 0.15))
    assert err.value.reason == NoPathError.UNREACHABLE, err.value
    assert "no path: goal unreachable" in str(err.value), str(err.value)


@pytest.mark.parametrize("goal, reason", [
    ((0.45, 0.25), NoPathError.GOAL_BLOCKED),
    ((5.0, 0.25), NoPathError.OUTSIDE_MAP),
    ((-0.1, 0.25), NoPathError.OUTSIDE_MAP),
])
def test_blocked_or_outside_goal(goal, reason):
    planner = GridPlanner(Costmap(grid_from_text(WALLED, resolution=0.1), 0.0, 0.0))
    with pytest.raises(NoPathError) as err:
        planner.plan((0.15, 0.15), goal)
    assert err.value.reason == reason, err.value


POCKET = """
..........
..........
..........
..........
#####.....
#...#.....
#####.....
"""


def test_start_walled_in_is_start_blocked():
    costmap = Costmap(grid_from_text(POCKET, resolution=0.1), inscribed_radius=0.15,
                      inflation_radius=0.15)
    with pytest.raises(NoPathError) as err:
        GridPlanner(costmap, escape_radius=0.1).plan((0.25, 0.15), (0.85, 0.55))
    assert err.value.reason == NoPathError.START_BLOCKED, err.value
    roomy = Costmap(grid_from_text(POCKET, resolution=0.1), 0.0, 0.0)
    with pytest.raises(NoPathError) as err:
        GridPlanner(roomy).plan((0.25, 0.15), (0.85, 0.55))
    assert err.value.reason == NoPathError.UNREACHABLE, err.value


def clearance_along(costmap, points, step=0.01):
    """The smallest distance to an obstacle sampled along a polyline."""
    least = math.inf
    for a, b in zip(points, points[1:]):
        n = max(int(np.hypot(*(b - a)) / step), 1)
        for t in np.linspace(0, 1, n + 1):
            least = min(least, costmap.clearance_at(*(a + t * (b - a))))
    return least


@pytest.mark.parametrize("search", ["astar", "dijkstra"])
def test_inflation_keeps_paths_off_walls(search):
    grid, _ = house()
    costmap = Costmap(grid, inscribed_radius=0.15, inflation_radius=0.6, cost_scaling_factor=4.0)
    planner = GridPlanner(costmap, search=search)
    plan = planner.plan((1.0, 3.0), (5.0, 1.0))  # through the door, around nothing else
    assert clearance_along(costmap, plan.points) > 0.15, plan.points
    # Through the 0.8 m door the path keeps to the middle: 0.4 m from both jambs.
    at_door = [p for p in plan.points if 2.4 < p[0] < 2.65]
    assert all(abs(p[1] - 2.0) < 0.1 for p in at_door), plan.points
    bare = GridPlanner(Costmap(grid, 0.15, 0.15), search=search).plan((1.0, 3.0), (5.0, 1.0))
    assert clearance_along(costmap, plan.points) > clearance_along(costmap, bare.points) + 0.1


def test_shortening_keeps_the_plan_clear_and_short():
    grid, _ = house()
    costmap = Costmap(grid, 0.15, 0.6, 4.0)
    plan = GridPlanner(costmap).plan((1.0, 3.0), (5.0, 1.0))
    grid_length = sum(math.dist(a, b) for a, b in zip(plan.cells, plan.cells[1:])) * 0.05
    assert len(plan.points) < len(plan.cells) / 5, (len(plan.points), len(plan.cells))
    assert plan.length <= grid_length + 1e-9, (plan.length, grid_length)
    for a, b in zip(plan.points, plan.points[1:]):
        ra, ca = costmap.world_to_cell(*a)
        rb, cb = costmap.world_to_cell(*b)
        rows, cols = segment_cells((ra, ca), (rb, cb))
        assert (costmap.cost[rows, cols] < INSCRIBED).all(), (a, b)


def test_start_in_inflated_zone_escapes():
    grid, _ = house()
    costmap = Costmap(grid, 0.15, 0.6, 4.0)
    start = (0.15, 2.0)  # 0.1 m from the left wall: inside the inscribed radius
    assert costmap.cost_at(*start) == INSCRIBED
    plan = GridPlanner(costmap).plan(start, (2.0, 2.0))
    assert tuple(plan.points[0]) == start and tuple(plan.points[-1]) == (2.0, 2.0), plan.points


def test_marked_obstacle_forces_a_detour_then_clears():
    grid, _ = house()
    costmap = Costmap(grid, 0.15, 0.6, 4.0)
    planner = GridPlanner(costmap)
    free = planner.plan((1.0, 2.0), (4.0, 2.0))
    # Something stands in the door: no way through.
    assert costmap.mark(np.array([[2.52, y] for y in np.arange(1.6, 2.45, 0.05)]))
    with pytest.raises(NoPathError):
        planner.plan((1.0, 2.0), (4.0, 2.0))
    assert costmap.mark(np.zeros((0, 2)))
    again = planner.plan((1.0, 2.0), (4.0, 2.0))
    assert again.cost == pytest.approx(free.cost), (again.cost, free.cost)
