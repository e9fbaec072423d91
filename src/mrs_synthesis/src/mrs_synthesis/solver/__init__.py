"""Solving GR(1) games: the verdict, the winning set and the iterates a strategy needs.

    solution = solve(game, init="default", backend=None)
    solution.realizable          # bool
    solution.winning             # Z, a BDD over the current variables
    solution.goals[j].rings      # the Y rings and X sets of goal j (see gr1.GoalIterates)

The fixpoints are in `gr1` (Bloem et al., JCSS 2012). The initial semantics are slugs':

- ``default``: for every input satisfying the environment's initial condition there is an
  output satisfying the system's from which the system wins,
  ``forall x. theta_e -> exists y. theta_s & Z``;
- ``robotics`` (slugs' ``--sysInitRoboticsSemantics``, LTLMoP's mode): every state
  satisfying both initial conditions is winning, ``forall x, y. theta_e & theta_s -> Z``.

Unrealizable is a result (``realizable`` False), not an exception.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..bdd import Backend
from ..bdd.encoding import SymbolicGame, encode
from ..errors import MrsError
from .gr1 import Fixpoints, GoalIterates

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd
    from ..game import Game

INIT_SEMANTICS = ("default", "robotics")

__all__ = ["INIT_SEMANTICS", "GoalIterates", "Solution", "initial_condition_holds", "is_realizable",
           "solve"]


class Solution:
    """The result of `solve`.

    `symbolic` is the `SymbolicGame` (BDD manager and parts), `winning` Z, `goals` the
    `GoalIterates` per system justice condition (None when the iteration stopped early,
    `complete` False), `initial` the BDD of the initial states the strategy may start
    from (default semantics: theta_e & theta_s & Z; robotics: theta_e & theta_s), `stats`
    times [s], iteration counts and BDD sizes, `restricted` whether the iterates were
    restricted to Z (strategy extraction needs it).
    """

    def __init__(self, game: Game, symbolic: SymbolicGame, init: str, realizable: bool, winning: Bdd,
                 goals: list[GoalIterates] | None, complete: bool, stats: dict[str, Any],
                 restricted: bool = True) -> None:
        self.game = game
        self.symbolic = symbolic
        self.init = init
        self.realizable = realizable
        self.winning = winning
        self.goals = goals
        self.complete = complete
        self.stats = stats
        self.restricted = restricted

    @property
    def initial(self) -> Bdd:
        sg = self.symbolic
        both = sg.env_init & sg.sys_init
        return both & self.winning if self.init == "default" else both

    def __repr__(self) -> str:
        verdict = "REALIZABLE" if self.realizable else "UNREALIZABLE"
        return f"<Solution {self.game.name}: {verdict}>"


def initial_condition_holds(sg: SymbolicGame, z: Bdd, init: str = "default") -> bool:
    """Whether the initial condition of semantics `init` holds for the winning set `z`."""
    ops = sg.backend
    if init == "default":
        answer = ops.and_exists(sg.sys_init, z, sg.y)
        return ops.or_forall(~sg.env_init, answer, sg.x) == sg.bdd.true
    if init == "robotics":
        return (sg.env_init & sg.sys_init & ~z) == sg.bdd.false
    raise _unknown_init(init)


def _unknown_init(init: str) -> MrsError:
    return MrsError(f"unknown initial semantics `{init}`; the semantics are " + ", ".join(INIT_SEMANTICS))


def solve(game: Game | SymbolicGame, init: str = "default", backend: str | Backend | None = None,
          early: bool = False, progress: Callable[[str], None] | None = None,
          restrict: bool = True, recycle: bool = True, reordering: bool = True,
          order: str = "first_use") -> Solution:
    """Solve `game` (a `Game`, or a `SymbolicGame` already encoded) under semantics `init`.

    `backend`: ``"cudd"`` (default when available) or ``"autoref"`` (or a `Backend`).
    `early`: stop as soon as the initial condition fails (the verdict is then final but
    `winning` is only an upper bound of Z and `goals` is None; diagnosis wants False).
    `progress(text)` is called during long runs. `restrict`, `recycle`: the heuristics of
    `gr1` (on by default; off gives the plain algorithm, for cross-checks). `reordering`:
    dynamic variable reordering (CUDD). `order`: the initial variable order
    (`bdd.encoding.variable_order`; ignored for a `SymbolicGame`).
    """
    if init not in INIT_SEMANTICS:
        raise _unknown_init(init)
    t0 = time.perf_counter()
    if isinstance(game, SymbolicGame):
        sg = game
        game = sg.game
    else:
        if backend is not None and not isinstance(backend, Backend):
            backend = Backend(backend, reordering=reordering)
        sg = encode(game, backend, reordering=reordering, order=order)
    t1 = time.perf_counter()
    fp = Fixpoints(sg, restrict=restrict, recycle=recycle, progress=progress)
    stop = (lambda z: not initial_condition_holds(sg, z, init)) if early else None
    z, complete = fp.winning_set(stop)
    realizable = complete and initial_condition_holds(sg, z, init)
    t2 = time.perf_counter()
    stats: dict[str, Any] = dict(fp.stats)
    stats.update({"encode_s": t1 - t0, "solve_s": t2 - t1, "backend": sg.backend.name,
                  "winning_nodes": sg.backend.node_count([z]), "bdd": sg.backend.statistics(),
                  "parts_nodes": sg.sizes()})
    return Solution(game, sg, init, realizable, z, fp.goals if complete else None, complete, stats,  # type: ignore[arg-type]  # complete: all set
                    restricted=restrict)


def is_realizable(game: Game | SymbolicGame, init: str = "default",
                  backend: str | Backend | None = None) -> bool:
    """Whether `game` is realizable under semantics `init` (stops as early as it can)."""
    return solve(game, init=init, backend=backend, early=True).realizable
