"""What both export formats share: checking a game can be written, and renaming its variables.

A game's parts must be GR(1) shaped to be written as TLSF sections or slugsin lines: no
temporal operator but X, X nested at most once, and each part mentioning only what the game
allows (`Game.check_scopes`). A violation is a `SpecError` at the conjunct's source position.

Variable names that the target cannot spell (``R2.Mail`` in TLSF, ``loc@0`` in slugsin, a
TLSF keyword such as ``X``) are renamed: every character the target rejects becomes ``_``,
and a clash with another name gets a numeric suffix. `Renaming.comment_lines()` records
the mapping for the file's header.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..errors import FileError, Source, SpecError, SpecErrors
from ..logic.formula import TEMPORAL, Var, next_depth, substitute, walk

if TYPE_CHECKING:
    from ..game import Conjunct, Game
    from ..logic.formula import Formula

Parts = list[tuple[str, list[tuple["Conjunct", "Formula"]]]]    # (part, [(conjunct, renamed)])

# Words TLSF reserves in expressions (SyFCo's reserved names and operator words).
TLSF_RESERVED = frozenset("""
    X G F U W R Y H O S T true false otherwise enum NOT AND OR IMPLIES EQUIV EQ NEQ LE GE
    LEQ GEQ ELEM IN PLUS MINUS MUL DIV MOD SIZE SIZEOF MIN MAX SETMINUS CAP CUP SUM PROD
    FORALL EXISTS _ INFO GLOBAL MAIN
""".split())
# Tokens slugsin reads as operators or constants.
SLUGSIN_RESERVED = frozenset({"!", "&", "|", "^", "$", "?", "0", "1"})

TARGETS = {
    # target: (pattern of a valid name, character class of valid characters, reserved words)
    "tlsf": (re.compile(r"[A-Za-z_@][A-Za-z0-9_@]*\Z"), re.compile(r"[A-Za-z0-9_@]"), TLSF_RESERVED),
    "slugsin": (re.compile(r"[A-Za-z_][A-Za-z0-9_.]*\Z"), re.compile(r"[A-Za-z0-9_.]"),
                SLUGSIN_RESERVED),
}


class Renaming:
    """A consistent renaming of a game's variables for one target format."""

    def __init__(self, names: Sequence[str], target: str) -> None:
        valid, char_ok, reserved = TARGETS[target]
        self.mapping: dict[str, str] = {}
        taken = {n for n in names if valid.match(n) and n not in reserved}
        for name in names:
            if name in self.mapping:
                continue
            if valid.match(name) and name not in reserved:
                self.mapping[name] = name
                continue
            base = "".join(c if char_ok.match(c) else "_" for c in name) or "v"
            if not valid.match(base) or base in reserved:
                base = "v_" + base if not base[0].isalpha() else base + "_"
            new, k = base, 1
            while new in taken:
                new, k = f"{base}_{k}", k + 1
            taken.add(new)
            self.mapping[name] = new

    def __call__(self, name: str) -> str:
        return self.mapping[name]

    def changed(self) -> list[tuple[str, str]]:
        return [(old, new) for old, new in self.mapping.items() if old != new]

    def apply(self, formula: Formula) -> Formula:
        renamed = {old: Var(new) for old, new in self.changed()}
        return substitute(formula, renamed) if renamed else formula

    def comment_lines(self) -> list[str]:
        return [f"renamed: {old} -> {new}" for old, new in self.changed()]


def game_parts(game: Game, target: str) -> tuple[Parts, Renaming]:
    """The six parts of `game` as lists of (conjunct, formula over renamed variables).

    Derived propositions are expanded. Raises `SpecErrors` when a conjunct cannot be
    written (see the module docstring).
    """
    problems: list[SpecError] = []
    for conjunct, part, message in game.check_scopes():
        problems.append(_error(conjunct, f"{part}: {message}"))
    renaming = Renaming(list(game.inputs) + list(game.outputs), target)
    parts: Parts = []
    for part, conjuncts in game.parts():
        out = []
        for c in conjuncts:
            f = game.expand(c.formula)
            bad = next((type(n).__name__ for n in walk(f) if isinstance(n, TEMPORAL)), None)
            if bad is not None:
                problems.append(_error(c, f"{part}: a {_OPERATOR[bad]} operator cannot be written "
                                       f"as {target}; a GR(1) part has no temporal operator but X"))
                continue
            if next_depth(f) > 1:
                problems.append(_error(c, f"{part}: X is nested {next_depth(f)} times; "
                                       f"{target} can say only the next step"))
                continue
            out.append((c, renaming.apply(f)))
        parts.append((part, out))
    if problems:
        raise SpecErrors(problems)
    return parts, renaming


_OPERATOR = {"Globally": "G", "Finally": "F", "Until": "U", "WeakUntil": "W", "Release": "R"}


def _error(conjunct: Conjunct, message: str) -> SpecError:
    """A `SpecError` at the conjunct's position, quoting its line when the file is readable."""
    span = conjunct.span
    if span is None:
        return SpecError(f"{conjunct.where()}: {message} (in `{conjunct.text}`)")
    try:
        source = Source.read(span.path)
    except FileError:
        source = Source("", span.path)
    return SpecError.at(source, span, message)


def header_lines(game: Game, renaming: Renaming, fmt: str) -> list[str]:
    """The comment lines every export starts with (without the comment marker)."""
    lines = [f"GR(1) game `{game.name}` exported by mrs_synthesis as {fmt}"
             + (f" from {game.source}" if game.source else "")]
    for v in game.int_vars:
        bits = " ".join(renaming(b) for b in v.bits)
        values = ", ".join(f"{i}={name}" for i, name in enumerate(v.values))
        lines.append(f"{v.owner} variable {v.name} in binary, least significant bit first: "
                     f"{bits}; values {values}")
    lines.extend(renaming.comment_lines())
    lines.extend(f"note: {n}" for n in game.notes)
    return lines
