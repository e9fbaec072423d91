"""Reading screenshots back (mrs_mission.viz.screen), on images drawn here the way rviz
draws a mission: translucent region fills over the map's greys, opaque robots."""

import os

import numpy as np
import pytest

from mrs_mission.viz import colors, screen
from mrs_synthesis.maps.regions import load_regions

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
REGIONS = [(r.name, r.polygon)
           for r in load_regions(os.path.join(ROOT, "maps", "home.regions.yaml")).regions]
VIEW = screen.View(scale=55.0, u0=70.0, v0=620.0, residual=0.0)
SHAPE = (720, 1024)
ROBOTS = [("R1", 0, 0.2, [(4.0, 3.0)]), ("R2", 1, 0.2, [(12.0, 7.5)])]


def draw(regions=REGIONS, robots=ROBOTS, view=VIEW, region_order=None, walls=True):
    """An RGB image: background, the map's free space grey, a wall, the regions blended
    over it (as rviz blends a translucent marker), the robots as opaque discs, and white
    text."""
    img = np.full(SHAPE + (3,), 48.0)
    vv, uu = np.mgrid[0:SHAPE[0], 0:SHAPE[1]]
    x = (uu + 0.5 - view.u0) / view.scale
    y = (view.v0 - (vv + 0.5)) / view.scale
    on_map = (x >= 0) & (x <= 16) & (y >= 0) & (y <= 10)
    img[on_map] = 192.0
    if walls:
        img[on_map & (x > 2) & (x < 4) & (y > 6) & (y < 9)] = 14.0     # the house, dark
    order = region_order or list(range(len(regions)))
    for k, (_name, polygon) in enumerate(regions):
        rows, cols = screen.polygon_pixels(view, polygon, SHAPE)
        rgb = np.array(colors.region_rgb(order[k])) * 255.0
        a = colors.REGION_FILL_ALPHA
        img[rows, cols] = a * rgb + (1 - a) * img[rows, cols]
    img[300:320, 100:300] = 255.0                                       # a label
    for _name, index, radius, path in robots:
        u, v = view.pixel(*path[-1])
        disc = np.hypot(uu + 0.5 - u, vv + 0.5 - v) <= radius * view.scale
        img[disc] = np.array(colors.robot_rgb(index)) * 255.0 * 0.9     # lit, a bit darker
    return img.astype(np.uint8)


def test_hsv_of_known_colours():
    img = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 255], [128, 128, 128], [255, 128, 0]]],
                   dtype=np.uint8)
    h, s, v = screen.hsv(img)
    assert h[0].round(1).tolist() == [0.0, 120.0, 240.0, 0.0, 30.1]
    assert s[0].round(2).tolist() == [1.0, 1.0, 1.0, 0.0, 1.0]
    assert v[0].round(2).tolist() == [1.0, 1.0, 1.0, 0.5, 1.0]


def test_fit_view_recovers_a_view():
    world = [(0.0, 0.0), (10.0, 0.0), (3.0, 7.0)]
    pixels = [VIEW.pixel(x, y) for x, y in world]
    got = screen.fit_view(world, pixels)
    assert (got.scale, got.u0, got.v0) == pytest.approx((VIEW.scale, VIEW.u0, VIEW.v0))
    assert got.residual == pytest.approx(0.0, abs=1e-6)
    with pytest.raises(ValueError, match="two or more"):
        screen.fit_view(world[:1], pixels[:1])


def test_a_screenshot_that_shows_everything():
    found = screen.check_screenshot(draw(), REGIONS, ROBOTS)
    assert found.problems == [], found.problems
    assert found.view.scale == pytest.approx(VIEW.scale, rel=0.03), found.view
    assert found.view.u0 == pytest.approx(VIEW.u0, abs=15) and \
        found.view.v0 == pytest.approx(VIEW.v0, abs=15), found.view
    assert set(found.regions) == {n for n, _ in REGIONS}
    assert all(f > 0.9 for f in found.regions.values()), found.regions
    r1, want = found.robots["R1"]
    assert r1 >= want > 0, found.robots


def test_a_robot_that_is_not_drawn_is_missing():
    found = screen.check_screenshot(draw(robots=ROBOTS[:1]), REGIONS, ROBOTS)
    assert len(found.problems) == 1, found.problems
    assert found.problems[0].startswith("robot R2: 0 pixels of its colour"), found.problems


def test_a_robot_elsewhere_than_it_is_is_missing():
    moved = [("R1", 0, 0.2, [(6.0, 3.0)]), ROBOTS[1]]
    found = screen.check_screenshot(draw(robots=moved), REGIONS, ROBOTS)
    assert [p.split(":")[0] for p in found.problems] == ["robot R1"], found.problems


def test_a_robot_seen_along_its_path_is_found():
    path = [("R1", 0, 0.2, [(3.0, 3.0), (4.0, 3.0), (5.0, 3.0)]), ROBOTS[1]]
    assert screen.check_screenshot(draw(), REGIONS, path).problems == []


def test_regions_in_the_wrong_colours_are_reported():
    # Gate drawn in Yard's colour and the other way round: the fit fails or the regions do
    swapped = draw(region_order=[1, 0, 2, 3, 4])
    found = screen.check_screenshot(swapped, REGIONS, ROBOTS)
    assert any(p.startswith(("region Yard", "region Gate")) for p in found.problems), \
        found.problems


def test_no_regions_no_view():
    found = screen.check_screenshot(draw(regions=[]), REGIONS, ROBOTS)
    assert found.view is None
    assert found.problems[-1] == "fewer than two regions seen: no view", found.problems
    assert found.problems[0].startswith("region Yard: 0 pixels of its colour"), found.problems


def test_a_region_hidden_under_something_else_is_reported():
    img = draw()
    rows, cols = screen.polygon_pixels(VIEW, REGIONS[3][1], SHAPE)      # Postbox
    img[rows[: len(rows) * 2 // 3], cols[: len(rows) * 2 // 3]] = 200
    found = screen.check_screenshot(img, REGIONS, ROBOTS)
    assert [p.split(":")[0] for p in found.problems] == ["region Postbox"], found.problems
