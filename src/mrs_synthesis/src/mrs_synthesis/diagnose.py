"""Why a GR(1) game is unrealizable, in words a user can act on, with a minimal core.

    diagnosis = diagnose(game, init="default")
    print(diagnosis)               # the full text (what `synthesize` and the mission runner print)
    diagnosis.kind                 # "initial", "safety", "justice" (or "realizable")
    diagnosis.core                 # [CoreMember]: the guarantees of a minimal unrealizable core

The minimal unrealizable core is found by deletion, the classic way to shrink an
unsatisfiable set to an irreducible one, applied to GR(1) guarantees as in Cimatti,
Roveri, Schuppan, Tchaltsev, "Diagnostic information for realizability", VMCAI 2008 (and
Könighofer, Hofferek, Bloem, "Debugging formal specifications using simple
counterstrategies", FMCAD 2009): start from all of the robot's guarantees, drop each in
turn and keep it dropped when the rest is still
unrealizable (every assumption is kept). The result is irreducible: removing any one of
its members makes the game realizable. A guarantee is one user formula: the conjuncts a
rewrite made from it (monitor variables and their parts share its position) go and stay
together; conjuncts that belong to no guarantee (the map's topology, the other robots'
region exclusivity, the monitors of rewritten assumptions, range constraints) are kept.

The reason is found on the core, from the simplest to the most general:

- ``initial``: the initial guarantees cannot be met at all (default semantics: some input
  the initial assumptions allow has no output satisfying the initial guarantees);
- ``safety``: the game without any justice guarantee is still lost: the environment,
  keeping its assumptions, can force a safety guarantee to fail or leave the system no
  legal move;
- ``justice``: only the justice guarantees of the core make it lost: the environment can
  keep the system from meeting one of them infinitely often (named).

Each check is a solve of a smaller game (`solver.solve`); the number of solves is about
the number of guarantees. With ``analyze=True`` the diagnosis ends with the section of
`mrs_synthesis.analysis` for the whole game: well-separation, a weakened safety
assumption that would make the robot realizable, vacuity.
"""

from __future__ import annotations

import copy
import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from .automaton import INSIDE
from .bdd.encoding import balanced_and, encode
from .counterrun import counter_run
from .solver import is_realizable, solve

if TYPE_CHECKING:
    from .counterrun import CounterRun
    from .game import Conjunct, Game
    from .solver import Solution

Kept = list[tuple[str, "Conjunct"]]      # (part, conjunct) of no guarantee: in every game
Verdicts = Callable[[Sequence["CoreMember"]], bool]

# Guarantees are the conjuncts of these origins; every other conjunct stays in every game.
GUARANTEE_ORIGINS = ("spec", "rewrite")
SYS_PARTS = ("sys_init", "sys_safety", "sys_justice")
# A core member's text is cut to this many characters (slugsin lines can be very long).
MAX_TEXT = 160


@dataclass
class CoreMember:
    """One guarantee of the core: where it is written, its text, its conjuncts [(part, Conjunct)]."""

    where: str
    text: str
    conjuncts: list[tuple[str, Conjunct]]

    def parts(self) -> list[str]:
        return sorted({part for part, _ in self.conjuncts}, key=SYS_PARTS.index)

    def __str__(self) -> str:
        text = self.text if len(self.text) <= MAX_TEXT else self.text[:MAX_TEXT - 3] + "..."
        return f"{self.where}: {text}"


@dataclass
class Diagnosis:
    """The result of `diagnose`; `str()` is the text for the user."""

    robot: str
    init: str
    kind: str
    reason: str
    core: list[CoreMember] = field(default_factory=list)
    guarantees: int = 0
    assumptions: int = 0
    witness: str = ""
    counter_run: str = ""
    analysis: list[str] = field(default_factory=list)
    stats: dict[str, Any] = field(default_factory=dict)

    @property
    def realizable(self) -> bool:
        return self.kind == "realizable"

    def __str__(self) -> str:
        if self.realizable:
            return f"{self.robot}: REALIZABLE ({self.init} semantics): nothing to diagnose"
        lines = [f"{self.robot}: UNREALIZABLE ({self.init} semantics): {self.reason}"]
        if self.witness:
            lines.append(f"  {self.witness}")
        kept = (f"all {self.assumptions} assumption{'s' if self.assumptions != 1 else ''} kept"
                if self.assumptions else "there are no assumptions")
        if self.core:
            lines.append(f"  Minimal unrealizable core: {len(self.core)} of {self.guarantees} "
                         f"guarantee{'s' if self.guarantees != 1 else ''} ({kept}; without any one "
                         "of them the rest is realizable):")
            lines += [f"    {m}" for m in self.core]
        else:
            lines.append(f"  Unrealizable without any guarantee ({kept}): the assumptions and the "
                         "constraints added for the map leave the robot no way to play.")
        if self.counter_run:
            lines.append("  How the environment wins:")
            lines += ["    " + line for line in self.counter_run.splitlines()]
        if self.analysis:
            lines.append("  Analysis:")
            lines += ["    " + line for line in self.analysis]
        return "\n".join(lines)


def guarantee_groups(game: Game) -> tuple[list[CoreMember], Kept]:
    """The user's guarantees of `game` as `CoreMember`s in source order, and the list of
    (part, Conjunct) that belong to none (kept in every game)."""
    groups: dict[tuple[str, object], CoreMember] = {}
    kept: Kept = []
    for part in SYS_PARTS:
        for c in getattr(game, part):
            if c.origin not in GUARANTEE_ORIGINS:
                kept.append((part, c))
                continue
            key = (c.where(), c.text) if c.span is not None else ("", id(c))
            if key not in groups:
                groups[key] = CoreMember(c.where(), c.text, [])
            groups[key].conjuncts.append((part, c))

    def position(member: CoreMember) -> tuple[int, str, int, int]:
        span = member.conjuncts[0][1].span
        return (0, span.path, span.line, span.col) if span is not None else (1, "", 0, 0)

    return sorted(groups.values(), key=position), kept


def restricted_game(game: Game, members: Sequence[CoreMember], kept: Kept) -> Game:
    """`game` with only the guarantees `members` (and the `kept` conjuncts) on the system's side."""
    parts: dict[str, list[Conjunct]] = {p: [] for p in SYS_PARTS}
    chosen = {id(c) for m in members for _, c in m.conjuncts} | {id(c) for _, c in kept}
    for p in SYS_PARTS:
        parts[p] = [c for c in getattr(game, p) if id(c) in chosen]
    return dataclasses.replace(game, **parts, notes=list(game.notes))  # type: ignore[arg-type]  # the sys parts


def minimal_core(game: Game, init: str = "default",
                 stats: dict[str, Any] | None = None) -> list[CoreMember]:
    """A minimal unrealizable core of unrealizable `game` (a list of `CoreMember`), by deletion."""
    members, kept = guarantee_groups(game)
    return _shrink(members, subgame_verdicts(game, kept, init), stats)


def _shrink(members: list[CoreMember], realizable: Verdicts,
            stats: dict[str, Any] | None) -> list[CoreMember]:
    core = list(members)
    solves = 0
    for member in members:
        trial = [m for m in core if m is not member]
        solves += 1
        if not realizable(trial):
            core = trial
    if stats is not None:
        stats["core_solves"] = solves
    return core


def subgame_verdicts(game: Game, kept: Kept, init: str = "default") -> Verdicts:
    """A function telling whether `game` with only the guarantees of a list of `CoreMember`s
    (and the `kept` conjuncts) is realizable under `init` (`solver.is_realizable` of
    `restricted_game`). The game is encoded once and each system conjunct's BDD built
    once; a trial conjoins the chosen ones on that manager (for small games encoding costs
    about ten times the solve)."""
    sg = encode(game)
    own = {id(c): sg.formula_bdd(c.formula) for p in SYS_PARTS for c in getattr(game, p)}
    true = sg.bdd.true

    def realizable(members: Sequence[CoreMember]) -> bool:
        chosen = {id(c) for m in members for _, c in m.conjuncts} | {id(c) for _, c in kept}
        parts = {p: [own[id(c)] for c in getattr(game, p) if id(c) in chosen] for p in SYS_PARTS}
        trial = copy.copy(sg)
        trial.sys_init = balanced_and(parts["sys_init"], true)
        trial.sys_safety = balanced_and(parts["sys_safety"], true)
        trial.sys_justice = parts["sys_justice"] or [true]
        return solve(trial, init=init, early=True).realizable

    return realizable


def diagnose(game: Game, init: str = "default", analyze: bool = False) -> Diagnosis:
    """Why `game` is unrealizable under semantics `init`: a `Diagnosis` (kind ``realizable``
    when it is not). `analyze`: add the section of `mrs_synthesis.analysis` (well-separation,
    weakened safety assumptions, vacuity) to an unrealizable game's diagnosis."""
    t0 = time.perf_counter()
    members, kept = guarantee_groups(game)
    assumptions = len(game.env_init) + len(game.env_safety) + len(game.env_justice)
    result = Diagnosis(game.name, init, "realizable", "", guarantees=len(members),
                       assumptions=assumptions)
    realizable = subgame_verdicts(game, kept, init)
    if realizable(members):
        return result
    result.core = _shrink(members, realizable, result.stats)
    core_game = restricted_game(game, result.core, kept)
    result.kind, result.reason, solution = _reason(core_game, init, result.core)
    # the run of a safety reason is played without the justice guarantees (the solution
    # `_reason` found it with): it ends where the robot has no legal move
    if solution is None:
        solution = solve(core_game, init=init)
    result.witness, start = losing_start(solution, init, result.kind)
    if start is not None and result.kind != "initial":
        result.counter_run = describe_run(core_game, counter_run(solution, start))
    if analyze:
        # imported here: the analyses build on this module (its grouping and `show`)
        from .analysis import analyze as analyze_game
        result.analysis = analyze_game(game, init).section_lines(game)
    result.stats["diagnose_s"] = time.perf_counter() - t0
    return result


def _reason(core_game: Game, init: str, core: list[CoreMember]) -> tuple[str, str, Solution | None]:
    """(kind, reason, the lost solution of the game without justice guarantees when the
    kind is safety, else None)."""
    initial_only = dataclasses.replace(core_game, env_safety=[], sys_safety=[], env_justice=[],
                                       sys_justice=[])
    if init == "default" and not is_realizable(initial_only, init=init):
        return "initial", ("the initial guarantees cannot be met: some start the initial "
                           "assumptions allow has no outputs that satisfy them"), None
    # a full solve (not `is_realizable`): a lost one is the counter-run's solution
    no_justice = solve(dataclasses.replace(core_game, sys_justice=[]), init=init)
    if not no_justice.realizable:
        return "safety", ("the safety guarantees cannot be kept forever: keeping every assumption, "
                          "the environment can lead the robot where no move keeps them"), no_justice
    goals = [m for m in core if "sys_justice" in m.parts()]
    named = " or ".join(f"{m.text} ({m.where})" for m in goals) or "its justice guarantees"
    return "justice", ("a justice guarantee cannot be met: keeping every assumption, the environment "
                       f"can stop the robot from satisfying {named} while it keeps the other guarantees "
                       "of the core"), None


def losing_start(solution: Solution, init: str, kind: str) -> tuple[str, dict[str, bool] | None]:
    """A start from which the system loses: (text, values of the current variables, or of
    the inputs only when the system is to choose its outputs); ("", None) if none."""
    sg = solution.symbolic
    game = solution.game
    bdd, ops = sg.bdd, sg.backend
    if init == "default":
        good = sg.sys_init if kind == "initial" else sg.sys_init & solution.winning
        losing = sg.env_init & ~ops.exist(sg.y, good)
        if losing == bdd.false:
            return "", None
        values = bdd.pick(losing, care_vars=sg.x)
        what = "satisfy the initial guarantees." if kind == "initial" else "win."
        if not [v for v in sg.x if v not in game.auxiliary]:
            return "No initial outputs " + what, values
        return (f"For the initial inputs {show(game, values, sg.x)} (which the initial assumptions "
                "allow) no initial outputs " + what), values
    losing = sg.env_init & sg.sys_init & ~solution.winning
    if losing == bdd.false:
        return "", None
    values = bdd.pick(losing, care_vars=sg.x + sg.y)
    return (f"The initial state {show(game, values, sg.x + sg.y)} (which both initial conditions "
            "allow) loses; under robotics semantics every such state must win."), values


def describe_run(game: Game, run: CounterRun) -> str:
    """The lines of a `counterrun.CounterRun`: one step a line, inputs | outputs."""
    lines = ["(a run of the environment's counter-strategy; the robot keeps its safety guarantees "
             "and its outputs where it can; any other answers lose too)"]
    for k, values in enumerate(run.steps):
        inputs = show(game, values, game.inputs)
        if k == len(run.steps) - 1 and run.end == "deadlock":
            lines.append(f"{k}: {inputs} | no outputs keep the safety guarantees of the core")
        else:
            lines.append(f"{k}: {inputs} | {show(game, values, game.outputs)}")
    if run.end == "loop":
        goal = game.sys_justice[run.goal] if game.sys_justice else None  # type: ignore[index]  # a loop has one
        missed = f"{goal.text} ({goal.where()})" if goal is not None else "the justice guarantee"
        lines.append(f"then back to step {run.loop}, forever: every justice assumption holds on the "
                     f"loop and {missed} never does")
    elif run.end == "cut":
        lines.append(f"... (cut after {len(run.steps)} steps)")
    return "\n".join(lines)


def show(game: Game, values: dict[str, bool], names: Sequence[str]) -> str:
    """A valuation as the user wrote the propositions: ``Waste=1, Pick=0, region=Yard``
    (region bits by region name, monitor variables left out). Under fast/slow semantics
    the sensed location reads ``sensed=Yard, inside=1`` and the command ``goto=Gate``."""
    sensed, region = game.sensed_var(), game.region_var()
    located = [(v, label) for v, label in ((sensed, "sensed"), (region, "goto" if sensed else "region"))
               if v is not None]
    hidden = {b for v, _ in located for b in v.bits} | set(game.auxiliary)
    inside = INSIDE if sensed is not None else None
    parts = [f"{v}={int(bool(values[v]))}" for v in names
             if v not in hidden and v != inside and v in values]
    for var, label in located:
        if all(b in values and b in names for b in var.bits):
            code = sum(int(bool(values[b])) << i for i, b in enumerate(var.bits))
            parts.append(f"{label}=" + (var.values[code] if code < len(var.values) else f"#{code}"))
            if var is sensed and inside in values:
                parts.append(f"inside={int(bool(values[inside]))}")
    return ", ".join(parts) or "-"
