#!/usr/bin/env python3
"""Writes the maps of this directory: `home.*` (after the paper's Fig. 5) and `office.*`.

Each map is a map_server YAML file, a PGM image (254 free, 0 wall; the first image row is
the top of the map) and a regions file. Walls and regions are the data below, in metres.
Run `python maps/generate.py` from the repository root to rewrite them; a unit test checks
that the committed files are what this script writes.
"""

import os
import sys

import yaml

from mrs_synthesis.maps import layout

HERE = os.path.dirname(os.path.abspath(__file__))
RESOLUTION = 0.05  # [m/cell]
WALL = 0.1         # wall thickness [m]


def rect(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def border(width, height):
    t = WALL
    return [(0, 0, width, t), (0, height - t, width, height), (0, 0, t, height),
            (width - t, 0, width, height)]


# --- home: a fenced yard with a gate, a mailbox at the fence, a dustbin outside ---------
HOME = {
    "size": (16.0, 10.0),
    "walls": border(16.0, 10.0) + [
        (7.95, 0.0, 8.05, 4.0), (7.95, 6.0, 8.05, 10.0),   # the fence, the gate between
        (1.0, 6.5, 4.5, 9.5),                               # the house, inside the yard
        (11.0, 4.0, 12.0, 5.0),                             # a tree outside
    ],
    "robot_radius": None,
    "regions": [
        ("Yard", [[0, 0], [8, 0], [8, 4], [7.5, 4], [7.5, 6], [8, 6], [8, 10], [0, 10]]),
        ("Gate", rect(7.5, 4, 8.5, 6)),
        ("Outside", [[8, 0], [14, 0], [14, 2], [16, 2], [16, 10], [10, 10], [10, 8],
                     [8, 8], [8, 6], [8.5, 6], [8.5, 4], [8, 4]]),
        ("Postbox", rect(8, 8, 10, 10)),       # the mailbox at the fence
        ("Dustbin", rect(14, 0, 16, 2)),
    ],
}

# --- office: eight rooms on both sides of a corridor in three parts ---------------------
_DOORS = [(2.0, 3.0), (7.0, 8.0), (12.0, 13.0), (17.0, 18.0)]   # x ranges [m]


def _wall_with_doors(y, doors, width):
    walls, x = [], 0.0
    for d0, d1 in doors:
        walls.append((x, y - WALL / 2, d0, y + WALL / 2))
        x = d1
    walls.append((x, y - WALL / 2, width, y + WALL / 2))
    return walls


OFFICE = {
    "size": (20.0, 12.0),
    "walls": border(20.0, 12.0) + _wall_with_doors(7.0, _DOORS, 20.0)
    + _wall_with_doors(5.0, _DOORS, 20.0) + [
        (x - WALL / 2, y0, x + WALL / 2, y1) for x in (5.0, 10.0, 15.0)
        for y0, y1 in ((7.0, 12.0), (0.0, 5.0))] + [
        (3.5, 9.0, 4.5, 10.0),       # a cabinet in Office1
        (11.0, 9.0, 14.0, 10.0),     # the meeting table
        (6.0, 1.0, 9.0, 1.6),        # shelves in Storage
    ],
    "robot_radius": 0.2,
    "regions": [
        ("Office1", rect(0, 7, 5, 12)), ("Office2", rect(5, 7, 10, 12)),
        ("Meeting", rect(10, 7, 15, 12)), ("Kitchen", rect(15, 7, 20, 12)),
        ("Lab", rect(0, 0, 5, 5)), ("Storage", rect(5, 0, 10, 5)),
        ("PrintRoom", rect(10, 0, 15, 5)), ("Reception", rect(15, 0, 20, 5)),
        ("CorridorWest", rect(0, 5, 6, 7)), ("CorridorMid", rect(6, 5, 14, 7)),
        ("CorridorEast", rect(14, 5, 20, 7)),
    ],
}


def files(name, spec):
    """{file name: bytes} of one map (written by `mrs_synthesis.maps.layout`, as a layout's)."""
    header = f"# Regions of {name}.yaml, written by maps/generate.py."
    regions_yaml = layout.regions_yaml(name, header, spec["regions"], spec["robot_radius"], float)
    yaml.safe_load(regions_yaml)     # it must stay valid YAML
    return {f"{name}.pgm": layout.pgm(spec["size"], RESOLUTION, spec["walls"]),
            f"{name}.yaml": layout.map_yaml(name, RESOLUTION).encode(),
            f"{name}.regions.yaml": regions_yaml.encode()}


MAPS = {"home": HOME, "office": OFFICE}


def main(argv=None):
    out = (argv or sys.argv[1:] or [HERE])[0]
    for name, spec in MAPS.items():
        for file_name, data in files(name, spec).items():
            with open(os.path.join(out, file_name), "wb") as f:
                f.write(data)
            print(os.path.join(out, file_name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
