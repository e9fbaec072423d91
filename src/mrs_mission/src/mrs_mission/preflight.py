"""Checks of a mission before synthesis: does the specification fit the scenario?

`check_mission(spec, scenario)` -> (problems, notes): every disagreement between a loaded
.mrs specification (`mrs_synthesis.spec.MrsSpec`) and a scenario
(`mrs_sim_bridge.scenario.Scenario`), each one sentence. Problems: a robot of the spec
that the scenario does not place, different maps, a sensor of the spec that the scenario
does not provide, an effect of an action the robot does not have, a start pose in no
region, a start region that the robot's initial conditions do not allow. Notes (the
mission can run): a robot of the scenario that the spec does not control (it stands in
the world as an obstacle), a sensor the scenario provides that the spec does not read.
The runner prints them all and exits 2 on a problem, before it synthesizes anything (a
synthesis and a team check take seconds to minutes; these checks take milliseconds).

`team_cache_key(spec, automata, init)` and `TeamCache` keep the team check's verdict with
the fingerprint of the automata it was computed on (`mrs_mission.synth.fingerprint` of each
game and the sha256 of each automaton file), so that a re-run with nothing changed
reuses it.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Mapping
from typing import TYPE_CHECKING

from mrs_synthesis.errors import did_you_mean

if TYPE_CHECKING:
    from mrs_sim_bridge.scenario import Scenario
    from mrs_synthesis.game import Game
    from mrs_synthesis.spec.model import MrsSpec, Robot

TEAM_CACHE = "team_check.json"
TEAM_FORMAT = "mrs-mission-team-check/1"


def check_mission(spec: MrsSpec, scenario: Scenario) -> tuple[list[str], list[str]]:
    """(problems, notes) of `spec` against `scenario`, as sentences (module docstring)."""
    problems: list[str] = []
    notes: list[str] = []
    spec_robots = [r.name for r in spec.robots]
    scen_robots = [r.name for r in scenario.robots]
    for name in spec_robots:
        if name not in scen_robots:
            problems.append(f"robot {name} of the specification has no entry under robots in the "
                            f"scenario{did_you_mean(name, scen_robots)} (the scenario's robots: "
                            f"{', '.join(scen_robots) or 'none'})")
    for name in scen_robots:
        if name not in spec_robots:
            notes.append(f"robot {name} of the scenario is no robot of the specification"
                            f"{did_you_mean(name, spec_robots)} (the specification's robots: "
                            f"{', '.join(spec_robots)})")
    map_problems = _map_problems(spec, scenario)
    problems += map_problems
    for robot in spec.robots:
        if robot.name in scen_robots:
            missing, extra = _sensor_problems(robot, scenario)
            problems += missing
            notes += extra
            if not map_problems:        # start regions mean something on the same map only
                problems += _start_problems(spec, robot, scenario)
    for effect in scenario.effects:
        actor = next((r for r in spec.robots if r.name == effect.robot), None)
        if actor is not None and effect.action not in actor.actions:
            problems.append(f"effects ({effect.key}): {effect.robot} has no action "
                            f"`{effect.action}` in the specification"
                            f"{did_you_mean(effect.action, actor.actions)} (its actions: "
                            f"{', '.join(actor.actions) or 'none'})")
    return problems, notes


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def _map_problems(spec: MrsSpec, scenario: Scenario) -> list[str]:
    if spec.map_path is None:
        if any(r.mobile for r in spec.robots):
            return ["the specification names no map, but its robots move"]
        return []
    if not _same_file(spec.map_path, scenario.map_path):
        return [f"the specification's map is {spec.map_path}, the scenario's is "
                f"{scenario.map_path}: the robots would run on another map than the one they "
                "were synthesized for"]
    if scenario.regions is None and spec.regions is not None:
        return [f"the scenario names no regions file, the specification's map has regions "
                f"({', '.join(spec.regions.names)})"]
    return []


def _sensor_problems(robot: Robot, scenario: Scenario) -> tuple[list[str], list[str]]:
    out: list[str] = []
    extra: list[str] = []
    provided = [s.name for s in scenario.sensors_of(robot.name)]
    for name in robot.sensors:
        if name not in provided:
            out.append(f"sensor `{name}` of robot {robot.name} is not under sensors in the "
                       f"scenario{did_you_mean(name, provided)} (its sensors there: "
                       f"{', '.join(provided) or 'none'})")
    for name in provided:
        if name not in robot.sensors:
            extra.append(f"the scenario's sensor `{name}` of robot {robot.name} is not an input of "
                       f"{robot.name} in the specification{did_you_mean(name, robot.sensors)} "
                       f"(its sensors: {', '.join(robot.sensors) or 'none'})")
    return out, extra


def _start_problems(spec: MrsSpec, robot: Robot, scenario: Scenario) -> list[str]:
    pose = next(r.pose for r in scenario.robots if r.name == robot.name)
    if scenario.regions is None or not robot.mobile:
        return []
    x, y = pose[0], pose[1]
    region = scenario.regions.region_at(x, y)
    if region is None:
        return [f"robot {robot.name} starts at ({x:g}, {y:g}), in no region of "
                f"{scenario.regions_path}"]
    allowed = allowed_start_regions(robot.game)
    if allowed is not None and region not in allowed:
        return [f"robot {robot.name} starts in {region} at ({x:g}, {y:g}), but its initial "
                f"conditions allow only {', '.join(allowed) or 'no region'}"]
    return []


def allowed_start_regions(game: Game) -> list[str] | None:
    """The regions in which `game`'s robot may start: those where some state satisfies
    both initial conditions (the robotics initial semantics starts a robot where it
    stands). None for a robot without regions."""
    from mrs_synthesis.bdd import Backend
    from mrs_synthesis.bdd.encoding import SymbolicGame, primed, variable_order
    # sync: the location `loc` (an output); fast/slow: the sensed region (an input)
    owner = "env" if getattr(game, "semantics", "sync") == "fastslow" else "sys"
    var = next((v for v in game.int_vars if v.owner == owner), None)
    if var is None:
        return None
    backend = Backend(None, reordering=False)
    sg = SymbolicGame(game, backend)
    for name in variable_order(game):
        sg.bdd.declare(name, primed(name))
    init = sg.conjunction(game.env_init) & sg.conjunction(game.sys_init)
    return [region for i, region in enumerate(var.values)
            if init & sg.formula_bdd(var.value_formula(i)) != sg.bdd.false]


# --- the team check's cache ---------------------------------------------------------------

def team_cache_key(spec: MrsSpec, automata: Mapping[str, str], init: str) -> str:
    """The fingerprint of what a team check depends on: each robot's game (its
    `synth.fingerprint`) and the bytes of its automaton file."""
    from .synth import file_sha256, fingerprint
    h = hashlib.sha256()
    for game in spec.games:
        path = automata.get(game.name, "")
        digest = file_sha256(path) if path and os.path.isfile(path) else "-"
        for item in (TEAM_FORMAT, game.name, fingerprint(game, init), digest):
            h.update(str(item).encode())
            h.update(b"\0")
    return h.hexdigest()


class TeamCache:
    """The last team check's verdict in `folder/team_check.json`: {key, ok, report}."""

    def __init__(self, folder: str) -> None:
        self.path = os.path.join(folder, TEAM_CACHE)

    def get(self, key: str) -> tuple[bool, str] | None:
        """(ok, report) recorded for `key`, else None (no file, another key, unreadable)."""
        try:
            with open(self.path, encoding="utf-8") as f:
                data = json.load(f)
        except (OSError, ValueError):
            return None
        if not (isinstance(data, dict) and data.get("format") == TEAM_FORMAT
                and data.get("key") == key and isinstance(data.get("ok"), bool)
                and isinstance(data.get("report"), str)):
            return None
        return data["ok"], data["report"]

    def put(self, key: str, ok: bool, report: str) -> None:
        """Record the verdict (written to a temporary file, then renamed)."""
        tmp = f"{self.path}.tmp{os.getpid()}"
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump({"format": TEAM_FORMAT, "key": key, "ok": ok, "report": report}, f, indent=1)
            f.write("\n")
        os.replace(tmp, self.path)
