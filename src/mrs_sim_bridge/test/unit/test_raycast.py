"""The C ray caster (`raycast.ScanCaster`, cpp/raycast.cpp) against an exact brute-force
reference on random grids, against PyBullet's ray test on the missions' maps, and its
circles against a numpy reference (`circle_distances`)."""

import math
from pathlib import Path

import numpy as np
import pytest

from mrs_sim_bridge.raycast import ScanCaster
from mrs_sim_bridge.scenario import load_scenario
from mrs_sim_bridge.simulation import Simulation
from mrs_synthesis.maps.occupancy import OccupancyMap

ROOT = Path(__file__).resolve().parents[4]


def circle_distances(x, y, angles, circles, limit):
    """The reference in numpy (the bridge's before the C caster): distance [m] along each
    beam from (x, y) at world angles `angles` [rad] to the first of `circles` [(cx, cy,
    r), ...] it enters; `limit` where it meets none within `limit`. A circle that contains
    (x, y) is not seen (as a ray does not see the body it starts in)."""
    out = np.full(len(angles), float(limit))
    if not circles:
        return out
    dx, dy = np.cos(angles), np.sin(angles)
    for cx, cy, r in circles:
        ox, oy = cx - x, cy - y
        d2 = ox * ox + oy * oy
        if d2 <= r * r or math.sqrt(d2) - r >= limit:
            continue
        b = dx * ox + dy * oy                    # distance along the beam to the closest point
        disc = b * b - (d2 - r * r)
        ok = (b > 0) & (disc >= 0)
        t = b[ok] - np.sqrt(disc[ok])
        out[ok] = np.minimum(out[ok], t)
    return out


def brute_force(grid, x, y, angles, limit):
    """The distance along each beam to the nearest occupied cell's box (slab test against
    every cell), `limit` when none is within it."""
    rows, cols = np.nonzero(grid.occupied)
    res = grid.resolution
    ox, oy, oyaw = grid.origin
    c, s = math.cos(oyaw), math.sin(oyaw)
    px = (c * (x - ox) + s * (y - oy)) / res           # the grid frame, in cells
    py = (-s * (x - ox) + c * (y - oy)) / res
    out = np.full(len(angles), float(limit))
    for i, a in enumerate(angles):
        dx, dy = c * math.cos(a) + s * math.sin(a), -s * math.cos(a) + c * math.sin(a)
        with np.errstate(divide="ignore", invalid="ignore"):
            tx0, tx1 = (cols - px) / dx, (cols + 1 - px) / dx
            ty0, ty1 = (rows - py) / dy, (rows + 1 - py) / dy
        if dx == 0:
            inside = (cols <= px) & (px < cols + 1)
            tx0, tx1 = np.where(inside, -np.inf, np.inf), np.where(inside, np.inf, -np.inf)
        if dy == 0:
            inside = (rows <= py) & (py < rows + 1)
            ty0, ty1 = np.where(inside, -np.inf, np.inf), np.where(inside, np.inf, -np.inf)
        enter = np.maximum(np.minimum(tx0, tx1), np.minimum(ty0, ty1))
        leave = np.minimum(np.maximum(tx0, tx1), np.maximum(ty0, ty1))
        hit = (enter <= leave) & (leave > 0)
        if hit.any():
            t = max(float(np.min(np.maximum(enter[hit], 0.0))), 0.0) * res
            out[i] = min(t, limit)
    return out


@pytest.mark.parametrize("seed", range(6))
def test_walls_are_the_exact_distance_to_the_first_occupied_cell(seed):
    rng = np.random.default_rng(seed)
    height, width = rng.integers(5, 30, size=2)
    data = np.where(rng.random((height, width)) < 0.15, 100, 0).astype(np.int8)
    origin = (rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi) * (seed % 2))
    grid = OccupancyMap(data, 0.05 * (1 + seed % 3), origin)
    caster = ScanCaster(grid)
    checked = 0
    for _ in range(20):
        # anywhere, also outside the grid or in a wall
        x, y = grid.cell_to_world(rng.uniform(-5, height + 5), rng.uniform(-5, width + 5))
        angles = rng.uniform(-math.pi, math.pi, size=40)
        limit = rng.uniform(0.2, 4.0)
        got = caster.distances(x, y, angles, [], limit)
        want = brute_force(grid, x, y, angles, limit)
        np.testing.assert_allclose(got, want, atol=1e-9, rtol=0)
        checked += int(np.sum(want < limit))
    assert checked > 100        # most beams met a wall


def test_axis_aligned_beams_and_a_beam_along_a_border():
    data = np.zeros((10, 10), dtype=np.int8)
    data[:, 9] = 100                                  # a wall at x in [0.9, 1.0)
    data[0, :] = 100                                  # a floor at y in [0, 0.1)
    caster = ScanCaster(OccupancyMap(data, 0.1, (0.0, 0.0, 0.0)))
    got = caster.distances(0.45, 0.55, [0.0, math.pi / 2, math.pi, -math.pi / 2], [], 2.0)
    np.testing.assert_allclose(got, [0.45, 2.0, 2.0, 0.45], atol=1e-12)
    # from outside the grid, into it
    assert caster.distances(-1.0, 0.05, [0.0], [], 5.0)[0] == pytest.approx(1.0)
    # no walls
    assert list(ScanCaster(None).distances(0, 0, [0.0, 1.0], [], 3.0)) == [3.0, 3.0]


@pytest.mark.parametrize("scenario", ["home.scenario.yaml", "office.scenario.yaml"])
def test_walls_match_pybullets_ray_test_on_the_missions_maps(scenario):
    """Bullet's boxes are grown by world.SEAM_OVERLAP (0.5 mm): its ranges are that much
    nearer (more along a beam at a slant to the wall), and a beam that grazes a corner by
    less than that hits in Bullet and passes in the exact grid."""
    sc = load_scenario(str(ROOT / "specs" / scenario))
    sim = Simulation(sc)
    try:
        laser, limit = sim.laser, sim.laser.config.range_max
        rng = np.random.default_rng(1)
        free = np.argwhere(~sc.occupancy.occupied)
        diffs = []
        for _ in range(60):
            row, col = free[rng.integers(len(free))]
            # in a free cell, not within 1 mm of its border
            x, y = sc.occupancy.cell_to_world(row + rng.uniform(-0.45, 0.45),
                                              col + rng.uniform(-0.45, 0.45))
            yaw = rng.uniform(-math.pi, math.pi)
            bullet = sim.world.cast_rays(*laser.rays(x, y, yaw)) * limit
            diffs.append(sim.caster.distances(x, y, laser.angles + yaw, [], limit) - bullet)
        d = np.concatenate(diffs)
        assert np.median(d) == pytest.approx(5e-4, abs=2e-4)
        assert np.mean(np.abs(d) < 2e-3) > 0.9
        assert np.mean(np.abs(d) > 0.05) < 0.01
        assert np.mean(d < -1e-4) == 0      # never nearer than Bullet
    finally:
        sim.close()


def test_circles_as_laser_circle_distances():
    rng = np.random.default_rng(3)
    caster = ScanCaster(None)
    for _ in range(50):
        x, y = rng.uniform(-2, 2, size=2)
        circles = [tuple(v) for v in np.column_stack([rng.uniform(-3, 3, (5, 2)),
                                                      rng.uniform(0.05, 0.5, 5)])]
        angles = rng.uniform(-math.pi, math.pi, size=90)
        want = circle_distances(x, y, angles, circles, 4.0)
        np.testing.assert_allclose(caster.distances(x, y, angles, circles, 4.0), want,
                                   atol=1e-12)
