"""One robot of a team check: its game, its automaton indexed for stepping, its assumptions
sorted into those about its sensors alone and those about other robots.

An assumption *mentions another robot* when its formula (or, for a formula a rewrite to
GR(1) turned into a monitor, any conjunct made from it) reads a proposition ``Rk.p`` of
another robot of the team. The others are the *sensor assumptions*: they mention only the
robot's own sensors, actions, region and monitor variables, and they are what constrains
the environment (the sensors) in the composed team.

Under fast/slow semantics the region a robot is sensed in and whether it is inside it are
inputs too, which the environment changes as the robot moves: they are sensors here (the
bits of the game's ``loc`` variable and ``loc@inside``), constrained by the motion
assumptions of the encoding, which mention no other robot. Another robot reads a
fast/slow robot's region as the executors do: ``R1.P`` when R1 may be in P (sensed in it
or commanded to it), ``R1.P@in`` when it certainly is (both).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Collection, Iterable, Mapping
from typing import TYPE_CHECKING, Any

from ..automaton import INSIDE
from ..errors import FileError, MrsError
from ..logic.formula import And, Const, Iff, Implies, Next, Not, Or, Var, Xor, variables
from ..strategy.props import visible

if TYPE_CHECKING:
    from ..game import Conjunct, Game, IntVar
    from ..logic.formula import Formula

Valuation = dict[str, bool]
# f(now, nxt) of a compiled formula (nxt None for an initial condition, without X)
Test = Callable[[Mapping[str, bool], "Mapping[str, bool] | None"], bool]

CERTAIN = "@in"

_PARTS = {"env_init": "initial", "env_safety": "safety", "env_justice": "justice"}


def compile_formula(formula: Formula) -> Test:
    """A function ``f(now, nxt) -> bool`` evaluating `formula` (Boolean connectives and X)."""
    def expr(node: Any, step: int) -> str:
        t = type(node)
        if t is Var:
            return f"{'now' if step == 0 else 'nxt'}[{node.name!r}]"
        if t is Const:
            return "True" if node.value else "False"
        if t is Next:
            if step:
                raise MrsError(f"cannot evaluate X X in {node}")
            return expr(node.arg, 1)
        if t is Not:
            return f"(not {expr(node.arg, step)})"
        if t in (And, Or):
            op = " and " if t is And else " or "
            return "(" + op.join(expr(a, step) for a in node.args) + ")"
        if t is Implies:
            return f"((not {expr(node.left, step)}) or {expr(node.right, step)})"
        if t in (Iff, Xor):
            op = "==" if t is Iff else "!="
            return f"(bool({expr(node.left, step)}) {op} bool({expr(node.right, step)}))"
        raise MrsError(f"cannot evaluate {t.__name__} on a step")
    return eval(f"lambda now, nxt: {expr(formula, 0)}", {})  # noqa: S307 - our own AST


class Assumption:
    """One environment conjunct of a robot: `kind` initial, safety or justice; `mixed` when
    it mentions another robot; `about` the robots it mentions (for a monitor conjunct, those
    the formula it was made from mentions); `test(now, nxt)` evaluates it on a step."""

    def __init__(self, kind: str, conjunct: Conjunct, mixed: bool,
                 about: Iterable[str] = frozenset()) -> None:
        self.kind = kind
        self.conjunct = conjunct
        self.mixed = mixed
        self.about = frozenset(about)
        self.test = compile_formula(conjunct.formula)

    @property
    def location(self) -> str:
        return self.conjunct.where()

    @property
    def text(self) -> str:
        return self.conjunct.text


class Member:
    """A robot of the team: `game`, the automaton dict, and what stepping it needs.

    `remote[i]` is ``(robot, prop)`` for the i-th of `remote_inputs` (the inputs naming
    another robot's proposition); `sensors` are the other inputs. `succ[s]` maps
    ``(sensor values, remote values)`` to the successor of state s; `allowed[s]` lists the
    sensor values the sensor safety assumptions allow after s.
    """

    def __init__(self, game: Game, automaton: dict[str, Any], team_names: Collection[str],
                 origin: str = "<automaton>", present: Collection[str] | None = None) -> None:
        self.name = game.name
        self.game = game
        self.automaton = automaton
        self.origin = origin
        _check_matches(game, automaton, origin)
        self.inputs = list(automaton["inputs"])
        self.outputs = list(automaton["outputs"])
        aux = set(automaton.get("auxiliary", []))
        self.actions = [o for o in self.outputs if o not in aux]
        self.regions = list(automaton["regions"])
        self.states = automaton["states"]
        self.initial = list(automaton["initial"])
        self.sensed = game.sensed_var()           # fast/slow: the location is an input
        self.command = game.region_var() if self.sensed is not None else None
        self.remote_inputs: list[str] = []
        self.remote: list[tuple[str, str]] = []
        self.sensors: list[str] = []
        self.free: list[str] = []
        for name in self.inputs:
            robot, _, prop = name.partition(".")
            if prop and robot in team_names and robot != self.name:
                if present is None or robot in present:
                    self.remote_inputs.append(name)
                    self.remote.append((robot, prop))
                else:
                    self.free.append(name)
            else:
                self.sensors.append(name)
        if self.sensed is not None:
            self.sensors += list(self.sensed.bits) + [INSIDE]
        own = len(self.sensors)
        self.sensors += self.free
        self.state_inputs = [self._inputs(s) for s in self.states]
        self.reads = sorted({r for r, _ in self.remote})
        self.freed = sorted({name.partition(".")[0] for name in self.free})
        self.assumptions = _assumptions(game, set(self.remote_inputs) | set(self.free),
                                        set(team_names) - {self.name})
        self.values = [self._valuation(s) for s in self.states]
        self.succ = [self._successors(s) for s in self.states]
        self.remote_of = [tuple(s[n] for n in self.remote_inputs) for s in self.state_inputs]
        self._sensor_safety = [a for a in self.assumptions if a.kind == "safety" and not a.mixed]
        self.sensor_choices = [tuple(v) for v in itertools.product((False, True),
                                                                   repeat=len(self.sensors))]
        free_choices = [tuple(v) for v in itertools.product((False, True), repeat=len(self.free))]
        # what the sensor safety assumptions read now: states that agree on it allow the
        # same sensor values (a fast/slow robot's many states share few such valuations)
        reads = sorted(set().union(set(), *(variables(a.conjunct.formula)[0]
                                           for a in self._sensor_safety)))
        memo: dict[tuple[bool | None, ...], list[tuple[bool, ...]]] = {}
        self.allowed: list[list[tuple[bool, ...]]] = []
        for i in range(len(self.states)):
            key = tuple(self.values[i].get(n) for n in reads)
            if key not in memo:
                memo[key] = [v + f for v in self._allowed(i, own) for f in free_choices]
            self.allowed.append(memo[key])

    def of(self, kind: str, mixed: bool) -> list[Assumption]:
        """The assumptions of `kind` that mention another robot (`mixed`) or only sensors."""
        return [a for a in self.assumptions if a.kind == kind and a.mixed == mixed]

    def prop(self, state: int, prop: str) -> bool:
        """The value robot's proposition `prop` has in state number `state` (as others read it)."""
        s = self.states[state]
        if prop in s["outputs"]:
            return s["outputs"][prop]
        if prop in s["inputs"]:
            return s["inputs"][prop]
        goto = s.get("goto", s["region"])
        if prop.endswith(CERTAIN) and prop[:-len(CERTAIN)] in self.regions:
            region = prop[:-len(CERTAIN)]
            return s["region"] == region and goto == region
        if prop in self.regions:
            return prop in (s["region"], goto)
        raise MrsError(f"robot {self.name} has no proposition {prop!r}; it has "
                       + ", ".join(self.outputs + self.inputs + self.regions))

    def stale(self, state: int, remote: tuple[bool, ...]) -> int:
        """A mask with bit i set when remote input i as the others publish it differs from
        the value `state` read."""
        mine = self.remote_of[state]
        return sum(1 << i for i, (a, b) in enumerate(zip(mine, remote)) if a != b)

    def next_inputs(self, sensors: Iterable[bool], remote: Iterable[bool]) -> Valuation:
        """The input valuation {name: bool} made of sensor values and remote values."""
        d = dict(zip(self.sensors, sensors))
        d.update(zip(self.remote_inputs, remote))
        if self.sensed is not None:
            d.update(_region_props(self.sensed, d))
        return d

    def label(self, state: int) -> str:
        """``R1 3 Yard Pick,Patrol``: state id, region (if it moves; fast/slow: the sensed
        region, ``>`` and the commanded one when they differ), the actions set."""
        s = self.states[state]
        acts = ",".join(a for a in self.actions if s["outputs"][a]) or "-"
        where = f" {s['region']}" if s["region"] is not None else ""
        if self.sensed is not None and s["goto"] != s["region"]:
            where += f">{s['goto']}"
        return f"{self.name} {state}{where} {acts}"

    def _inputs(self, s: dict[str, Any]) -> Valuation:
        """The state's input values, the bits of a fast/slow robot's location included."""
        if self.sensed is None:
            return s["inputs"]
        v = dict(s["inputs"])
        v.update(_bits(self.sensed, s["region"]))
        v[INSIDE] = bool(s["inside"])
        return v

    def _valuation(self, s: dict[str, Any]) -> Valuation:
        v = dict(self._inputs(s))
        v.update(s["outputs"])
        if self.sensed is not None:
            v.update(_region_props(self.sensed, v))
            v.update(_bits(self.command, s["goto"]))  # type: ignore[arg-type]  # set with sensed
            v.update(_region_props(self.command, v))  # type: ignore[arg-type]
            return v
        var = self.game.region_var()
        if var is not None and s["region"] is not None:
            for name in var.values:
                v[name] = name == s["region"]
            v.update(_bits(var, s["region"]))
        return v

    def _successors(self, s: dict[str, Any]) -> dict[tuple[tuple[bool, ...], tuple[bool, ...]], int]:
        out: dict[tuple[tuple[bool, ...], tuple[bool, ...]], int] = {}
        for t in s["successors"]:
            ins = self.state_inputs[t]
            key = (tuple(ins[n] for n in self.sensors), tuple(ins[n] for n in self.remote_inputs))
            out[key] = t
        return out

    def _allowed(self, i: int, own: int) -> list[tuple[bool, ...]]:
        """The values of the robot's own sensors (the first `own` of `sensors`, freed
        inputs of robots outside the product aside) its sensor safety assumptions allow
        after state i; the freed inputs are unconstrained (they mention another robot)."""
        now = self.values[i]
        ok: list[tuple[bool, ...]] = []
        for v in itertools.product((False, True), repeat=own):
            nxt = dict(zip(self.sensors[:own], v))
            if self.sensed is not None:
                nxt.update(_region_props(self.sensed, nxt))
            if all(a.test(now, nxt) for a in self._sensor_safety):
                ok.append(v)
        return ok


def _bits(var: IntVar, value: str) -> Valuation:
    """{bit: bool} of the `IntVar` `var` holding the value named `value`."""
    k = var.values.index(value)
    return {bit: bool(k >> i & 1) for i, bit in enumerate(var.bits)}


def _region_props(var: IntVar, values: Mapping[str, bool]) -> Valuation:
    """{``Yard@loc``: bool, ...} of the `IntVar` `var` from its bits in `values`."""
    k = sum(1 << i for i, bit in enumerate(var.bits) if values[bit])
    names = _prop_names(var.name, tuple(var.values))
    out = dict.fromkeys(names, False)
    if k < len(names):
        out[names[k]] = True
    return out


@functools.lru_cache(maxsize=1024)
def _prop_names(name: str, values: tuple[str, ...]) -> tuple[str, ...]:
    """(``Yard@loc``, ...): formatted once per variable, not at every call (a robot's
    set-up evaluates its sensed region for every region of the map, many times)."""
    return tuple(f"{r}@{name}" for r in values)


def _assumptions(game: Game, remote: set[str], others: Collection[str]) -> list[Assumption]:
    """The environment conjuncts of `game` as `Assumption`s, each marked mixed or not, with
    the robots of `others` it mentions. `remote` are the inputs naming another robot."""
    span_about: dict[object, set[str]] = {}
    for _, conjuncts in game.parts():
        for c in conjuncts:
            if c.span is not None:
                span_about.setdefault(c.span, set()).update(_about(game, c.formula, remote))
    out: list[Assumption] = []
    for part, kind in _PARTS.items():
        for c in getattr(game, part):
            about = _about(game, c.formula, remote)
            if c.origin.startswith("rewrite") and c.span in span_about:
                about |= span_about[c.span]
            out.append(Assumption(kind, c, bool(about), about & set(others)))
    return out


def _about(game: Game, formula: Formula, remote: set[str]) -> set[str]:
    """The robots whose propositions (among the inputs `remote`) `formula` reads."""
    now, nxt = variables(game.expand(formula))
    return {name.partition(".")[0] for name in (now | nxt) & remote}


def _check_matches(game: Game, automaton: dict[str, Any], origin: str) -> None:
    want_in, want_out = visible(game, "inputs"), visible(game, "outputs")
    if automaton.get("robot") != game.name:
        raise FileError(origin, f"this is the automaton of robot {automaton.get('robot')}, "
                        f"not of {game.name}")
    theirs = automaton.get("semantics", "sync")
    if theirs != game.semantics and (game.region_var() is not None or theirs == "fastslow"
                                     and automaton.get("regions")):
        raise FileError(origin, f"{game.name}'s automaton was synthesized under {theirs} "
                        f"semantics, the spec is read under {game.semantics} semantics")
    if list(automaton["inputs"]) != want_in:
        raise FileError(origin, f"{game.name}'s automaton reads {automaton['inputs']}, "
                        f"the spec's {game.name} reads {want_in}")
    if list(automaton["outputs"]) != want_out:
        raise FileError(origin, f"{game.name}'s automaton writes {automaton['outputs']}, "
                        f"the spec's {game.name} writes {want_out}")
