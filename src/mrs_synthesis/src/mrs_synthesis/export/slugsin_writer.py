"""Writing a GR(1) game in slugs' input format (``.slugsin``).

Sections ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS] [SYS_TRANS] [ENV_LIVENESS]
[SYS_LIVENESS]``, one conjunct per line (one liveness line per justice condition), in
slugs' prefix notation (../shared/reference/SLUGS.md): ``! a``, ``& a b``, ``| a b``,
``^ a b``, ``1``, ``0``, ``a'`` for the next value of ``a``. A subformula used more than
once in a line is written once through slugs' memory: ``$ n f0 .. f(n-1)`` is the last
element ``f(n-1)``, and ``? i`` inside a later element refers to ``fi`` (as slugs'
``parseBooleanFormulaRecurse`` reads it), so a shared subformula costs its size once.
Comments start with ``#``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..logic.formula import And, Const, Iff, Implies, Next, Not, Or, Var, Xor
from .common import game_parts, header_lines

if TYPE_CHECKING:
    from ..game import Game
    from ..logic.formula import Formula

Key = tuple["Formula", bool]       # a subformula, and whether it is read at the next step

SECTION_OF = {
    "env_init": "ENV_INIT", "sys_init": "SYS_INIT", "env_safety": "ENV_TRANS",
    "sys_safety": "SYS_TRANS", "env_justice": "ENV_LIVENESS", "sys_justice": "SYS_LIVENESS",
}


def prefix(f: Formula) -> str:
    """`f` (Boolean connectives and X of depth <= 1) in slugs' prefix notation."""
    counts: dict[Key, int] = {}
    _count(f, False, counts)
    shared = [key for key, n in counts.items() if n > 1 and _size(key[0]) > 1]
    if not shared:
        return " ".join(_tokens(f, False, {}))
    # Memory cells in an order where each refers only to earlier ones (children first).
    order: list[Key] = []
    seen: set[Key] = set()
    shared_set = set(shared)

    def visit(node: Formula, primed: bool) -> None:
        key = (node, primed)
        if key in seen:
            return
        seen.add(key)
        for child, child_primed in _children(node, primed):
            visit(child, child_primed)
        if key in shared_set:
            order.append(key)

    visit(f, False)
    index: dict[Key, int] = {}
    cells: list[str] = []
    for key in order:
        cells.append(" ".join(_tokens(key[0], key[1], index, top=key)))
        index[key] = len(index)
    cells.append(" ".join(_tokens(f, False, index)))
    return f"$ {len(cells)} " + " ".join(cells)


def _children(node: Formula, primed: bool) -> list[Key]:
    if isinstance(node, Next):
        return [(node.arg, True)]
    return [(c, primed) for c in node.children]


def _count(node: Formula, primed: bool, counts: dict[Key, int]) -> None:
    key = (node, primed)
    counts[key] = counts.get(key, 0) + 1
    if counts[key] == 1:
        for child, child_primed in _children(node, primed):
            _count(child, child_primed, counts)


def _size(node: Formula) -> int:
    return 1 if isinstance(node, (Var, Const)) else 2


def _tokens(node: Formula, primed: bool, index: dict[Key, int], top: Key | None = None) -> list[str]:
    """The prefix tokens of `node`; shared subformulas in `index` become ``? i``."""
    out: list[str] = []
    stack = [(node, primed)]
    while stack:
        n, p = stack.pop()
        key = (n, p)
        if key in index and key != top:
            out.append(f"? {index[key]}")
            continue
        if isinstance(n, Var):
            out.append(n.name + ("'" if p else ""))
        elif isinstance(n, Const):
            out.append("1" if n.value else "0")
        elif isinstance(n, Next):
            stack.append((n.arg, True))
        elif isinstance(n, Not):
            out.append("!")
            stack.append((n.arg, p))
        elif isinstance(n, (And, Or)):
            op = "&" if isinstance(n, And) else "|"
            out.extend([op] * (len(n.args) - 1))
            stack.extend((a, p) for a in reversed(n.args))
        elif isinstance(n, Implies):
            out.extend(["|", "!"])
            stack.extend([(n.right, p), (n.left, p)])
        elif isinstance(n, Iff):
            out.extend(["!", "^"])
            stack.extend([(n.right, p), (n.left, p)])
        elif isinstance(n, Xor):
            out.append("^")
            stack.extend([(n.right, p), (n.left, p)])
        else:
            raise TypeError(f"cannot write {type(n).__name__} in slugsin")
    return out


def slugsin_text(game: Game) -> str:
    """The slugsin text of `game`; `SpecErrors` when a part cannot be written."""
    parts, renaming = game_parts(game, "slugsin")
    lines = ["# " + line.replace("\n", " ") for line in header_lines(game, renaming, "slugsin")]
    lines += ["", "[INPUT]"] + [renaming(n) for n in game.inputs]
    if game.slow_outputs:     # slugs' --IROSfastslow format (Game.slow_outputs)
        slow = set(game.slow_outputs)
        lines += ["", "[OUTPUT_S]"] + [renaming(n) for n in game.outputs if n in slow]
        lines += ["", "[OUTPUT_F]"] + [renaming(n) for n in game.outputs if n not in slow]
    else:
        lines += ["", "[OUTPUT]"] + [renaming(n) for n in game.outputs]
    for part, items in parts:
        lines += ["", f"[{SECTION_OF[part]}]"]
        for conjunct, f in items:
            if conjunct.text:
                lines.append("# " + (conjunct.where() + ": " + conjunct.text).replace("\n", " "))
            lines.append(prefix(f))
    return "\n".join(lines) + "\n"


def write_slugsin(game: Game, path: str) -> str:
    """Write `game` to `path` in slugs' input format."""
    text = slugsin_text(game)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path
