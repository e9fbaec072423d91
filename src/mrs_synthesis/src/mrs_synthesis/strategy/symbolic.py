"""A winning strategy as BDDs: per goal, a deterministic move relation; initial states;
the goal counter; the reachable states.

From the iterates of the last outer pass (`solver.gr1.GoalIterates`), as in Bloem et al.,
JCSS 2012 (Sect. 5, the strategy of the nu Z. mu Y. nu X fixpoint) and slugs'
``extensionExtractExplicitStrategy``:

- rho_1 (reach the goal) / rho_2 (get closer) / rho_3 (stay while the environment misses a
  justice assumption): for goal j, the entries ``(ring r, assumption i)`` in order, each
  allowing ``rho_s & ((J_s^j & Z') | Y_r' | (~J_e^i & X_ri'))``; a state and next input
  use the first entry that has an answer. Every move lowers (ring, assumption) or keeps it
  while the environment violates assumption i, or reaches the goal.
- The "stay put" preference (`determinize`, ``prefer="stay"``): among the moves that first
  entry allows, the system keeps its region if it can, then keeps each output (actions,
  then auxiliary variables, in declaration order) as it is if it can, then keeps each
  remaining region bit. Each step keeps only the moves that agree with the current value
  when some move does, so the result answers every (state, next input) with exactly one
  output: a robot does not wander or toggle actions for no reason. ``prefer="low"`` sets
  each output FALSE where it can instead, which is slugs' choice (genbuf_6 then has
  slugs' 18,751 states).
- Goal counter: after a move the goal index advances past every goal the move satisfies
  (J_s^j, then J_s^j+1, ... as long as they hold), as slugs does; `advance[j]` lists
  ``(m, relation)`` for the moves that advance by m.
- Initial states: default semantics, one per admissible initial input (outputs chosen by
  the same kind of preference, each output FALSE if possible); robotics semantics, every
  state satisfying both initial conditions.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..errors import MrsError

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd, SymbolicGame
    from ..game import Game
    from ..solver import Solution

# "stay": keep region and outputs; "low": each output FALSE where possible (slugs' choice, so
# automata match slugs'); "rest": keep the region, each other output FALSE where possible;
# "auto" (the default): "stay" for a robot of a .mrs team, "low" for any other game (see
# `resolve_preference`); None: no choice made (relations).
PREFERENCES = ("auto", "stay", "low", "rest", None)
DEFAULT_PREFERENCE = "auto"


def resolve_preference(prefer: str | None, game: Game) -> str | None:
    """The preference ``"auto"`` stands for in `game`; other preferences unchanged.

    A robot of a .mrs team (its game names its actions, `Game.visible_outputs`) keeps its
    region and sets its actions FALSE where possible (``"rest"``): an action is on only
    while a guarantee needs it, not left on while the robot stands idle (``"stay"`` keeps
    it). Teammates rely on guarantees only (home_service's R3 guarantees to keep calling
    until R1 has come). Any other game (slugsin, structuredslugs, TLSF: no regions, no
    teammates) sets outputs FALSE where possible (``"low"``, slugs' choice), which gives
    the fewest states on the benchmark corpus (docs/synthesis.md, "Synthesis").
    """
    if prefer != "auto":
        return prefer
    return "rest" if game.visible_outputs is not None else "low"


class SymbolicStrategy:
    """The strategy of a realizable `Solution`, as BDDs over its `SymbolicGame`.

    `moves[j]`: deterministic relation over (x, y, x', y') for goal j, restricted to
    winning states and environment-legal inputs. `advance[j]`: list of (m, relation) that
    partition `moves[j]` by how far the goal index moves. `initial`: BDD over (x, y).
    `reachable[j]`: the states reachable with goal j (after `compute_reachable`).

    `partial`: also for a lost game whose fixpoint completed (`solution.goals`): the moves
    then win from Z only (analyses play them from chosen states, `mrs_synthesis.analysis`).
    """

    def __init__(self, solution: Solution, prefer: str | None = DEFAULT_PREFERENCE,
                 partial: bool = False) -> None:
        if solution.goals is None or not (solution.realizable or partial):
            raise MrsError(f"{solution.game.name}: no strategy, the specification is unrealizable")
        if prefer not in PREFERENCES:
            raise MrsError(f"unknown strategy preference `{prefer}`; the preferences are "
                           + ", ".join(str(p) for p in PREFERENCES))
        if not solution.restricted:
            raise MrsError("strategy extraction needs the iterates restricted to Z (solve(restrict=True))")
        self.solution = solution
        self.sg = solution.symbolic
        self.prefer = resolve_preference(prefer, solution.game)
        sg = self.sg
        self.goals = list(sg.sys_justice)       # what the goal counter cycles through
        n = len(self.goals)
        self.moves = [self._goal_moves(j) for j in range(n)]
        self.advance = [self._advance(j) for j in range(n)]
        self.initial = self._initial()
        self.reachable: list[Bdd] | None = None

    # --- per-goal moves -----------------------------------------------------------------

    def _goal_moves(self, j: int, legal: bool = True, choose: bool = True) -> Bdd:
        """rho_1..rho_3 of goal j: the first entry answering each (state, next input); for
        the inputs the environment's safety allows, or (`legal` False) for those it forbids
        (recovery transitions, `analysis.recovery`); `choose` False: before `determinize`."""
        sg, ops = self.sg, self.sg.backend
        z = self.solution.winning
        rho_s = sg.sys_safety
        reach = rho_s & sg.sys_justice[j] & sg.prime(z)
        covered = sg.bdd.false
        moves = sg.bdd.false
        rings = self.solution.goals[j].rings  # type: ignore[index]  # checked in __init__
        for y, xs in rings[:-1]:
            closer = reach | (rho_s & sg.prime(y))
            for i, x in enumerate(xs):
                je = sg.env_justice[i]
                entry = closer if je == sg.bdd.true else closer | (rho_s & ~je & sg.prime(x))
                cases = ops.exist(sg.yp, entry) & ~covered
                if cases == sg.bdd.false:
                    continue
                moves = moves | (cases & entry)
                covered = covered | cases
        moves = moves & z & (sg.env_safety if legal else ~sg.env_safety)
        return determinize(self.sg, moves, self._preferences()) if self.prefer and choose else moves

    def _preferences(self) -> list[Bdd]:
        """The preference as a list of BDDs over (y, y'), strongest first."""
        sg = self.sg
        bdd = sg.bdd
        if self.prefer == "low":
            return [~bdd.var(v + "'") for v in sg.y]
        game = sg.game
        region = game.region_var()
        region_bits = list(region.bits) if region else []
        prefs: list[Bdd] = []
        if region_bits:
            prefs.append(_conj_same(bdd, region_bits))
        others = [v for v in sg.y if v not in region_bits]
        if self.prefer == "rest":
            prefs += [~bdd.var(v + "'") for v in others]
        else:
            prefs += [_same(bdd, v) for v in others]
        prefs += [_same(bdd, v) for v in region_bits]
        return prefs

    def _advance(self, j: int, moves: Bdd = None) -> list[tuple[int, Bdd]]:
        """[(m, moves that advance the goal index by m)] for goal j (of `moves`, a relation
        of goal j; default `self.moves[j]`)."""
        sg = self.sg
        goals = self.goals
        n = len(goals)
        moves = self.moves[j] if moves is None else moves
        parts: list[tuple[int, Bdd]] = []
        stay = moves & ~goals[j]
        if stay != sg.bdd.false:
            parts.append((0, stay))
        rest = moves & goals[j]
        m = 1
        while rest != sg.bdd.false and m < n:
            js = goals[(j + m) % n]
            part = rest & ~js
            if part != sg.bdd.false:
                parts.append((m, part))
            rest = rest & js
            m += 1
        if rest != sg.bdd.false:
            parts.append((m % n if n else 0, rest))
        return parts

    def _initial(self) -> Bdd:
        sg = self.sg
        chosen = self.solution.initial
        if self.solution.init == "robotics" or not self.prefer:
            return chosen
        for name in sg.y:
            low = chosen & ~sg.bdd.var(name)
            can = sg.backend.exist(sg.y, low)
            chosen = (chosen & ~can) | low
        return chosen

    # --- reachability -------------------------------------------------------------------

    def compute_reachable(self, start: list[Bdd] | None = None) -> list[Bdd]:
        """`reachable[j]`: the states reachable from `initial` with goal j (BFS on BDDs), or
        from `start` (a list of state sets, one per goal)."""
        sg, ops = self.sg, self.sg.backend
        n = len(self.moves)
        current = sg.x + sg.y
        if start is None:
            start = [self.initial] + [sg.bdd.false] * (n - 1)
        reach, frontier = list(start), list(start)
        while any(f != sg.bdd.false for f in frontier):
            new = [sg.bdd.false] * n
            for j in range(n):
                if frontier[j] == sg.bdd.false:
                    continue
                for m, rel in self.advance[j]:
                    image = sg.unprime(ops.and_exists(frontier[j], rel, current))
                    t = (j + m) % n
                    new[t] = new[t] | image
            for t in range(n):
                frontier[t] = new[t] & ~reach[t]
                reach[t] = reach[t] | frontier[t]
        self.reachable = reach
        return reach

    def state_count(self) -> int:
        """The number of reachable (state, goal) pairs."""
        if self.reachable is None:
            self.compute_reachable()
        nvars = len(self.sg.x) + len(self.sg.y)
        return int(sum(self.sg.bdd.count(r, nvars) for r in self.reachable if r != self.sg.bdd.false))  # type: ignore[union-attr]  # computed above

    def transition_count(self) -> int:
        """The number of transitions of the reachable part (the explicit automaton's size).

        Each reachable state answers each input its environment allows exactly once, so
        this counts (state, next input) pairs of ``reachable & rho_e`` (cheaper than the
        moves themselves, whose conjunction with the reachable states can be huge).
        """
        if self.reachable is None:
            self.compute_reachable()
        sg = self.sg
        nvars = 2 * len(sg.x) + len(sg.y)
        total = 0
        for reach in self.reachable:  # type: ignore[union-attr]  # computed above
            u = reach & sg.env_safety
            if u != sg.bdd.false:
                total += sg.bdd.count(u, nvars)
        return int(total)


def _same(bdd: Any, name: str) -> Bdd:
    return bdd.apply("<=>", bdd.var(name), bdd.var(name + "'"))


def _conj_same(bdd: Any, names: list[str]) -> Bdd:
    u = bdd.true
    for name in names:
        u = u & _same(bdd, name)
    return u


def determinize(sg: SymbolicGame, moves: Bdd, preferences: list[Bdd]) -> Bdd:
    """`moves` narrowed by each preference in turn, where the preference can be met.

    For each preference p: where some move satisfies p (for that state and next input),
    keep only those. With one preference per output bit (``y' <-> y``, in `preferences`
    order), the result has exactly one output for each (state, next input) it answers.
    """
    ops = sg.backend
    for p in preferences:
        good = moves & p
        can = ops.exist(sg.yp, good)
        moves = good | (moves & ~can)
    return moves
