"""The GR(1) winning set: the three nested fixpoints of Bloem, Jobstmann, Piterman, Pnueli,
Sa'ar, "Synthesis of Reactive(1) designs", JCSS 78(3), 2012 (Sect. 3, the nu Z. mu Y. nu X
formula), in the form slugs implements (goals on transitions, so justice may use next
values; ../shared/reference/SLUGS.md):

    Z = nu Z. /\\_j mu Y. \\/_i nu X. cox( rho_s & ((J_s^j & Z') | Y' | (~J_e^i & X')) )

with the controllable predecessor ``cox(T) = forall x'. exists y'. rho_e -> (rho_s & T')``:
an environment without a legal move loses (its step is vacuous), a system without a legal
answer loses. Iterates are named as in the paper: Z (outer, greatest), Y (middle, least;
its successive values are the "rings" around goal j), X (inner, greatest; one per
environment justice condition i).

What makes it fast (each is checked against the plain algorithm in the tests):

- ``cox`` is two CUDD calls: the relational product ``and_exists(rho_s & part, T', y')``
  then ``or_forall(~rho_e, ., x')``, in that quantifier order. Because ``exists y'``
  distributes over ``|``, the goal and ring part of each X's target is quantified once per
  ring (and only the ring's new states, ``Y_r+1 & ~Y_r``, each time), not once per X
  iteration.
- The outer iteration is Gauss-Seidel: goal j+1 is solved against Z already shrunk by goal
  j's Y. The fixpoint is the same (all operators are monotone and the iteration starts
  from TRUE); it needs fewer outer passes. All iterates are restricted to Z: a winning
  strategy never leaves the winning set, so states outside Z cannot help (the result is
  the same greatest fixpoint, with smaller sets).
- Recycling (Firman, Maoz, Ringert, "Performance heuristics for GR(1) synthesis and related
  algorithms", Acta Informatica 57, 2020): X for (goal j, ring r, assumption i) starts from
  its value in the previous outer pass instead of TRUE. Z only shrinks, so the rings only
  shrink, so the old value is an upper bound that is also a post-fixpoint of the new
  operator, and the iteration from it reaches the same greatest fixpoint, usually in one
  or two steps.
- A ring whose new states add no move to the target ends Y: the next ring would compute
  the same X sets (one ring fewer per goal and pass; safety games need one cox per pass).
- Early termination: Z only shrinks, so once the initial condition fails for the current Z
  the game is lost and the remaining passes are skipped (`stop`).

The last pass, in which Z no longer changes, leaves every goal's rings and X sets computed
against the final Z: exactly what strategy extraction needs (`GoalIterates`).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd, SymbolicGame

Ring = tuple["Bdd", list["Bdd"]]     # (Y_r, [X_r0, X_r1, ...]) of `GoalIterates.rings`

log = logging.getLogger(__name__)


class GoalIterates:
    """The Y rings and X sets of goal j from the last outer pass.

    ``rings[r]`` is the pair ``(Y_r, [X_r0, X_r1, ...])``: ``Y_r`` the value of Y before
    ring r (``Y_0`` FALSE) and ``X_ri`` the greatest fixpoint for environment justice i with
    target ``(J_s^j & Z') | Y_r' | (~J_e^i & X')``. The last ring adds nothing (Y's fixpoint).
    """

    __slots__ = ("goal", "rings", "attractor")

    def __init__(self, goal: int, rings: list[Ring], attractor: Bdd) -> None:
        self.goal = goal
        self.rings = rings
        self.attractor = attractor


class Fixpoints:
    """The nested fixpoint computation over a `SymbolicGame` `sg`.

    `restrict`: intersect iterates with Z; `recycle`: warm-start X from the previous pass.
    `progress(text)` is called once per outer pass and goal.
    """

    def __init__(self, sg: SymbolicGame, restrict: bool = True, recycle: bool = True,
                 progress: Callable[[str], None] | None = None) -> None:
        self.sg = sg
        self.ops = sg.backend
        self.restrict = restrict
        self.recycle = recycle
        self.progress = progress
        bdd = sg.bdd
        self.true, self.false = bdd.true, bdd.false
        self.not_rho_e = ~sg.env_safety
        rho_s = sg.sys_safety
        self.rho_s = rho_s
        # rho_s & J_s^j (reaching goal j) and rho_s & ~J_e^i (env violating assumption i),
        # None where the assumption is TRUE (then X needs no iteration).
        self.rho_goal = [rho_s & js for js in sg.sys_justice]
        self.goal_true = [js == self.true for js in sg.sys_justice]
        self.rho_unfair = [None if je == self.true else rho_s & ~je for je in sg.env_justice]
        self.stats = {"passes": 0, "cox": 0, "x_iterations": 0, "rings": 0}
        self.goals: list[GoalIterates | None] = [None] * len(sg.sys_justice)

    def cox_moves(self, moves: Bdd) -> Bdd:
        """``forall x'. ~rho_e | moves`` for `moves` over (x, y, x') already ``exists y'``."""
        self.stats["cox"] += 1
        return self.ops.or_forall(self.not_rho_e, moves, self.sg.xp)

    def moves_into(self, rel: Bdd, target: Bdd) -> Bdd:
        """``exists y'. rel & target'`` for a state set `target`."""
        return self.ops.and_exists(rel, self.sg.prime(target), self.sg.yp)

    def winning_set(self, stop: Callable[[Bdd], bool] | None = None) -> tuple[Bdd, bool]:
        """Z, the greatest fixpoint; `stop(Z)` True ends early (Z is then an upper bound).

        Returns (Z, complete): `complete` is False when `stop` ended the iteration.
        """
        z = self.true
        while True:
            self.stats["passes"] += 1
            z_old = z
            for j in range(len(self.rho_goal)):
                t0 = time.perf_counter()
                y = self.attractor(j, z)
                z = z & y
                if self.progress:
                    self.progress(f"pass {self.stats['passes']}, goal {j + 1}/{len(self.rho_goal)}: "
                                  f"{len(self.goals[j].rings)} rings, {time.perf_counter() - t0:.2f}s")  # type: ignore[union-attr]  # set by attractor(j)
                if stop is not None and stop(z):
                    return z, False
            log.debug("pass %d: %d controllable predecessors so far", self.stats["passes"], self.stats["cox"])
            if z == z_old:
                return z, True

    def attractor(self, j: int, z: Bdd) -> Bdd:
        """mu Y for goal j against Z = `z`; stores the iterates in ``self.goals[j]``."""
        restrict = z if self.restrict else self.true
        old = self.goals[j].rings if (self.recycle and self.goals[j] is not None) else None  # type: ignore[union-attr]
        live = self.moves_into(self.rho_goal[j], z)
        y = self.false
        rings: list[Ring] = []
        while True:
            xs: list[Bdd] = []
            grown = y
            for i, rho_unfair in enumerate(self.rho_unfair):
                if rho_unfair is None:
                    x = self.cox_moves(live) & restrict
                else:
                    start = restrict
                    if old:
                        start = old[min(len(rings), len(old) - 1)][1][i] & restrict
                    x = self.inner(live, rho_unfair, start, restrict)
                xs.append(x)
                grown = grown | x
            rings.append((y, xs))
            self.stats["rings"] += 1
            if self.progress:
                self.progress(f"pass {self.stats['passes']}, goal {j + 1}/{len(self.rho_goal)}, "
                              f"ring {len(rings)}")
            if grown == y:
                break
            if self.restrict and self.goal_true[j]:
                # J_s^j TRUE: the first ring's target already holds every move into Z.
                rings.append((grown, xs))
                y = grown
                break
            live_new = live | self.moves_into(self.rho_s, grown & ~y)
            if live_new == live:
                # The next ring would see the same targets, so the same X sets: Y is done.
                rings.append((grown, xs))
                y = grown
                break
            live, y = live_new, grown
        self.goals[j] = GoalIterates(j, rings, y)
        return y

    def inner(self, live: Bdd, rho_unfair: Bdd, x: Bdd, restrict: Bdd) -> Bdd:
        """nu X. cox(live | (rho_s & ~J_e & X')) from the upper bound `x`."""
        while True:
            self.stats["x_iterations"] += 1
            moves = live | self.moves_into(rho_unfair, x)
            x_new = self.cox_moves(moves) & restrict
            if x_new == x:
                return x
            x = x_new
