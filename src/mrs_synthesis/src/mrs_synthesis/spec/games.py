"""The GR(1) game of one robot of a .mrs file (docs/language.md "The specification language").

Inputs: the robot's env declarations in order, then the other robots' locations it
mentions (``R2.Yard``, Boolean inputs). Outputs: its actions, then the bits of its location
``loc`` (when it moves; values are the map's regions in file order, least significant bit
first), then the variables the rewrites to GR(1) add. Each region name is a derived
proposition (`Game.defines`) over the bits. Added automatically:

- ``topology``: the location is a valid encoding initially and always, and the robot moves
  only to an adjacent region or stays (``G(Yard -> X(Yard || Gate))``);
- ``mutex``: at most one of the mentioned locations of each other robot holds, initially
  and always (exactly one when all its regions are mentioned).

A game depends on the other robots only through the names of their propositions.

That is the synchronous semantics of the paper (``semantics="sync"``): a move between
regions is one step. Under ``semantics="fastslow"`` motion takes time: the location is a
commanded region (output) and a sensed one (inputs), with the assumptions of
`spec.motion`, which also says how region names are read.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..game import Conjunct, IntVar
from ..gr1 import sort_into_game
from ..logic.formula import Implies, Next, Var, conj, disj, neg
from . import motion

if TYPE_CHECKING:
    from ..errors import Source
    from ..game import Game
    from ..logic.formula import Formula
    from ..maps.regions import RegionMap
    from .model import Robot

LOCATION = "loc"


def location_var(region_names: Sequence[str]) -> IntVar:
    """The system `IntVar` of a robot's region over `region_names`."""
    nbits = max(1, (len(region_names) - 1).bit_length())
    return IntVar(LOCATION, [f"{LOCATION}@{i}" for i in range(nbits)], list(region_names), "sys")


def build_game(robot: Robot, region_map: RegionMap | None, source: Source,
               semantics: str = "sync") -> Game:
    """The `Game` of `robot` (a resolved `model.Robot`) under `semantics` (``sync`` or
    ``fastslow``); raises `SpecErrors`."""
    if semantics == "fastslow":
        return _fastslow_game(robot, region_map, source)
    inputs = list(robot.declared_inputs)
    inputs += [q for q in robot.remote_inputs if q not in inputs]
    outputs = list(robot.actions)
    int_vars: list[IntVar] = []
    defines: dict[str, Formula] = {}
    loc = None
    if robot.mobile:
        loc = location_var(region_map.names)  # type: ignore[union-attr]  # a mobile robot has a map
        outputs += loc.bits
        int_vars.append(loc)
        defines = {name: loc.value_formula(i) for i, name in enumerate(loc.values)}
    game = sort_into_game(robot.name, inputs, outputs, robot.assumptions, robot.guarantees,
                          source=source, defines=defines, int_vars=int_vars,
                          visible_inputs=list(inputs), visible_outputs=list(robot.actions))
    if loc is not None:
        _add_topology(game, loc, region_map)  # type: ignore[arg-type]  # as loc
    if region_map is not None:
        _add_mutex(game, region_map.names)
    return game


def _add_topology(game: Game, loc: IntVar, region_map: RegionMap) -> None:
    name, regions = game.name, loc.values
    n = len(regions)
    if n < 2 ** len(loc.bits):
        valid, valid_next = _valid_encoding(loc, n, False), _valid_encoding(loc, n, True)
        text = f"{name} is in one of its {n} regions"
        game.sys_init.append(Conjunct(valid, None, text, "topology"))
        game.sys_safety.append(Conjunct(valid_next, None, text, "topology"))
    order = {r: i for i, r in enumerate(regions)}
    for region in regions:
        adjacent = sorted(region_map.adjacency[region], key=order.__getitem__)
        targets = [region] + adjacent
        formula = Implies(Var(region), disj(Next(Var(t)) for t in targets))
        where = ", ".join(adjacent) if adjacent else "nowhere"
        text = f"{name} moves from {region} only to {where} or stays"
        game.sys_safety.append(Conjunct(formula, None, text, "topology"))


def _valid_encoding(loc: IntVar, n: int, primed: bool) -> Formula:
    """"loc has one of the values 0..n-1", as the shorter of a disjunction of the valid
    values and the negation of a disjunction of the invalid ones."""
    valid = range(n)
    invalid = range(n, 2 ** len(loc.bits))
    if len(invalid) < len(valid):
        return neg(disj(loc.value_formula(i, primed) for i in invalid))
    return disj(loc.value_formula(i, primed) for i in valid)


def _add_mutex(game: Game, region_names: Sequence[str]) -> None:
    regions = set(region_names)
    by_robot: dict[str, list[str]] = {}
    for name in game.inputs:
        owner, _, prop = name.partition(".")
        if prop in regions:
            by_robot.setdefault(owner, []).append(name)
    for owner, names in by_robot.items():
        at_most_one = conj(neg(conj(Var(a), Var(b)))
                           for i, a in enumerate(names) for b in names[i + 1:])
        exactly = len(names) == len(regions)
        formula = conj(at_most_one, disj(Var(a) for a in names)) if exactly else at_most_one
        if formula == conj():
            continue
        text = (f"{owner} is in {'exactly' if exactly else 'at most'} one of "
                + ", ".join(names))
        game.env_init.append(Conjunct(formula, None, text, "mutex"))
        game.env_safety.append(Conjunct(Next(formula), None, text, "mutex"))


def _fastslow_game(robot: Robot, region_map: RegionMap | None, source: Source) -> Game:
    """The fast/slow game of `robot` (`spec.motion`)."""
    region_names = list(region_map.names) if region_map is not None else []
    regions = set(region_names)
    remote = [q for q in robot.remote_inputs if q.split(".", 1)[1] in regions]
    sensed = command = None
    own: list[str] = []
    if robot.mobile:
        sensed, command = motion.sensed_var(region_names), motion.command_var(region_names)
        own = region_names
    reader = motion.Reader(own, remote, sensed, command)
    assumptions, guarantees = motion.read_items(reader, robot.assumptions, robot.guarantees)
    declared = [q for q in robot.declared_inputs if q not in remote]
    readings = [r for q in remote for r in (q, q + motion.CERTAIN) if r in reader.used]
    inputs = declared + [q for q in robot.remote_inputs if q not in remote and q not in declared]
    visible = inputs + readings
    inputs = visible + (sensed.bits + [motion.INSIDE] if sensed else [])
    outputs = list(robot.actions) + (command.bits if command else [])
    int_vars = [sensed, command] if sensed else []
    defines = motion.region_defines(sensed, command) if sensed else {}  # type: ignore[arg-type]  # both or neither
    game = sort_into_game(robot.name, inputs, outputs, assumptions, guarantees, source=source,
                          defines=defines, int_vars=int_vars, visible_inputs=visible,  # type: ignore[arg-type]  # both or neither of sensed, command
                          visible_outputs=list(robot.actions))
    game.semantics = "fastslow"
    if sensed is not None:
        motion.add_motion(game, sensed, command, region_map)  # type: ignore[arg-type]  # a mobile robot has a map
    if region_map is not None:
        motion.add_remote_mutex(game, reader.used, region_names)
    return game
