"""The recorded run of each robot checked against its specification (runtime verification).

A robot's recorded *steps* are the states its executor entered, in order (/R/props, one
step per new state id), each with the inputs of that automaton state (the executor enters
a state only when the inputs it observed equal them), the actions it published, the
auxiliary outputs of the state (monitor variables of rewrites, which are not published)
and the region the robot was really in when it entered the state (ground truth; the
state's region when there is none). Two consecutive recorded states that are not a
transition of the automaton (a state the executor passed through without publishing it)
are a *gap*: conjuncts over current and next values are not evaluated across it.

Every conjunct of the robot's GR(1) game (`mrs_synthesis.game.Game`) is then evaluated on
the steps with `mrs_synthesis.logic.formula.evaluate`, as GR(1) reads them: an initial
condition on the first step, a safety conjunct on each pair of consecutive steps, a
justice conjunct on each step (with the next one for `X`), where it must hold at least
once; a safety conjunct without `X` is evaluated on every step. The conjuncts of one
source formula (a guarantee and what its rewrite added) are reported together, by its
`path:line:col`; generated ones (topology) by their text.
Assumptions are checked the same way, so a report says which one the world broke.
Under fast/slow semantics the location variables of a step (the sensed region, whether
the robot is inside it, the commanded region) are the automaton state's: this check says
whether the executor followed its automaton; the continuous check (`continuous`) says
whether the formulas held on the ground.

This is finite-trace monitoring of the GR(1) parts (the GR(1) reading of Bloem,
Jobstmann, Piterman, Pnueli, Sa'ar, JCSS 2012; on finite traces in the sense of Bauer,
Leucker, Schallhart, "Runtime verification for LTL and TLTL", ACM TOSEM 20(4), 2011): a
safety verdict "violated" is definite, since no continuation repairs a bad prefix;
"held" means on the recorded steps; justice "held" means at least once, which a finite
run can show but never refute.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from mrs_synthesis.logic.formula import Formula, evaluate, variables

from .analysis import EPS, Timeline

if TYPE_CHECKING:
    from mrs_executor.automaton import Automaton
    from mrs_synthesis.game import Conjunct, Game, IntVar
    from mrs_synthesis.maps.regions import RegionMap

    from .records import Pose, Props

GUARANTEE_PARTS = ("sys_init", "sys_safety", "sys_justice")
ASSUMPTION_PARTS = ("env_init", "env_safety", "env_justice")
KIND = {"sys_init": "initial", "env_init": "initial", "sys_safety": "safety",
        "env_safety": "safety", "sys_justice": "justice", "env_justice": "justice"}


@dataclass(frozen=True)
class Step:
    t: float
    state: int
    values: dict[str, bool]  # every proposition of the game's formulas -> bool
    region: str             # where the robot was (ground truth, else the state's)
    state_region: str
    follows: bool = True    # a transition of the automaton from the step before


@dataclass
class Verdict:
    """One source formula of a robot: held or violated on the recorded steps."""
    robot: str
    location: str
    text: str
    role: str               # "guarantee" or "assumption"
    kinds: list[str] = field(default_factory=list)  # initial / safety / justice of its conjuncts
    checked: int = 0        # evaluations made
    violations: list[tuple[float, str]] = field(default_factory=list)  # [(t, conjunct text)]
    justice_held: int | None = None   # steps on which its justice part held (None: no justice)

    @property
    def verdict(self) -> str:
        if self.violations:
            return "violated"
        if self.justice_held == 0:
            return "never held"
        if not self.checked and self.justice_held is None:
            return "not checked"
        return "held"


def steps(props: Iterable[Props], automaton: Automaton, game: Game,
          truth: Iterable[Pose] = (), regions: RegionMap | None = None) -> list[Step]:
    """The recorded `Step`s of one robot (see the module docstring); `automaton` is the
    checked `mrs_executor.automaton.Automaton` of the robot."""
    by_id = automaton.states
    line = Timeline(truth)
    var = game.region_var()
    sensed = game.sensed_var()
    out: list[Step] = []
    last: int | None = None
    for p in props:
        if p.state < 0 or p.state == last or p.state not in by_id:
            continue
        last = p.state
        q = by_id[p.state]
        values = dict(zip(automaton.inputs, q.inputs))
        values.update(zip(automaton.outputs, q.outputs))
        values.update({k: bool(v) for k, v in p.values.items()})
        state_region = q.region or ""
        region = state_region
        pose = line.at(p.t)
        if pose is not None and regions is not None:
            region = regions.region_at(pose.x, pose.y) or state_region
        if sensed is not None:
            if var is None:
                raise AssertionError("a game with a sensed region has a commanded one")
            region = state_region
            _put_location(values, sensed, state_region)
            _put_location(values, var, q.goto or state_region)
            values["loc@inside"] = bool(q.inside)
        elif var is not None:
            _put_region(values, var, region)
        follows = not out or p.state in by_id[out[-1].state].successors
        out.append(Step(p.t, p.state, values, region, state_region, follows))
    return out


def gaps(run: Sequence[Step]) -> int:
    """How many recorded steps do not follow their predecessor in the automaton."""
    return sum(1 for s in run[1:] if not s.follows)


def _put_region(values: dict[str, bool], var: IntVar, region: str) -> None:
    """The region propositions and the bits of the robot's location variable."""
    for name in var.values:
        values[name] = name == region
    if region in var.values:
        k = var.values.index(region)
        for i, bit in enumerate(var.bits):
            values[bit] = bool(k >> i & 1)


def _put_location(values: dict[str, bool], var: IntVar, region: str) -> None:
    """Fast/slow: ``Yard@loc`` (``Yard@goto``) and the bits of `var` holding `region`."""
    for name in var.values:
        values[f"{name}@{var.name}"] = name == region
    k = var.values.index(region)
    for i, bit in enumerate(var.bits):
        values[bit] = bool(k >> i & 1)


def check(robot: str, game: Game, run: Sequence[Step]) -> list[Verdict]:
    """[Verdict] for every source formula of `game` on the steps `run`, guarantees first."""
    verdicts: dict[tuple[str, str], Verdict] = {}
    for part, conjuncts in game.parts():
        role = "guarantee" if part in GUARANTEE_PARTS else "assumption"
        for c in conjuncts:
            key = (role, c.where() if c.span is not None else c.text)
            v = verdicts.get(key)
            if v is None:
                v = verdicts[key] = Verdict(robot, c.where(), c.text, role)
            if KIND[part] not in v.kinds:
                v.kinds.append(KIND[part])
            _check_conjunct(v, part, c, run)
    return sorted(verdicts.values(), key=lambda v: v.role != "guarantee")


def _check_conjunct(v: Verdict, part: str, c: Conjunct, run: Sequence[Step]) -> None:
    f = c.formula
    if not run:
        return
    if KIND[part] == "initial":
        v.checked += 1
        if not _holds(f, run[0], None):
            v.violations.append((run[0].t, _text(c)))
    elif KIND[part] == "safety" and not variables(f)[1]:
        for a in run:                    # over current values only: every step
            v.checked += 1
            if not _holds(f, a, None):
                v.violations.append((a.t, _text(c)))
    elif KIND[part] == "safety":
        for a, b in zip(run, run[1:]):
            if not b.follows:
                continue
            v.checked += 1
            if not _holds(f, a, b):
                v.violations.append((b.t, _text(c)))
    else:
        nxt = bool(variables(f)[1])
        later: list[Step | None] = [*run[1:], None]
        pairs = [(a, b if b is not None and b.follows else None) for a, b in zip(run, later)]
        held = sum(1 for a, b in pairs if (b is not None or not nxt) and _holds(f, a, b))
        v.justice_held = held if v.justice_held is None else min(v.justice_held, held)


def _holds(f: Formula, a: Step, b: Step | None) -> bool:
    return evaluate(f, a.values, b.values if b is not None else None)


def _text(c: Conjunct) -> str:
    from mrs_synthesis.logic.formula import to_text
    return to_text(c.formula)


def first_violation(verdicts: Iterable[Verdict]) -> tuple[float, Verdict] | None:
    """The earliest violation among `verdicts` as (t, Verdict), or None."""
    best: tuple[float, Verdict] | None = None
    for v in verdicts:
        for t, _ in v.violations:
            if best is None or t < best[0] - EPS:
                best = (t, v)
    return best
