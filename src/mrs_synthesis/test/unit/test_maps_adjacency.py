"""Adjacency of regions from polygons and free space, and the region checks (overlap, all
wall, unreachable), each error naming the region, on small maps drawn here."""

import numpy as np
import pytest
import yaml
from PIL import Image

from mrs_synthesis.errors import FileError
from mrs_synthesis.maps.adjacency import compute_adjacency, configuration_space
from mrs_synthesis.maps.occupancy import load_map
from mrs_synthesis.maps.regions import load_regions
from mrs_synthesis.maps.world import load_world

RES = 0.1  # [m/cell]


def rect(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def write_world(tmp_path, size, walls, regions, radius=None, unknown=()):
    """A map of `size` (w, h) [m] with wall rectangles and its regions file; returns the
    map's path. Outside the walls everything is free; `unknown` rectangles are grey."""
    w, h = size
    grid = np.full((round(h / RES), round(w / RES)), 254, dtype=np.uint8)   # row 0 = bottom
    for value, boxes in ((0, walls), (205, unknown)):
        for x0, y0, x1, y1 in boxes:
            grid[round(y0 / RES):round(y1 / RES), round(x0 / RES):round(x1 / RES)] = value
    Image.fromarray(np.flipud(grid), mode="L").save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text(f"image: m.pgm\nresolution: {RES}\norigin: [0, 0, 0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    doc = {"map": "m.yaml", "regions": [{"name": n, "polygon": p} for n, p in regions]}
    if radius is not None:
        doc["robot_radius"] = radius
    (tmp_path / "m.regions.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "m.yaml"


def border(w, h):
    return [(0, 0, w, 0.1), (0, h - 0.1, w, h), (0, 0, 0.1, h), (w - 0.1, 0, w, h)]


def two_rooms(door):
    """Rooms A (x < 2) and B (x > 2), 2 m high, with a door of `door` [m] in the wall."""
    y0 = 1.0 - door / 2
    walls = border(4, 2) + [(2.0, 0, 2.1, y0), (2.0, y0 + door, 2.1, 2)]
    return walls, [("A", rect(0, 0, 2, 2)), ("B", rect(2, 0, 4, 2))]


def adjacency(tmp_path, size, walls, regions, radius=0.2):
    path = write_world(tmp_path, size, walls, regions, radius)
    return compute_adjacency(load_map(path), load_regions(tmp_path / "m.regions.yaml"))


def test_rooms_with_a_door_wider_than_the_robot_are_adjacent(tmp_path):
    walls, regions = two_rooms(door=1.0)
    assert adjacency(tmp_path, (4, 2), walls, regions) == {"A": {"B"}, "B": {"A"}}


def test_a_door_narrower_than_the_robot_separates_them(tmp_path):
    walls, regions = two_rooms(door=0.3)
    assert adjacency(tmp_path, (4, 2), walls, regions) == {"A": set(), "B": set()}


def test_robot_radius_decides_whether_the_disc_passes(tmp_path):
    walls, regions = two_rooms(door=1.0)
    path = write_world(tmp_path, (4, 2), walls, regions, radius=0.6)
    occupancy, rmap = load_map(path), load_regions(tmp_path / "m.regions.yaml")
    assert rmap.robot_radius == 0.6
    assert compute_adjacency(occupancy, rmap) == {"A": set(), "B": set()}
    assert compute_adjacency(occupancy, rmap, robot_radius=0.3) == {"A": {"B"}, "B": {"A"}}


def test_a_third_region_in_between_is_not_passed_through(tmp_path):
    walls = border(6, 2)
    regions = [("A", rect(0, 0, 2, 2)), ("C", rect(2, 0, 4, 2)), ("B", rect(4, 0, 6, 2))]
    got = adjacency(tmp_path, (6, 2), walls, regions)
    assert got == {"A": {"C"}, "C": {"A", "B"}, "B": {"C"}}, got


def test_unnamed_free_space_connects_the_regions_it_touches(tmp_path):
    # a corridor (y < 1) that is no region, three rooms above it with doors onto it
    walls = border(6, 3) + [(0, 1.0, 0.5, 1.1), (1.5, 1.0, 2.5, 1.1), (3.5, 1.0, 4.5, 1.1),
                            (5.5, 1.0, 6, 1.1), (2.0, 1.1, 2.1, 3), (4.0, 1.1, 4.1, 3)]
    regions = [("A", rect(0, 1, 2, 3)), ("B", rect(2, 1, 4, 3)), ("D", rect(4, 1, 6, 3))]
    got = adjacency(tmp_path, (6, 3), walls, regions)
    assert got == {"A": {"B", "D"}, "B": {"A", "D"}, "D": {"A", "B"}}, got


def test_configuration_space_keeps_the_radius_from_walls_and_unknown(tmp_path):
    path = write_world(tmp_path, (2, 1), [], [("A", rect(0, 0, 2, 1))], unknown=[(1.5, 0, 2, 1)])
    cspace = configuration_space(load_map(path), 0.2)
    xs = np.nonzero(cspace.any(axis=0))[0]
    # free x from 0 to 1.5 m; a centre needs 0.2 m + half a cell to the nearest blocked cell
    assert (xs.min(), xs.max()) == (2, 12), (xs.min(), xs.max())


@pytest.mark.parametrize("walls, regions, fragment", [
    (border(4, 2), [("A", rect(0, 0, 2.5, 2)), ("B", rect(2, 0, 4, 2))],
     "regions 'A' and 'B' overlap (about 1 m^2 around (2.2"),
    (border(4, 2) + [(3, 0, 4, 2)], [("A", rect(0, 0, 3, 2)), ("Wall", rect(3.1, 0.5, 3.9, 1.5))],
     "region 'Wall' is all wall: none of its 80 cells is free"),
    (border(4, 2) + [(3, 0, 3.1, 2), (3.4, 0, 4, 2)],
     [("A", rect(0, 0, 3, 2)), ("Slit", rect(3.1, 0, 3.4, 2))],
     "no robot can reach region 'Slit': a disc of radius 0.2 m fits nowhere in it"),
    (border(4, 2), [("A", rect(0, 0, 4, 2)), ("Away", rect(10, 10, 11, 11))],
     "region 'Away' covers no cell of the map"),
    (border(6, 2) + [(3.9, 0, 4.0, 2)], [("A", rect(0, 0, 2, 2)), ("B", rect(2, 0, 3.9, 2)),
                                         ("Closed", rect(4, 0, 6, 2))],
     "no robot can reach region 'Closed': it is adjacent to no other region (robot radius "
     "0.2 m)"),
])
def test_bad_regions_are_one_line_errors_naming_the_region(tmp_path, walls, regions, fragment):
    size = (6, 2) if any(n == "Closed" for n, _ in regions) else (4, 2)
    write_world(tmp_path, size, walls, regions)
    with pytest.raises(FileError) as info:
        load_world(tmp_path / "m.yaml")
    message = str(info.value)
    assert message.startswith(f"{tmp_path / 'm.regions.yaml'}: error: "), message
    assert fragment in message and "\n" not in message, message


def test_regions_sharing_an_edge_do_not_overlap(tmp_path):
    walls, regions = two_rooms(door=1.0)
    write_world(tmp_path, (4, 2), walls, regions)
    occupancy, rmap = load_world(tmp_path / "m.yaml")
    assert rmap.adjacency == {"A": {"B"}, "B": {"A"}} and occupancy.width == 40


def test_load_world_from_the_regions_file_too(tmp_path):
    walls, regions = two_rooms(door=1.0)
    write_world(tmp_path, (4, 2), walls, regions)
    occupancy, rmap = load_world(tmp_path / "m.regions.yaml")
    assert rmap.robot_radius == 0.2 and rmap.adjacency == {"A": {"B"}, "B": {"A"}}
    assert occupancy.path == str(tmp_path / "m.yaml")
    with pytest.raises(FileError) as info:
        load_world(tmp_path / "m.regions.yaml", robot_radius=0.6)
    assert "region 'A': it is adjacent to no other region (robot radius 0.6 m)" in str(info.value)


@pytest.mark.parametrize("extra, fragment", [
    ("robot_radius: -1\n", "'robot_radius' must be a positive number of metres, got -1"),
    ("robot_radius: fast\n", "'robot_radius' must be a positive number of metres"),
    ("radius: 1\n", "unknown key 'radius'; valid keys: map, robot_radius, regions"),
])
def test_regions_file_keys_are_checked(tmp_path, extra, fragment):
    (tmp_path / "r.regions.yaml").write_text(
        "map: m.yaml\n" + extra + "regions: [{name: A, polygon: [[0, 0], [1, 0], [1, 1]]}]\n")
    with pytest.raises(FileError) as info:
        load_regions(tmp_path / "r.regions.yaml")
    assert fragment in str(info.value), str(info.value)
