"""What the analyses share: the user's formulas as members, a game encoded once with
variants of it, sets of states, and runs shown in the user's words.

- `groups`: the conjuncts of some parts of a game grouped into user formulas (one
  `Member` per formula of the `asm` or `gar` section; the conjuncts a rewrite to GR(1)
  made from it stay together), the way `diagnose.guarantee_groups` groups guarantees.
- `Encoded`: a game encoded once (`bdd.encoding.encode`), each conjunct's BDD built once;
  `variant` gives a `SymbolicGame` on the same manager with some assumptions dropped or
  added, or other goals, for the solver (`solver.solve` takes a `SymbolicGame`).
- `Run`: a run as valuations, printed one step a line, ``inputs | outputs``.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..bdd.encoding import balanced_and, fastslow_safety
from ..diagnose import SYS_PARTS, show
from ..game import PARTS

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd, SymbolicGame
    from ..game import Conjunct, Game

Kept = list[tuple[str, "Conjunct"]]     # (part, conjunct) of no user formula: in every variant
State = dict[str, bool]                 # a valuation of the game's variables

ENV_PARTS = ("env_init", "env_safety", "env_justice")
# Conjuncts of these origins belong to no user formula and stay in every variant: the map's
# topology, the other robots' region exclusivity, slugs' ranges, TLSF's enum constraints,
# and (on the system's side) the monitors of rewritten assumptions.
STRUCTURAL = ("topology", "mutex", "range", "enum")
KEPT_ENV = STRUCTURAL
KEPT_SYS = STRUCTURAL + ("rewrite-assumption",)
# A member's text is cut to this many characters (slugsin lines can be very long).
MAX_TEXT = 160
# Runs are cut after this many steps (a screen).
MAX_STEPS = 24


@dataclass
class Member:
    """One user formula: where it is written, its text, its conjuncts [(part, Conjunct)]."""

    where: str
    text: str
    conjuncts: list[tuple[str, Conjunct]]

    def parts(self) -> list[str]:
        return sorted({part for part, _ in self.conjuncts}, key=PARTS.index)

    def short(self) -> str:
        return self.text if len(self.text) <= MAX_TEXT else self.text[:MAX_TEXT - 3] + "..."

    def __str__(self) -> str:
        return f"{self.where}: {self.short()}"


def groups(game: Game, parts: Iterable[str], kept_origins: Sequence[str]) -> tuple[list[Member], Kept]:
    """The formulas of `parts` whose conjuncts have none of `kept_origins`, as `Member`s in
    source order, and the list of (part, Conjunct) that belong to none (kept in every
    variant)."""
    found: dict[tuple[str, object], Member] = {}
    kept: Kept = []
    for part in parts:
        for c in getattr(game, part):
            if c.origin in kept_origins:
                kept.append((part, c))
                continue
            key = (c.where(), c.text) if c.span is not None else ("", id(c))
            if key not in found:
                found[key] = Member(c.where(), c.text, [])
            found[key].conjuncts.append((part, c))

    def position(member: Member) -> tuple[int, str, int, int]:
        span = member.conjuncts[0][1].span
        return (0, span.path, span.line, span.col) if span is not None else (1, "", 0, 0)

    return sorted(found.values(), key=position), kept


def assumption_groups(game: Game) -> tuple[list[Member], Kept]:
    """The user's assumptions of `game` (`Member`s) and the environment conjuncts of no
    assumption (other robots' region exclusivity and the like)."""
    return groups(game, ENV_PARTS, KEPT_ENV)


def guarantee_groups(game: Game) -> tuple[list[Member], Kept]:
    """The user's guarantees of `game` (`Member`s) and the system conjuncts of none (the
    map's topology, monitors of rewritten assumptions), as `diagnose` groups them (which
    counts only the origins ``spec`` and ``rewrite``: the same for every front end's games)."""
    return groups(game, SYS_PARTS, KEPT_SYS)


class Encoded:
    """`game` encoded once, with the BDD of each conjunct; `sg` the full `SymbolicGame`.

    `assumptions`, `guarantees`: the `Member`s of `assumption_groups`, `guarantee_groups`.
    """

    def __init__(self, sg: SymbolicGame) -> None:
        self.sg = sg
        self.game = game = sg.game
        self.assumptions, self.kept_env = assumption_groups(game)
        self.guarantees, self.kept_sys = guarantee_groups(game)
        self._bdds: dict[int, Bdd] = {}

    def bdd(self, conjunct: Conjunct) -> Bdd:
        """The BDD of one conjunct (memoised)."""
        key = id(conjunct)
        if key not in self._bdds:
            self._bdds[key] = self.sg.formula_bdd(conjunct.formula)
        return self._bdds[key]

    def env_parts(self, members: Sequence[Member] | None = None) -> dict[str, list[Bdd]]:
        """{part: [BDD]} of the environment with only the assumption `members` (None: all)
        and the kept conjuncts."""
        chosen = self.assumptions if members is None else members
        ids = {id(c) for m in chosen for _, c in m.conjuncts} | {id(c) for _, c in self.kept_env}
        return {p: [self.bdd(c) for c in getattr(self.game, p) if id(c) in ids] for p in ENV_PARTS}

    def sys_safety_without(self, members: Iterable[Member]) -> Bdd:
        """rho_s without the sys_safety conjuncts of the guarantee `members`."""
        drop = {id(c) for m in members for _, c in m.conjuncts}
        rho = balanced_and([self.bdd(c) for c in self.game.sys_safety if id(c) not in drop],
                           self.sg.bdd.true)
        if self.game.slow_outputs:
            trial = copy.copy(self.sg)
            trial.sys_safety = rho
            rho &= fastslow_safety(trial, self.game.slow_outputs)
        return rho

    def variant(self, members: Sequence[Member] | None = None, env_init: Bdd = None, env_safety: Bdd = None,
                sys_init: Bdd = None, sys_safety: Bdd = None,
                sys_justice: Iterable[Bdd] | None = None) -> SymbolicGame:
        """A `SymbolicGame` on the same manager: the assumptions `members` only (None: all),
        `env_init`/`env_safety` BDDs conjoined to the environment's, `sys_init`,
        `sys_safety` (BDDs) and `sys_justice` (a list of BDDs) replacing the system's."""
        sg, true = self.sg, self.sg.bdd.true
        out = copy.copy(sg)
        if members is not None:
            env = self.env_parts(members)
            out.env_init = balanced_and(env["env_init"], true)
            out.env_safety = balanced_and(env["env_safety"], true)
            out.env_justice = env["env_justice"] or [true]
        if env_init is not None:
            out.env_init = out.env_init & env_init
        if env_safety is not None:
            out.env_safety = out.env_safety & env_safety
        if sys_init is not None:
            out.sys_init = sys_init
        if sys_safety is not None:
            out.sys_safety = sys_safety
        if sys_justice is not None:
            out.sys_justice = list(sys_justice) or [true]
        return out


# --- sets of states ---------------------------------------------------------------------------

def state_vars(sg: SymbolicGame) -> list[str]:
    return sg.x + sg.y


def count(sg: SymbolicGame, u: Bdd) -> int:
    """The number of states (valuations of x and y) in `u`."""
    return 0 if u == sg.bdd.false else int(sg.bdd.count(u, nvars=len(sg.x) + len(sg.y)))


def pick(sg: SymbolicGame, u: Bdd) -> State | None:
    """One state of `u` (a dict over x and y), or None."""
    if u == sg.bdd.false:
        return None
    return sg.bdd.pick(u, care_vars=state_vars(sg))


def image(sg: SymbolicGame, states: Bdd, trans: Bdd) -> Bdd:
    """The successors of `states` under the transition relation `trans` (x, y, x', y')."""
    return sg.unprime(sg.backend.and_exists(states, trans, state_vars(sg)))


def reachable(sg: SymbolicGame, start: Bdd, trans: Bdd = None) -> tuple[Bdd, list[Bdd]]:
    """(all states reachable from `start` under `trans`, the breadth-first layers);
    `trans` defaults to both safeties, rho_e & rho_s."""
    if trans is None:
        trans = sg.env_safety & sg.sys_safety
    reach, layers = start, [start]
    while True:
        new = image(sg, layers[-1], trans) & ~reach
        if new == sg.bdd.false:
            return reach, layers
        layers.append(new)
        reach = reach | new


def path_to(sg: SymbolicGame, layers: list[Bdd], target: Bdd, trans: Bdd = None) -> list[State] | None:
    """States from the first layer to a state of `target` in the last layer that has one,
    each a successor of the one before (a shortest path); None if no layer meets it."""
    if trans is None:
        trans = sg.env_safety & sg.sys_safety
    depth = next((k for k, layer in enumerate(layers) if layer & target != sg.bdd.false), None)
    if depth is None:
        return None
    state = pick(sg, layers[depth] & target)
    path = [state]
    for k in range(depth - 1, -1, -1):
        after = sg.prime(sg.bdd.cube(state))
        before = sg.backend.and_exists(trans, after, sg.xp + sg.yp) & layers[k]
        state = pick(sg, before)
        path.append(state)
    return path[::-1]  # type: ignore[return-value]  # a layer's state has a predecessor in the one before


def fair_states(sg: SymbolicGame, trans: Bdd, goals: Sequence[Bdd]) -> Bdd:
    """The states with an infinite path of `trans` (x, y, x', y') that meets every goal of
    `goals` (BDDs over transitions) infinitely often: the generalized Büchi fixpoint
    ``nu Z. /\\_k mu Y. EX((J_k & Z') | Y')`` (Emerson and Lei, LICS 1986), with goals on
    transitions as the solver has them; no goals: an infinite path."""
    ops, bdd = sg.backend, sg.bdd
    nxt = sg.xp + sg.yp
    z = bdd.true
    while True:
        z_old = z
        for goal in goals or [bdd.true]:
            target = goal & sg.prime(z)
            y = bdd.false
            while True:
                y_new = ops.and_exists(trans, target | sg.prime(y), nxt)
                if y_new == y:
                    break
                y = y_new
            z = z & y
        if z == z_old:
            return z


def gr1_initial(sg: SymbolicGame) -> Bdd:
    """The initial states of a game: both initial conditions."""
    return sg.env_init & sg.sys_init


def let(bdd: Any, values: Mapping[str, bool], u: Bdd) -> Bdd:
    """`u` with the variables of `values` fixed (`values` may be empty)."""
    return bdd.let(values, u) if values else u


def primed_values(sg: SymbolicGame, values: Mapping[str, bool]) -> State:
    """The valuation of the next copies for a valuation of current variables."""
    return {sg.to_next[v]: b for v, b in values.items()}


# --- runs --------------------------------------------------------------------------------------

@dataclass
class Run:
    """`steps`: valuations (dicts over the game's variables) in order; `loop`: the step the
    last one returns to, or None; `end`: ``"loop"``, ``"stuck"`` (the last step has inputs
    only: no outputs follow), ``"deadlock"`` (no inputs follow the last step) or
    ``"cut"``; `notes[k]`: what step k says (goals met on the move into it, ...); `ids[k]`:
    an automaton state id, when the run is one of an automaton; `closing`: the note of the
    move from the last step back to `loop`; `always`: conditions every move of the run
    meets (listed once instead of at every step)."""

    steps: list[State]
    loop: int | None = None
    end: str = "loop"
    notes: list[str] = field(default_factory=list)
    ids: list[int] | None = None
    closing: str = ""
    final: str = ""
    always: list[str] = field(default_factory=list)

    def lines(self, game: Game) -> list[str]:
        """The run in words, one step a line: ``k: inputs | outputs``."""
        lines: list[str] = []
        for k, values in enumerate(self.steps):
            inputs = show(game, values, game.inputs)
            state = f"[state {self.ids[k]}] " if self.ids is not None else ""
            if k == len(self.steps) - 1 and self.end == "stuck":
                text = f"{k}: {inputs} | {self.final}"
            else:
                text = f"{k}: {state}{inputs} | {show(game, values, game.outputs)}"
            note = self.notes[k] if k < len(self.notes) else ""
            lines.append(text + (f"   ({note})" if note else ""))
        if self.end == "loop" and self.loop is not None:
            closing = f"; {self.closing}" if self.closing else ""
            lines.append(f"then back to step {self.loop}, forever{closing}")
            if self.always:
                lines.append("every move of the run meets " + ", ".join(self.always))
        elif self.end == "deadlock":
            lines.append(f"{len(self.steps)}: {self.final}")
        elif self.end == "cut":
            lines.append(f"... (cut after {len(self.steps)} steps)")
        return lines


def conjunct_label(c: Conjunct) -> str:
    """``text (path:line:col)`` of a conjunct, cut like a member's text."""
    text = c.text if len(c.text) <= MAX_TEXT else c.text[:MAX_TEXT - 3] + "..."
    return f"{text} ({c.where()})"
