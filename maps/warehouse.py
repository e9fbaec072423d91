#!/usr/bin/env python3
"""Writes a warehouse for a fleet of N robots: its map, regions, specification and scenario.

    python maps/warehouse.py N [--layout pairs|chain] [-o DIR]

writes into DIR (default `out/fleet/NAME`) `NAME.yaml` + `NAME.pgm` (a map_server map:
254 free, 0 wall, the first image row the top), `NAME.regions.yaml`, `NAME.mrs` and
`NAME.scenario.yaml` (docs/maps.md "Maps and regions", "The specification language",
"Scenarios"), NAME being `warehouseN` (pairs) or `warehouseN_chain`; the same arguments
always give the same bytes.

Every robot Rk (k = 1..N) waits in its bay `Bayk`, fetches the pallets that arrive in its
rack `Rackk` and brings them to its dock `Dockk`; the way to its rack crosses an aisle it
shares with a neighbour. Robots share an aisle by the grant pattern of docs/language.md "Motion
under fast/slow semantics": the aisle's owner grants it (`Grant`) only while it is out of
it (and out of the rack or dock behind it), keeps the grant while it is needed and grants
whenever asked; the other robot asks (`Need`) and enters only while granted.

- `pairs` (the default): robots 2i-1 and 2i share `Lanei`, between their bays; both racks
  are at its north end, a wall between them; each dock is the south end of its robot's
  bay. R2i owns the lane, R2i-1 asks for it (an odd last robot has a lane of its own).
  Each robot reads only its partner, so every assumption about another robot is settled
  on a sub-team of two and the team check grows linearly with N.
- `chain`: aisles `Aisle1..AisleN+1` alternate with the bays; Rk owns Aislek (its dock is
  its south end) and asks R(k+1) for Aislek+1 (its rack is the north end). Each robot
  reads both neighbours: every robot's cone of influence is the whole fleet, and since a
  robot's strategy may ignore its guarantees once a free neighbour breaks one of its
  liveness assumptions, sub-teams grow to the whole chain (docs/missions.md "Fleets").
"""

import argparse
import math
import os
import sys
from dataclasses import dataclass, field

from mrs_synthesis.maps import layout as map_layout

RESOLUTION = 0.05   # [m/cell]
WALL = 0.1          # wall thickness [m]
BAY = 3.0           # width of a bay [m]
AISLE = 3.0         # width of a lane (pairs) [m]
NARROW = 2.0        # width of an aisle (chain) [m]
HEIGHT = 10.0       # depth of the warehouse, north to south [m]
END = 2.0           # depth of a rack (north end) and of a chain dock (south end) [m]
DOCK = 3.0          # depth of a pairs dock (south end of its bay) [m]
DOOR = 1.4          # width of a doorway [m]
ROBOT_RADIUS = 0.2  # [m]
LAYOUTS = ("pairs", "chain")
DURATION = 300.0    # [s] of simulated time over which pallets arrive
MAX_REGIONS = 256   # what a regions file may hold


class UsageError(Exception):
    """A bad command line: one line, exit status 2."""


@dataclass
class Robot:
    """Robot k of a plan: its regions, the aisle it asks for and the one it grants."""
    k: int
    bay: str
    dock: str
    rack: str
    part: list                  # the regions it may be in
    pose: tuple                 # (x, y, yaw) [m, m, rad]
    pallet: tuple               # (x, y) [m] where its pallets appear
    borrows: tuple = None       # (aisle, owner robot) it asks for
    owns: tuple = None          # (aisle, asking robot, regions it grants only out of)


@dataclass
class Plan:
    name: str
    n: int
    layout: str
    size: tuple                 # (width, height) [m]
    walls: list = field(default_factory=list)     # [(x0, y0, x1, y1)] [m]
    regions: list = field(default_factory=list)   # [(name, polygon)], file order
    robots: list = field(default_factory=list)


def rect(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def region_count(n, layout):
    return 3 * n + (n + 1) // 2 if layout == "pairs" else 4 * n + 1


def max_robots(layout):
    n = 1
    while region_count(n + 1, layout) <= MAX_REGIONS:
        n += 1
    return n


def check_n(n, layout="pairs"):
    """N as an int, or a UsageError naming the bad value."""
    if layout not in LAYOUTS:
        raise UsageError(f"unknown layout {layout!r}; layouts: {', '.join(LAYOUTS)}")
    try:
        value = int(str(n), 10)
    except ValueError:
        raise UsageError(f"N must be a whole number of robots, got {str(n)!r}") from None
    top = max_robots(layout)
    if not 1 <= value <= top:
        raise UsageError(f"N must be between 1 and {top} robots for the {layout} layout (a "
                         f"regions file holds at most {MAX_REGIONS} regions), got {value}")
    return value


def _door_wall(x, y0, y1, door_mid):
    """A wall along x from y0 to y1 with a doorway centred at door_mid."""
    t = WALL
    return [(x - t / 2, y0, x + t / 2, door_mid - DOOR / 2),
            (x - t / 2, door_mid + DOOR / 2, x + t / 2, y1)]


def _border(width, height):
    t = WALL
    return [(0, 0, width, t), (0, height - t, width, height), (0, 0, t, height),
            (width - t, 0, width, height)]


def plan_pairs(n):
    """Blocks of [bay of R2i-1 | Lanei | bay of R2i], a wall between blocks."""
    p = Plan(f"warehouse{n}", n, "pairs", (0.0, HEIGHT))
    door = DOCK + (HEIGHT - DOCK) / 2
    bays, docks, lanes, racks, x = [], [], [], [], 0.0
    for i in range(1, (n + 1) // 2 + 1):
        left, right = 2 * i - 1, 2 * i
        lane = f"Lane{i}"
        lx = x + BAY                            # the lane's west side
        columns = [(left, x)] + ([(right, lx + AISLE)] if right <= n else [])
        lanes.append((lane, rect(lx, 0.0, lx + AISLE, HEIGHT - END)))
        p.walls += _door_wall(lx, 0.0, HEIGHT, door)
        if right <= n:
            p.walls += _door_wall(lx + AISLE, 0.0, HEIGHT, door)
            p.walls.append((lx + AISLE / 2 - WALL / 2, HEIGHT - END, lx + AISLE / 2 + WALL / 2,
                            HEIGHT))            # between the two racks
            halves = {left: (lx, lx + AISLE / 2), right: (lx + AISLE / 2, lx + AISLE)}
        else:
            halves = {left: (lx, lx + AISLE)}
        for k, bx in columns:
            bays.append((f"Bay{k}", rect(bx, DOCK, bx + BAY, HEIGHT)))
            docks.append((f"Dock{k}", rect(bx, 0.0, bx + BAY, DOCK)))
            r0, r1 = halves[k]
            racks.append((f"Rack{k}", rect(r0, HEIGHT - END, r1, HEIGHT)))
            robot = Robot(k, f"Bay{k}", f"Dock{k}", f"Rack{k}",
                          [f"Bay{k}", f"Dock{k}", lane, f"Rack{k}"],
                          (bx + BAY / 2, door, math.pi / 2), ((r0 + r1) / 2, HEIGHT - END / 2))
            if k == left and right <= n:
                robot.borrows = (lane, f"R{right}")
            elif k == right:
                robot.owns = (lane, f"R{left}", [lane, f"Rack{k}"])
            p.robots.append(robot)
        x = lx + AISLE + (BAY if right <= n else 0.0)
        if i < (n + 1) // 2:
            p.walls.append((x - WALL / 2, 0.0, x + WALL / 2, HEIGHT))   # between blocks
    p.size = (x, HEIGHT)
    p.walls = _border(x, HEIGHT) + p.walls
    p.regions = bays + docks + lanes + racks      # each in robot order
    return p


def plan_chain(n):
    """[Aisle1 | Bay1 | Aisle2 | Bay2 | ... | BayN | AisleN+1]; Dockk is the south end of
    Aislek, Rackk the north end of Aislek+1."""
    width = NARROW * (n + 1) + BAY * n
    p = Plan(f"warehouse{n}_chain", n, "chain", (width, HEIGHT))
    door = HEIGHT / 2

    def aisle_x(j):
        x0 = (j - 1) * (NARROW + BAY)
        return x0, x0 + NARROW

    bays, docks, aisles, racks = [], [], [], []
    for j in range(1, n + 2):
        a0, a1 = aisle_x(j)
        aisles.append((f"Aisle{j}", rect(a0, END, a1, HEIGHT - END)))
    for k in range(1, n + 1):
        b0, b1 = aisle_x(k)[1], aisle_x(k + 1)[0]
        bays.append((f"Bay{k}", rect(b0, 0.0, b1, HEIGHT)))
        docks.append((f"Dock{k}", rect(aisle_x(k)[0], 0.0, aisle_x(k)[1], END)))
        r0, r1 = aisle_x(k + 1)
        racks.append((f"Rack{k}", rect(r0, HEIGHT - END, r1, HEIGHT)))
        p.walls += _door_wall(b0, 0.0, HEIGHT, door) + _door_wall(b1, 0.0, HEIGHT, door)
        robot = Robot(k, f"Bay{k}", f"Dock{k}", f"Rack{k}",
                      [f"Bay{k}", f"Dock{k}", f"Aisle{k}", f"Aisle{k + 1}", f"Rack{k}"],
                      ((b0 + b1) / 2, door, math.pi / 2), ((r0 + r1) / 2, HEIGHT - END / 2))
        if k < n:
            robot.borrows = (f"Aisle{k + 1}", f"R{k + 1}")
        if k > 1:
            robot.owns = (f"Aisle{k}", f"R{k - 1}", [f"Aisle{k}", f"Dock{k}"])
        p.robots.append(robot)
    p.walls = _border(width, HEIGHT) + p.walls + [
        (0, HEIGHT - END, NARROW, HEIGHT),                    # no rack north of Aisle1
        (aisle_x(n + 1)[0], 0, width, END)]                   # no dock south of AisleN+1
    p.regions = bays + docks + aisles + racks
    return p


def plan(n, layout="pairs"):
    """The `Plan` of the warehouse of n robots."""
    n = check_n(n, layout)
    return plan_pairs(n) if layout == "pairs" else plan_chain(n)


def _num(x):
    return f"{round(float(x), 4):g}" if float(x) != int(x) else f"{float(x):.1f}"


def map_files(p):
    """{file name: bytes} of the map_server map and the regions file
    (`mrs_synthesis.maps.layout` writes them, as it writes a layout's)."""
    header = (f"# Regions of {p.name}.yaml ({p.n} robots, {p.layout} layout), written by "
              "maps/warehouse.py.")
    return {f"{p.name}.pgm": map_layout.pgm(p.size, RESOLUTION, p.walls),
            f"{p.name}.yaml": map_layout.map_yaml(p.name, RESOLUTION).encode(),
            f"{p.name}.regions.yaml": map_layout.regions_yaml(p.name, header, p.regions,
                                                              ROBOT_RADIUS, _num).encode()}


def _lines(items, width=44):
    """Formula lines `    CODE  // COMMENT`, the comments aligned."""
    return [f"    {code}".ljust(width) + f" // {note}" if note else f"    {code}"
            for code, note in items]


def robot_spec(r):
    """The `main Rk { ... }` block of a `Robot`."""
    env, sys_ = ["Pallet"], ["Pick", "Drop"]
    asm = [("!Pallet;", ""),
           ("G(Pallet && !Pick -> X Pallet);", "a pallet waits until picked"),
           ("GF(!Pallet || !Pick);", "picking does not take for ever")]
    init = [r.bay + ";", "!Pick;", "!Drop;"]
    gar = [(f"G(Pick -> {r.rack} && Pallet);", ""),
           ("G(Pick && X Pallet -> X Pick);", "pick till the rack is empty"),
           (f"G(Pallet -> F({r.rack} && Pick));", ""),
           (f"G(Pick -> F({r.dock} && Drop));", "and bring it to the dock"),
           (f"G(Drop -> {r.dock});", ""),
           (f"G({' || '.join(r.part)});", "its part of the warehouse"),
           (f"GF {r.bay};", "")]
    if r.owns:
        aisle, asker, out = r.owns
        env.append(f"{asker}.Need")
        sys_.append("Grant")
        init.append("!Grant;")
        asm += [(f"!{asker}.Need; !{asker}.{aisle};", ""),
                (f"G(!Grant -> X !{asker}.{aisle});", f"{asker} waits for the grant"),
                (f"GF(!{asker}.Need || !Grant);", "and moves on when granted")]
        gar += [(f"G(Grant -> {' && '.join('!' + x for x in out)});",
                 f"grant only out of {aisle}"),
                (f"G(Grant && X {asker}.Need -> X Grant);", "for as long as it is needed"),
                (f"G({asker}.Need -> F Grant);", "and whenever asked"),
                (f"G(X {asker}.{aisle} -> X !{aisle});", f"never in {aisle} with {asker}")]
    if r.borrows:
        aisle, owner = r.borrows
        env.append(f"{owner}.Grant")
        sys_.append("Need")
        init.append("!Need;")
        asm += [(f"!{owner}.Grant;", ""),
                (f"G({owner}.Grant && Need -> X {owner}.Grant);", "a grant lasts while needed"),
                (f"GF(!Need || {owner}.Grant);", "and comes when asked")]
        gar += [(f"G(X {aisle} -> X {owner}.Grant && X Need);", f"enter {aisle} only granted"),
                ("GF !Need;", "and give it back")]
    gar.insert(0, (" ".join(init), "at home, idle"))
    body = [f"main R{r.k} {{", f"  env {{ {'; '.join(env)}; }}", f"  sys {{ {'; '.join(sys_)}; }}",
            "  asm {", *_lines(asm), "  }", "  gar {", *_lines(gar), "  }", "}"]
    return "\n".join(body) + "\n"


def spec_text(p):
    """The .mrs specification of the fleet of a plan (next to its map)."""
    if p.layout == "pairs":
        how = ["// Robots 2i-1 and 2i share Lanei: R2i owns it and grants it, R2i-1 asks for it;",
               "// both racks are at the lane's north end."]
    else:
        how = ["// Rk owns Aislek (its dock is its south end) and grants it to R(k-1); it asks",
               "// R(k+1) for Aislek+1 (its rack is its north end)."]
    head = [f"// A fleet of {p.n} robot(s) in {p.name}.yaml, written by maps/warehouse.py "
            f"{p.n} --layout {p.layout}.",
            "// Rk waits in Bayk, fetches the pallets that arrive in Rackk and brings them",
            "// to Dockk. An aisle's owner grants it only while it is out of it, for as long",
            "// as it is needed and whenever asked; the other robot enters it only while",
            "// granted (README, \"Motion under fast/slow semantics\").", *how,
            "// Realizable per robot under both semantics; written for the robotics initial",
            "// semantics (`--init robotics`).", f'map "{p.name}.yaml";', ""]
    return "\n".join(head) + "\n" + "\n".join(robot_spec(r) for r in p.robots)


def pallet_times(k, n):
    """[s] at which pallets appear in Rack k: the first within the first minute, staggered
    across the fleet, then every 120 s until DURATION."""
    first = 5.0 + 50.0 * (k - 1) / n
    return [round(first + 120.0 * i, 1) for i in range(int((DURATION - first) // 120.0) + 1)]


def scenario_text(p):
    """The scenario: each robot starts in its bay facing north; pallets arrive in each
    rack; the sensor `Pallet` sees a waiting pallet in the robot's rack, `Pick` takes it
    there and `Drop` leaves it in the robot's dock."""
    lines = [f"# The world of {p.name}.mrs, written by maps/warehouse.py {p.n} --layout "
             f"{p.layout}.",
             f"# Run it: rosrun mrs_mission run_mission {p.name}.mrs --scenario "
             f"{p.name}.scenario.yaml --until-done",
             f"description: {p.n} robot(s) fetch pallets from their racks to their docks "
             f"({p.layout} layout)", f"regions: {p.name}.regions.yaml", "seed: 1", "robots:"]
    for r in p.robots:
        x, y, yaw = r.pose
        lines.append(f"  R{r.k}: {{pose: [{_num(x)}, {_num(y)}, {yaw:.4f}]}}")
    lines.append("objects:")
    for r in p.robots:
        x, y = r.pallet
        for i, t in enumerate(pallet_times(r.k, p.n)):
            lines.append(f"  - {{id: pallet{r.k}_{i + 1}, type: pallet, appear_at: {t}, "
                         f"position: [{_num(x)}, {_num(y)}], tag: waiting}}")
    lines.append("sensors:")
    for r in p.robots:
        lines.append(f"  - {{robot: R{r.k}, name: Pallet, object: {{type: pallet, "
                     f"region: {r.rack}, tag: waiting}}}}")
    lines.append("effects:")
    for r in p.robots:
        lines += [f"  - {{robot: R{r.k}, action: Pick, do: pick, robot_in: {r.rack},",
                  f"     object: {{type: pallet, region: {r.rack}, tag: waiting}}, set_tag: "
                  "picked, event: picked}",
                  f"  - {{robot: R{r.k}, action: Drop, do: drop, robot_in: {r.dock},",
                  "     object: {type: pallet, held: self}, set_tag: delivered, event: delivered}"]
    return "\n".join(lines) + "\n"


def files(n, layout="pairs"):
    """{file name: bytes} of every file of the fleet of n robots."""
    p = plan(n, layout)
    out = map_files(p)
    out[f"{p.name}.mrs"] = spec_text(p).encode()
    out[f"{p.name}.scenario.yaml"] = scenario_text(p).encode()
    return out


def write(n, out_dir=None, layout="pairs"):
    """Writes the files of `files(n, layout)` into out_dir (default out/fleet/NAME, made
    if missing); returns {kind: path} with kinds map, regions, image, spec, scenario."""
    data = files(n, layout)
    name = plan(n, layout).name
    out_dir = out_dir or os.path.join("out", "fleet", name)
    os.makedirs(out_dir, exist_ok=True)
    kinds = {".yaml": "map", ".regions.yaml": "regions", ".pgm": "image", ".mrs": "spec",
             ".scenario.yaml": "scenario"}
    paths = {}
    for file_name, content in data.items():
        path = os.path.join(out_dir, file_name)
        with open(path, "wb") as f:
            f.write(content)
        paths[kinds[file_name[len(name):]]] = path
    return paths


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def main(argv=None):
    p = _Parser(prog="maps/warehouse.py", description=__doc__.split("\n\n")[0])
    p.add_argument("n", metavar="N", help="number of robots")
    p.add_argument("--layout", default="pairs", help="pairs (default) or chain")
    p.add_argument("-o", "--out", metavar="DIR", help="output folder (default out/fleet/NAME)")
    try:
        args = p.parse_args(argv)
        for path in write(check_n(args.n, args.layout), args.out, args.layout).values():
            print(path)
    except UsageError as e:
        print(f"maps/warehouse.py: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"maps/warehouse.py: error: {e.filename or ''}: {e.strerror}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
