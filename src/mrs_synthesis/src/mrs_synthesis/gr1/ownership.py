"""Who may mention what: the ownership checks of GR(1) conjuncts, with friendly messages.

The structural rules of the game (`Game.check_scopes`): an initial assumption is about
inputs only, and an assumption cannot constrain the next value of an output, since the
environment moves first and cannot see the system's next move. With `check_guarantees`
also the rule of the .mrs language: a guarantee must constrain something the robot
controls, so one that mentions only inputs (its sensors, other robots' propositions), or
that ends at a step where it mentions inputs but no output (``G(Pick -> X R2.Mail)``), is
an error: the robot cannot make another robot's proposition true.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from ..logic.formula import Next, Var, variables

if TYPE_CHECKING:
    from ..game import Game
    from ..logic.formula import Formula


class Owners:
    """Classifies the names of a game's formulas as inputs or outputs (defines by the
    variables they expand to); names it does not know (fresh variables) are neither."""

    def __init__(self, game: Game) -> None:
        self.game = game
        self.inputs = set(game.inputs)
        self.outputs = set(game.outputs)
        for name, formula in game.defines.items():
            now, nxt = variables(formula)
            used = now | nxt
            if used and used <= self.outputs:
                self.outputs.add(name)
            elif used and used <= self.inputs:
                self.inputs.add(name)

    def describe(self, name: str) -> str:
        if name in self.outputs:
            return f"`{name}`, an output of {self.game.name}"
        if "." in name:
            robot = name.split(".", 1)[0]
            return f"`{name}`, a proposition of robot {robot}"
        return f"`{name}`, an input of {self.game.name}"

    def problem(self, f: Formula, side: str, kind: str, check_guarantees: bool) -> str | None:
        """The message for a violation in `f` (a part-to-be of `side` of kind ``init``,
        ``safety``, ``delayed``, ``justice`` or ``liveness``), or None."""
        by_depth = names_by_depth(f)
        used = set().union(*by_depth.values()) if by_depth else set()
        if side == "env":
            if kind == "init":
                outs = sorted(used & self.outputs)
                if outs:
                    return (f"an initial assumption may mention only inputs; {self.describe(outs[0])} "
                            "(state it as a guarantee in gar)")
            if kind == "safety":
                later = set().union(*(v for d, v in by_depth.items() if d >= 1)) if by_depth else set()
                outs = sorted(later & self.outputs)
                if outs:
                    return (f"this assumption constrains the next value of {self.describe(outs[0])}; "
                            "an assumption may constrain only the environment's next move")
            return None
        if not check_guarantees or not used:
            return None
        ins, owned = used & self.inputs, used & self.outputs
        if ins and not owned:
            return (f"this guarantee constrains only {_list(self.describe(n) for n in sorted(ins))}, "
                    f"which {self.game.name} cannot control; a guarantee must constrain "
                    f"{self.game.name}'s own actions or location (is it an assumption?)")
        if kind in ("safety", "delayed", "init") and by_depth:
            last = max(by_depth)
            if last >= 1 and by_depth[last] & self.inputs and not by_depth[last] & self.outputs:
                name = sorted(by_depth[last] & self.inputs)[0]
                return (f"this guarantee constrains the next value of {self.describe(name)}, "
                        f"but no next output of {self.game.name}, which cannot control it "
                        "(write e.g. X input -> X action)")
        return None


def names_by_depth(f: Formula) -> dict[int, set[str]]:
    """{X-depth: names used at that depth} of the propositions of `f`."""
    out: dict[int, set[str]] = {}
    stack = [(f, 0)]
    while stack:
        node, d = stack.pop()
        if isinstance(node, Var):
            out.setdefault(d, set()).add(node.name)
        elif isinstance(node, Next):
            stack.append((node.arg, d + 1))
        else:
            stack.extend((c, d) for c in node.children)
    return out


def _list(items: Iterable[str]) -> str:
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]
