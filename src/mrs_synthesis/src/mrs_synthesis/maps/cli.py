"""`python -m mrs_synthesis.maps`: commands on maps with regions.

    python -m mrs_synthesis.maps draw maps/home.yaml -o home.png [--robot-radius 0.2]
    python -m mrs_synthesis.maps check maps/home.yaml
    python -m mrs_synthesis.maps build workshop.layout.yaml [-o DIR]

`draw` writes a PNG of the map, its regions and their adjacency; `check` loads and checks
the map and its regions and prints the adjacency; `build` writes the map_server map and
the regions file of a layout (walls and regions as text, `maps.layout`), then checks them.
Errors print one line, exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ..errors import MrsError, internal_error
from .world import load_world


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m mrs_synthesis.maps",
                                     description="maps with regions")
    sub = parser.add_subparsers(dest="command", required=True)
    draw = sub.add_parser("draw", help="draw a map with its regions and adjacency to a PNG")
    draw.add_argument("map", help="a map_server YAML file (regions beside it) or a regions file")
    draw.add_argument("-o", "--output", required=True, help="the PNG to write")
    draw.add_argument("--robot-radius", type=float, help="override the regions file's [m]")
    check = sub.add_parser("check", help="check a map's regions and print their adjacency")
    check.add_argument("map")
    check.add_argument("--robot-radius", type=float)
    build = sub.add_parser("build", help="write the map and regions file of a layout file")
    build.add_argument("map", metavar="layout", help="a NAME.layout.yaml file")
    build.add_argument("-o", "--output", help="the folder to write into (default: beside it)")
    args = parser.parse_args(argv)
    try:
        if args.command == "build":
            from .layout import build as build_layout
            args.map = build_layout(args.map, args.output)
            print(args.map)
        occupancy, regions = load_world(args.map, robot_radius=getattr(args, "robot_radius", None))
        if args.command == "draw":
            from .draw import draw_map
            draw_map(occupancy, regions, args.output)
            print(args.output)
        else:
            for region in regions.regions:
                print(f"{region.name}: {', '.join(sorted(regions.adjacency[region.name]))}")
    except MrsError as exc:
        print(exc, file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"{getattr(exc, 'filename', None) or getattr(args, 'output', args.map)}: error: "
              f"{exc.strerror or exc}", file=sys.stderr)
        return 2
    except Exception as exc:
        print(internal_error(exc, f"reading {args.map}"), file=sys.stderr)
        return 2
    return 0
