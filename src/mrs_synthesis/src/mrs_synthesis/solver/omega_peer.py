"""The peer solver: `omega.games.gr1` (tulip-control/omega) on our BDD encoding.

For benchmarks and cross-checks: the same `SymbolicGame` (same manager, same variable
order, same BDDs) handed to omega's ``solve_streett_game`` with the Mealy, non-"plus one"
reading of slugs' game (``aut.moore = False``, ``aut.plus_one = False``: ``cox(T) =
forall x'. exists y'. rho_e -> (rho_s & T')``) and slugs' default initial condition
(``qinit = '\\A \\E'``: ``forall x. theta_e -> exists y. theta_s & Z``). omega's justice
conditions are state predicates, so games whose justice uses next values are refused.
omega is a test and benchmark dependency, imported only here and only when called.
"""

from __future__ import annotations

import contextlib
import io
from typing import TYPE_CHECKING

from ..errors import MrsError

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd, SymbolicGame


def omega_solve(sg: SymbolicGame) -> tuple[Bdd, bool]:
    """(Z, realizable) of `sg` (a `SymbolicGame`) computed by omega.

    Raises `MrsError` when omega is missing or a justice condition uses next values.
    """
    try:
        from omega.games import gr1
        from omega.symbolic import temporal
    except ImportError:
        raise MrsError("the peer solver needs the `omega` package (pip install omega)") from None
    primed = set(sg.xp + sg.yp)
    for u in sg.env_justice + sg.sys_justice:
        if set(sg.bdd.support(u)) & primed:
            raise MrsError(f"{sg.game.name}: omega cannot solve games whose justice uses next values")
    aut = temporal.Automaton()
    aut.bdd = sg.bdd
    aut.declare_variables(**{v: "bool" for v in sg.x + sg.y})
    aut.varlist["env"] = list(sg.x)
    aut.varlist["sys"] = list(sg.y)
    aut.init["env"] = sg.env_init
    aut.init["sys"] = sg.sys_init
    aut.action["env"] = sg.env_safety
    aut.action["sys"] = sg.sys_safety
    aut.win["<>[]"] = [~je for je in sg.env_justice]
    aut.win["[]<>"] = list(sg.sys_justice)
    aut.moore = False
    aut.plus_one = False
    aut.qinit = "\\A \\E"
    with contextlib.redirect_stdout(io.StringIO()):     # omega prints why a game is lost
        z, _, _ = gr1.solve_streett_game(aut)
        realizable = gr1.is_realizable(z, aut)
    return z, realizable
