"""`python -m mrs_synthesis new DIR`: a mission folder that runs at once (docs/tutorial.md).

It writes a map drawn as text (`workshop.layout.yaml`, built into the map_server files
`workshop.yaml`, `workshop.pgm` and `workshop.regions.yaml` by `maps.layout`), a two-robot
specification (`mission.mrs`: a Carrier that brings parts to the Door and calls the Maker
until it takes them, the Maker that works in the Lab and takes them), the world the
simulator plays (`mission.scenario.yaml`: parts arriving at the Carrier) and a README.md
with the commands. Nothing is overwritten: an existing file is an error before anything
is written.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from .errors import FileError

LAYOUT = """\
# The map of this mission, drawn as text: walls are rectangles, regions polygons [m].
# `python -m mrs_synthesis.maps build workshop.layout.yaml` writes workshop.yaml (the
# map_server file), workshop.pgm (its image) and workshop.regions.yaml from it.
size: [12.0, 6.0]                  # width, height [m]; a wall runs all around
resolution: 0.05                   # [m/cell]
robot_radius: 0.2                  # [m]: two regions are adjacent where a robot can pass
walls:
  - [5.95, 0.0, 6.05, 2.2]         # the wall between Lab and Store, below the door
  - [5.95, 3.8, 6.05, 6.0]         # and above it
  - [2.0, 4.5, 3.5, 5.0]           # a workbench in the Lab
regions:
  Lab:   [[0, 0], [6, 0], [6, 2.2], [5.5, 2.2], [5.5, 3.8], [6, 3.8], [6, 6], [0, 6]]
  Door:  [[5.5, 2.2], [6.5, 2.2], [6.5, 3.8], [5.5, 3.8]]
  Store: [[6, 0], [12, 0], [12, 6], [6, 6], [6, 3.8], [6.5, 3.8], [6.5, 2.2], [6, 2.2]]
"""

SPEC = """\
// Two robots in a workshop (workshop.layout.yaml): the Carrier, in the Store, brings each
// part that arrives to the Door and calls the Maker until it has taken it; the Maker
// stays in the Lab and comes to the Door to take a part when called. The Door is where
// they meet, so each keeps out of it while the other is in it or on its way there, and
// each assumes the other does the same (docs/patterns.md, "Share a region").
map "workshop.yaml";

main Maker {
  env { Carrier.Tell; }
  sys { Take; }
  asm {
    !Carrier.Tell; !Carrier.Door;
    G(Door -> X !Carrier.Door);                 // the Carrier keeps out while I am there
    GF !Carrier.Door;                           // and leaves the Door
    G(Carrier.Tell && !Take -> X Carrier.Tell); // it calls until I take the part
    GF(!Carrier.Tell || !Take);                 // and then stops
  }
  gar {
    Lab; !Take;
    GF Lab;                                     // go back to the Lab
    G(Carrier.Tell -> F(Door && Take));         // take every part I am called for
    G(Take -> Door && Carrier.Tell);
    G(Take && X Carrier.Tell && X !Carrier.Door -> X Take);
    G(X Carrier.Door -> X !Door);               // wait while the Carrier is at the Door
  }
}

main Carrier {
  env { Part; Maker.Take; }                     // a part has arrived
  sys { Bring; Tell; }
  asm {
    !Part; !Maker.Take; !Maker.Door;
    G(Part && !Bring -> X Part);                // a part waits until it is brought
    GF(!Part || !Bring);                        // bringing it does not take for ever
    G(Door -> X !Maker.Door);                   // the Maker keeps out while I am there
    GF !Maker.Door;                             // and leaves the Door
  }
  gar {
    Store; !Bring; !Tell;
    G !Lab;                                     // the Carrier never enters the Lab
    G(Part -> F(Door && Bring));                // bring every part to the Door
    G(Bring -> Door && Part);
    G(Bring && X Part && X !Maker.Door -> X Bring);
    G(X Maker.Door -> X !Door);                 // wait while the Maker is at the Door
    G(X Tell <-> Bring || Tell && !X Maker.Take);   // call the Maker till it takes the part
    GF Store;
  }
}
"""

SCENARIO = """\
# The world of mission.mrs: two parts arrive in the Store; the Carrier senses a waiting
# part, Bring puts it down at the Door, and the Maker's Take picks it up there.
# Run it: rosrun mrs_mission run_mission mission.mrs --scenario mission.scenario.yaml
description: a workshop - the Carrier brings parts, the Maker takes them at the Door
regions: workshop.regions.yaml
seed: 1
robots:
  Maker: {pose: [2.0, 2.0, 0.0]}           # in the Lab
  Carrier: {pose: [10.0, 3.0, 3.1416]}     # in the Store, facing the door
objects:
  - {id: part1, type: part, appear_at: 10.0, region: Store, tag: waiting}
  - {id: part2, type: part, appear_at: 80.0, region: Store, tag: waiting}
sensors:
  - {robot: Carrier, name: Part, object: {type: part, tag: waiting}}
effects:
  - {robot: Carrier, action: Bring, do: place, robot_in: Door, to: Door,
     object: {type: part, tag: waiting}, set_tag: brought, event: brought}
  - {robot: Maker, action: Take, do: pick, robot_in: Door, all: true,
     object: {type: part, tag: brought}, set_tag: taken, event: taken}
"""

README = """\
# A mission of two robots

Made by `python -m mrs_synthesis new`. From this folder, with the workspace's `env.sh`
sourced:

    python -m mrs_synthesis.maps build workshop.layout.yaml     # the map, after an edit
    python -m mrs_synthesis.maps draw workshop.yaml -o workshop.png
    python -m mrs_synthesis synthesize mission.mrs -o out --check-team
    rosrun mrs_sim_bridge check_scenario mission.scenario.yaml
    rosrun mrs_mission run_mission mission.mrs --scenario mission.scenario.yaml --duration 150

The mission's bag and report land in `mission_out/` (run_mission prints where). The
tutorial (docs/tutorial.md of the workspace) walks through every file.
"""

FILES = {"workshop.layout.yaml": LAYOUT, "mission.mrs": SPEC,
         "mission.scenario.yaml": SCENARIO, "README.md": README}


def new_mission(folder: str) -> list[str]:
    """Write the mission folder `folder` (created if missing); returns the paths written.
    An existing file of the same name is a `FileError` before anything is written."""
    from .maps.layout import build
    for name in FILES:
        target = os.path.join(folder, name)
        if os.path.exists(target):
            raise FileError(target, "exists already; `new` writes a fresh folder and overwrites nothing")
    os.makedirs(folder, exist_ok=True)
    written: list[str] = []
    for name, text in FILES.items():
        target = os.path.join(folder, name)
        with open(target, "x", encoding="utf-8") as f:
            f.write(text)
        written.append(target)
    map_yaml = build(os.path.join(folder, "workshop.layout.yaml"))
    stem = map_yaml[:-len(".yaml")]
    return written + [map_yaml, stem + ".pgm", stem + ".regions.yaml"]


def main(argv: Sequence[str] | None) -> int:
    """`new DIR`: exit status 0, or 2 with one line on stderr."""
    import argparse
    import sys
    parser = argparse.ArgumentParser(prog="python -m mrs_synthesis new",
                                     description="write a two-robot mission folder that runs at once")
    parser.add_argument("folder", help="the folder to write (created if missing)")
    args = parser.parse_args(argv)
    try:
        for path in new_mission(args.folder):
            print(path)
    except FileError as exc:
        print(exc, file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"{exc.filename or args.folder}: error: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(f"next: cd {args.folder} and follow README.md", file=sys.stderr)
    return 0
