"""Specification analysis beyond the verdict, per robot (docs/verification.md "Analysing specifications").

    analysis = analyze(game, init="default")      # a realizable or an unrealizable game
    print(analysis)                               # what `synthesize --analyze` prints
    analysis.separation.well_separated            # can the robot force an assumption to fail?

One algorithm per module, each on the game's BDDs (`common.Encoded`: encoded once, variants
solved by `solver.solve`):

- `separation`: well-separation (Maoz and Ringert, ESEC/FSE 2016);
- `needed`: the assumptions needed, and those that shorten the way to a goal (slugs'
  ``--analyzeAssumptions``);
- `weaken`: for an unrealizable robot, a weakest new safety assumption that makes it
  realizable (after slugs' ``--computeWeakenedSafetyAssumptions``);
- `vacuity`: guarantees that hold whatever the robot does, goals no run keeping the
  assumptions meets;
- `recovery`: strategies with transitions back to the winning region after a sparse
  violation of a safety assumption (slugs' ``--simpleRecovery``);
- `cooperative`: a strategy that cooperates with the environment (for unrealizable robots);
- `interesting`: a short run of a strategy that meets every goal.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypeVar

from ..bdd.encoding import encode
from ..solver import solve
from .common import Encoded
from .needed import needed_assumptions
from .separation import well_separation
from .vacuity import vacuous_requirements
from .weaken import weakened_assumptions

if TYPE_CHECKING:
    from ..bdd import Backend
    from ..game import Game
    from ..solver import Solution
    from .needed import Needed
    from .separation import Separation
    from .vacuity import Vacuity
    from .weaken import Weakening

T = TypeVar("T")

__all__ = ["Analysis", "analyze", "separation_of"]


@dataclass
class Analysis:
    """The analyses of one robot: `separation`, `needed` (realizable robots), `weakening`
    (unrealizable robots), `vacuity`; `times` [s] per analysis."""

    robot: str
    init: str
    realizable: bool
    separation: Separation = None  # type: ignore[assignment]  # set by analyze
    needed: Needed | None = None
    weakening: Weakening | None = None
    vacuity: Vacuity = None  # type: ignore[assignment]  # set by analyze
    times: dict[str, float] = field(default_factory=dict)

    def lines(self, game: Game) -> list[str]:
        """The text: a header line, then each analysis indented."""
        verdict = "REALIZABLE" if self.realizable else "UNREALIZABLE"
        return [f"{self.robot}: analysis ({verdict}, {self.init} semantics):"] + \
            ["  " + line for line in self.section_lines(game)]

    def section_lines(self, game: Game) -> list[str]:
        """Each analysis's lines, without a header (the diagnosis's section)."""
        lines = self.separation.lines(game)
        if self.needed is not None:
            lines += self.needed.lines()
        if self.weakening is not None:
            lines += self.weakening.lines()
        return lines + self.vacuity.lines()

    def summary(self) -> dict[str, Any]:
        """A JSON-able summary (for ``--json`` and the benchmark)."""
        s = self.separation
        out: dict[str, Any] = {"well_separated": s.well_separated, "forced_states": s.forced,
                              "only_by_breaking": s.only_by_breaking, "core": [str(m) for m in s.core],
                              "vacuous": [str(m) for m in self.vacuity.trivial],
                              "unreachable_goals": [c.where() for c in self.vacuity.unreachable],
                              "times": {k: round(v, 4) for k, v in self.times.items()}}
        if self.needed is not None and self.needed.realizable:
            out["assumptions"] = {str(u.member): u.kind for u in self.needed.uses}
        if self.weakening is not None:
            w = self.weakening
            out["weakened"] = (None if not w.found else "too large" if w.too_large else w.text)
        return out


def analyze(game: Game, init: str = "default", solution: Solution | None = None,
            backend: str | Backend | None = None) -> Analysis:
    """Every analysis of `game` under `init` (an `Analysis`); `solution`: the game's
    `solver.Solution`, when already solved (its encoding is then reused)."""
    t0 = time.perf_counter()
    sg = solution.symbolic if solution is not None else encode(game, backend)
    if solution is None:
        solution = solve(sg, init=init)
    enc = Encoded(sg)
    result = Analysis(game.name, init, solution.realizable)
    times = result.times
    times["solve_s"] = time.perf_counter() - t0
    result.separation = _timed(times, "separation_s", well_separation, enc, init, solution.realizable)
    if solution.realizable:
        result.needed = _timed(times, "needed_s", needed_assumptions, enc, init, solution)
    else:
        result.weakening = _timed(times, "weaken_s", weakened_assumptions, enc, init)
    result.vacuity = _timed(times, "vacuity_s", vacuous_requirements, enc)
    times["analysis_s"] = time.perf_counter() - t0
    return result


def separation_of(game: Game, init: str = "default", backend: str | Backend | None = None) -> Separation:
    """The well-separation check alone (a `separation.Separation`; milliseconds for a
    robot), for callers that refuse a robot that wins by breaking an assumption (a
    mission runner, before it starts the executors)."""
    return well_separation(Encoded(encode(game, backend)), init)


def _timed(times: dict[str, float], key: str, fn: Callable[..., T], *args: Any) -> T:
    t0 = time.perf_counter()
    out = fn(*args)
    times[key] = time.perf_counter() - t0
    return out
