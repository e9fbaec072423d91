"""Synthesis for a mission: one automaton per robot, reused while its game is unchanged.

`synthesize(spec, out_dir)` loads the .mrs file, and for each robot either reuses
`out_dir/<robot>.automaton.json` or solves the robot's GR(1) game again
(`mrs_synthesis.solver.solve`, `mrs_synthesis.strategy.explicit_strategy`). An automaton is
reused when the robot's fingerprint recorded beside it in `out_dir/synthesis.json` equals
the current one: a hash of everything the automaton depends on (the robot's game: its
variables, every conjunct's formula and source position, the map's regions and adjacency
as the game encodes them, the initial semantics and the strategy's preference). Editing a
comment above a robot moves its positions and so synthesizes it again; editing another
robot does not.

A cached automaton is reused only when it is the file that was written (its sha256,
recorded in `synthesis.json`) and the executor's reader accepts it for its robot
(`mrs_executor.automaton.load_automaton`); otherwise the robot is synthesized again and
the log says why. A `synthesis.json` that cannot be read counts as no cache.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from mrs_executor.automaton import load_automaton
from mrs_synthesis.errors import FileError, MrsError
from mrs_synthesis.files import load_json
from mrs_synthesis.logic.formula import to_text

if TYPE_CHECKING:
    from mrs_executor.automaton import Automaton
    from mrs_synthesis.game import Game
    from mrs_synthesis.spec import MrsSpec

STAMP = "synthesis.json"
Entry = dict[str, Any]      # a robot's entry of synthesis.json (parsed JSON when read)


@dataclass(frozen=True)
class RobotSynthesis:
    robot: str
    realizable: bool
    automaton: str          # path of the automaton file ("" when unrealizable)
    reused: bool
    states: int = 0
    seconds: float = 0.0    # [s] solving and strategy (0 when reused)
    diagnosis: str = ""     # why it is unrealizable, for the user


@dataclass(frozen=True)
class Synthesis:
    spec: str
    init: str
    robots: tuple[RobotSynthesis, ...]   # per robot, in the spec's order

    @property
    def realizable(self) -> bool:
        return all(r.realizable for r in self.robots)

    def automata(self) -> dict[str, str]:
        return {r.robot: r.automaton for r in self.robots if r.realizable}

    def lines(self) -> list[str]:
        """One line per robot, ltlsynt style: ``R1: REALIZABLE (reused, 762 states)``."""
        out = []
        for r in self.robots:
            verdict = "REALIZABLE" if r.realizable else "UNREALIZABLE"
            how = "reused" if r.reused else f"{r.seconds:.2f} s"
            extra = f" ({how}, {r.states} states)" if r.realizable else ""
            out.append(f"{r.robot}: {verdict}{extra}")
        return out


def fingerprint(game: Game, init: str) -> str:
    """A hash of what the robot's automaton depends on (see the module docstring)."""
    h = hashlib.sha256()

    def put(*items: object) -> None:
        for item in items:
            h.update(str(item).encode())
            h.update(b"\0")

    from mrs_synthesis.strategy.symbolic import DEFAULT_PREFERENCE, resolve_preference
    # /3: minimized strategies; the preference the strategy is built with
    put("mrs-mission-synthesis/3", init, resolve_preference(DEFAULT_PREFERENCE, game),
        game.semantics, game.name, game.inputs, game.outputs,
        game.visible_inputs, game.visible_outputs, game.auxiliary, game.source)
    for v in game.int_vars:
        put(v.name, v.bits, v.values, v.owner)
    for name in sorted(game.defines):
        put(name, to_text(game.defines[name]))
    for part, conjuncts in game.parts():
        for c in conjuncts:
            put(part, to_text(c.formula), c.where(), c.origin, c.text)
    return h.hexdigest()


def _read_stamp(path: str) -> dict[str, Entry]:
    """robot -> its entry of `synthesis.json` ({} when missing or unreadable)."""
    if not os.path.exists(path):
        return {}
    try:
        data = load_json(path)
    except MrsError:
        return {}
    robots = data.get("robots") if isinstance(data, dict) else None
    if not isinstance(robots, dict):
        return {}
    return {name: entry for name, entry in robots.items() if isinstance(entry, dict)}


def _write_stamp(path: str, spec: str, init: str, entries: Mapping[str, Entry]) -> None:
    import json
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump({"spec": spec, "init": init, "robots": entries}, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def file_sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def cached(entry: Mapping[str, Any], fingerprint_now: str, path: str,
           robot: str) -> tuple[Automaton | None, str]:
    """(the checked `Automaton`, "") when the automaton at `path` may be reused for `robot`,
    else (None, why not) ("" when it simply is not cached for this game)."""
    if entry.get("fingerprint") != fingerprint_now or entry.get("realizable") is not True:
        return None, ""
    if not os.path.isfile(path):
        return None, f"the cached automaton {path} is gone"
    try:
        if entry.get("sha256") != file_sha256(path):
            return None, f"the cached automaton {path} is not the file that was written"
        return load_automaton(path, robot=robot), ""
    except OSError as exc:
        return None, f"the cached automaton {path} cannot be read ({exc.strerror or exc})"
    except MrsError as exc:
        return None, f"the cached automaton is bad ({exc})"


def synthesize(spec_path: str, out_dir: str, init: str = "robotics", force: bool = False,
               map_path: str | None = None, log: Callable[[str], None] | None = None,
               spec: MrsSpec | None = None, semantics: str = "fastslow") -> Synthesis:
    """A `Synthesis` of every robot of `spec_path`, automata in `out_dir`.

    `force` solves every robot again; `log(text)` receives progress lines; `spec`: the
    already loaded specification of `spec_path`, if the caller has it (its semantics
    then wins over `semantics`, ``fastslow`` or ``sync``). Specification errors raise
    `SpecErrors`/`FileError` (MrsError) from the loader.
    """
    if spec is None:
        from mrs_synthesis.spec import load_mrs
        spec = load_mrs(spec_path, map_path=map_path, semantics=semantics)
    os.makedirs(out_dir, exist_ok=True)
    stamp_path = os.path.join(out_dir, STAMP)
    old = {} if force else _read_stamp(stamp_path)
    results: list[RobotSynthesis] = []
    entries: dict[str, Entry] = {}
    for game in spec.games:
        fp = fingerprint(game, init)
        path = os.path.join(out_dir, f"{game.name}.automaton.json")
        automaton, why = cached(old.get(game.name, {}), fp, path, game.name)
        if automaton is not None:
            results.append(RobotSynthesis(game.name, True, path, True, len(automaton.states)))
            entries[game.name] = old[game.name]
            continue
        if log:
            log(f"{game.name}: {why}; synthesizing again" if why else f"{game.name}: synthesizing")
        result = _solve(game, init, path)
        results.append(result)
        entries[game.name] = {"fingerprint": fp, "realizable": result.realizable,
                              "states": result.states}
        if result.realizable:
            entries[game.name]["sha256"] = file_sha256(path)
    try:
        _write_stamp(stamp_path, os.path.abspath(spec_path), init, entries)
    except OSError as exc:
        raise FileError(stamp_path, f"cannot write: {exc.strerror or exc}") from None
    return Synthesis(os.path.abspath(spec_path), init, tuple(results))


def _solve(game: Game, init: str, path: str) -> RobotSynthesis:
    import time

    try:
        from mrs_synthesis.automaton import write_automaton
        from mrs_synthesis.solver import solve
        from mrs_synthesis.strategy import explicit_strategy
    except ImportError as exc:
        if not (exc.name or "").startswith("mrs_synthesis."):
            raise
        raise MrsError(f"synthesis of {game.name} needs {exc.name}, which this installation "
                       "does not have") from None
    t0 = time.perf_counter()
    solution = solve(game, init=init)
    if not solution.realizable:
        if os.path.exists(path):
            os.remove(path)          # never run a stale controller of an unrealizable robot
        return RobotSynthesis(game.name, False, "", False, 0, time.perf_counter() - t0,
                              diagnosis(game, init))
    automaton = explicit_strategy(solution)
    write_automaton(automaton, path)
    return RobotSynthesis(game.name, True, path, False, len(automaton["states"]),
                          time.perf_counter() - t0)


def diagnosis(game: Game, init: str) -> str:
    """Why `game` is unrealizable, as text for the user (`mrs_synthesis.diagnose`: the
    reason, a minimal unrealizable core, a counter-run)."""
    from mrs_synthesis import diagnose
    return str(diagnose.diagnose(game, init=init))
