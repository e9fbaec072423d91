"""Reading slugs' input format (``.slugsin``) into a `Game`.

The format is the one of slugs (VerifiableRobotics/slugs, ``doc/input_formats.md``;
../shared/reference/SLUGS.md): sections ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT]
[ENV_TRANS] [SYS_TRANS] [ENV_LIVENESS] [SYS_LIVENESS]``, one variable or one formula per
line, ``#`` starting a comment. Formulas are in prefix notation: ``! a``, ``& a b``,
``| a b``, ``^ a b`` (xor), the constants ``1`` and ``0``, variables, primed variables
``a'`` (the next value). Memory: ``$ n f0 ... f(n-1)`` evaluates the n formulas in order
and stands for the last one; inside them ``? i`` refers to ``fi`` (i smaller than the
current element) of the innermost ``$``. Shared memory cells stay shared in the formula
DAG, so a file's size is what the BDD encoding pays, not its expansion.

Each formula line becomes one `Conjunct` (one liveness line is one justice condition)
whose `span` is the line and whose `text` is the line as written. Scope rules (who may
mention what, as slugs checks them) come from `Game.check_scopes`. Every mistake of a
file is reported at once as `SpecErrors`, each ``path:line:col: error: ...`` with the line
and a caret.

slugs' fast/slow format (``--IROSfastslow``; Raman, Finucane, Kress-Gazit, IROS 2012) is
read too: outputs declared in ``[OUTPUT_S]`` are slow, those in ``[OUTPUT_F]`` (or
``[OUTPUT]``) fast, and a file with slow outputs is solved with that semantics
(`Game.slow_outputs`, `bdd.encoding.fastslow_safety`); no command-line flag is needed.

``.structuredslugs`` (integer variables ``x: 0...7`` and infix formulas with arithmetic)
is read by `mrs_synthesis.structuredslugs`, which compiles to this module's game.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import TYPE_CHECKING

from .errors import ErrorCollector, Source
from .game import Conjunct, Game
from .limits import MAX_DIGITS, MAX_EXPANDED_NODES, MAX_NESTING, too_many_digits
from .logic.formula import (
    FALSE,
    TRUE,
    And,
    Next,
    Not,
    Or,
    Var,
    Xor,
    depth_and_size,
    flatten_chains,
)

if TYPE_CHECKING:
    import os

    from .logic.formula import Formula

Sections = dict[str, list[tuple[int, list["Tok"]]]]    # part -> [(line number, tokens)]

SECTIONS = {
    "INPUT": "inputs",
    "OUTPUT": "outputs",
    "OUTPUT_F": "outputs",
    "OUTPUT_S": "slow_outputs",
    "ENV_INIT": "env_init",
    "SYS_INIT": "sys_init",
    "ENV_TRANS": "env_safety",
    "SYS_TRANS": "sys_safety",
    "ENV_LIVENESS": "env_justice",
    "SYS_LIVENESS": "sys_justice",
}

_BINARY = {"&": "and", "|": "or", "^": "xor"}
_TOKEN = re.compile(r"\S+")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_@.:\[\]]*$")
_NUMBER = re.compile(r"[0-9]+$")


class Tok:
    __slots__ = ("text", "line", "col")

    def __init__(self, text: str, line: int, col: int) -> None:
        self.text = text
        self.line = line
        self.col = col


class ParseFailed(Exception):
    def __init__(self, tok: Tok, message: str, end: bool = False) -> None:
        super().__init__(message)
        self.tok = tok
        self.message = message
        self.end = end


def load_slugsin(path: str | os.PathLike[str]) -> Game:
    """The `Game` of the ``.slugsin`` file at `path`; raises `SpecErrors` or `FileError`."""
    source = Source.read(path)
    return parse_slugsin(source.text, str(path), source=source)


def parse_slugsin(text: str, path: str = "<string>", source: Source | None = None,
                  name: str | None = None) -> Game:
    """The `Game` of slugsin `text` (`path` names it in errors and in `Game.source`)."""
    source = source or Source(text, path)
    errors = ErrorCollector(source)
    sections = split_sections(source, errors)
    game = Game(name=name or game_name(path), source=str(path))
    declared = _declare(game, sections, source, errors)
    for key in ("env_init", "sys_init", "env_safety", "sys_safety", "env_justice", "sys_justice"):
        part = getattr(game, key)
        for line_no, toks in sections.get(key, []):
            formula = parse_line(toks, declared, source, errors)
            if formula is not None:
                part.append(line_conjunct(source, line_no, toks, formula))
    for conjunct, part, message in game.check_scopes():
        errors.add(conjunct.span, f"{message} (section [{section_of(part)}])")
    errors.raise_if_any()
    return game


def line_conjunct(source: Source, line_no: int, toks: list[Tok], formula: Formula) -> Conjunct:
    """The `Conjunct` of `formula`, read from the tokens `toks` of line `line_no`."""
    span = source.span(line_no, toks[0].col, line_no, toks[-1].col + len(toks[-1].text))
    return Conjunct(formula, span, source.line(line_no).strip(), "spec")


def game_name(path: object) -> str:
    base = re.split(r"[/\\]", str(path))[-1]
    for ext in (".slugsin", ".structuredslugs"):
        if base.endswith(ext):
            return base[: -len(ext)] or base
    return base


def section_of(part: str) -> str:
    return next(k for k, v in SECTIONS.items() if v == part)


def split_sections(source: Source, errors: ErrorCollector) -> Sections:
    """{part: [(line number, tokens)]} of the non-empty lines of each section."""
    sections: Sections = {}
    current = None
    for number, raw in enumerate(source.text.splitlines(), start=1):
        line = raw.split("#", 1)[0]
        toks = [Tok(m.group(), number, m.start() + 1) for m in _TOKEN.finditer(line)]
        if not toks:
            continue
        head = line.strip()
        if head.startswith("["):
            key = head[1:-1].strip() if head.endswith("]") else None
            if key not in SECTIONS:
                errors.add(source.span(number, toks[0].col, number, toks[0].col + len(head)),
                           f"unknown section `{head}`; the sections are "
                           + ", ".join(f"[{k}]" for k in SECTIONS))
                current = "?"
                continue
            current = SECTIONS[key]
            sections.setdefault(current, [])
            continue
        if current is None:
            errors.add(source.span(number, toks[0].col, number, toks[0].col + len(toks[0].text)),
                       "a line outside any section; start with a section header such as [INPUT]")
            current = "?"
            continue
        if current != "?":
            sections[current].append((number, toks))
    return sections


def _declare(game: Game, sections: Sections, source: Source, errors: ErrorCollector) -> dict[str, str]:
    """Fill `game.inputs`/`outputs`; the {name: owner} of the declared variables."""
    declared: dict[str, str] = {}
    slow_lines = {number for number, _ in sections.get("slow_outputs", [])}
    outputs = sorted(sections.get("outputs", []) + sections.get("slow_outputs", []),
                     key=lambda line: line[0])        # in file order, fast and slow
    for owner, lines in (("env", sections.get("inputs", [])),
                         ("sys", outputs)):
        for number, toks in lines:
            tok = toks[0]
            span = source.span(number, tok.col, number, tok.col + len(tok.text))
            if len(toks) > 1 or ":" in tok.text:
                errors.add(span, f"`{' '.join(t.text for t in toks)}` is not a Boolean variable "
                           "name (integer variables `x: 0...7` belong in .structuredslugs files)")
                continue
            name = tok.text
            if not _NAME.match(name):
                errors.add(span, f"`{name}` is not a variable name (a letter or `_`, then letters, "
                           "digits, `_`, `@`, `.`)")
                continue
            if name in declared:
                errors.add(span, f"variable `{name}` is declared twice")
                continue
            declared[name] = owner
            (game.inputs if owner == "env" else game.outputs).append(name)
            if number in slow_lines:
                game.slow_outputs.append(name)
    return declared


def parse_line(toks: list[Tok], declared: Mapping[str, object], source: Source,
               errors: ErrorCollector) -> Formula | None:
    """The formula of one line, or None after reporting its error."""
    try:
        formula, used = parse_prefix(toks, declared)
    except ParseFailed as exc:
        tok = exc.tok
        if exc.end:
            span = source.span(tok.line, tok.col + len(tok.text), tok.line, tok.col + len(tok.text) + 1)
        else:
            span = source.span(tok.line, tok.col, tok.line, tok.col + len(tok.text))
        errors.add(span, exc.message)
        return None
    if used < len(toks):
        tok = toks[used]
        errors.add(source.span(tok.line, tok.col, tok.line, tok.col + len(tok.text)),
                   f"unexpected `{tok.text}` after a complete formula (one formula per line)")
        return None
    formula = flatten_chains(formula)
    problem = formula_size_problem(formula)
    if problem:
        errors.add(source.span(toks[0].line, toks[0].col, toks[0].line,
                               toks[0].col + len(toks[0].text)), problem)
        return None
    return formula


def formula_size_problem(formula: Formula) -> str:
    """Why `formula` (chains flattened) is too deep or, written out, too large
    (`mrs_synthesis.limits`), or ""."""
    depth, size = depth_and_size(formula)
    if depth > MAX_NESTING:
        return f"the formula nests {depth} levels deep; at most {MAX_NESTING} are supported"
    if size > MAX_EXPANDED_NODES:
        return (f"the formula has {size} nodes written out as a tree (its shared parts "
                f"repeated); at most {MAX_EXPANDED_NODES} are supported")
    return ""


class _Frame:
    """An operator (or a `$` memory) waiting for its operands."""

    __slots__ = ("op", "need", "args", "tok")

    def __init__(self, op: str, need: int, tok: Tok) -> None:
        self.op = op
        self.need = need
        self.args: list[Formula] = []
        self.tok = tok


def parse_prefix(toks: list[Tok], declared: Mapping[str, object]) -> tuple[Formula, int]:
    """Parse one prefix formula from `toks`; returns (formula, number of tokens used).

    Iterative, so deeply nested formulas (long ``& a & b ...`` chains) need no recursion.
    `declared` maps the variable names that may appear to anything.
    """
    stack: list[_Frame] = []
    memories: list[list[Formula]] = []          # the element lists of the open `$`, innermost last
    i = 0
    while True:
        if i >= len(toks):
            raise ParseFailed(toks[-1], _missing(stack), end=True)
        tok = toks[i]
        i += 1
        t = tok.text
        value: Formula | None = None
        if t == "!":
            stack.append(_Frame("not", 1, tok))
        elif t in _BINARY:
            stack.append(_Frame(_BINARY[t], 2, tok))
        elif t == "$" or t == "?":
            if i >= len(toks) or not _NUMBER.match(toks[i].text):
                raise ParseFailed(toks[i] if i < len(toks) else tok,
                                  f"`{t}` must be followed by a number", end=i >= len(toks))
            if too_many_digits(toks[i].text):
                raise ParseFailed(toks[i], f"a number of {len(toks[i].text)} digits; numbers "
                                  f"have at most {MAX_DIGITS}")
            n = int(toks[i].text)
            i += 1
            if t == "$":
                if n < 1:
                    raise ParseFailed(toks[i - 1], "a memory `$ n` needs n >= 1 formulas")
                frame = _Frame("mem", n, tok)
                stack.append(frame)
                memories.append(frame.args)
            else:
                if not memories:
                    raise ParseFailed(tok, "`?` outside a memory `$ n ...`")
                if n >= len(memories[-1]):
                    raise ParseFailed(toks[i - 1], f"`? {n}` refers to a memory element not defined "
                                      f"yet (defined so far: {len(memories[-1])})")
                value = memories[-1][n]
        elif t == "1":
            value = TRUE
        elif t == "0":
            value = FALSE
        else:
            value = _variable(tok, declared)
        while value is not None:
            if not stack:
                return value, i
            top = stack[-1]
            top.args.append(value)
            if len(top.args) < top.need:
                value = None
                break
            stack.pop()
            if top.op == "mem":
                memories.pop()
            value = _build(top)


def _build(frame: _Frame) -> Formula:
    a = frame.args
    if frame.op == "not":
        return Not(a[0])
    if frame.op == "and":
        return And(a)
    if frame.op == "or":
        return Or(a)
    if frame.op == "xor":
        return Xor(a[0], a[1])
    return a[-1]        # memory: the last element


def _variable(tok: Tok, declared: Mapping[str, object]) -> Formula:
    name = tok.text
    primed = name.endswith("'")
    if primed:
        name = name[:-1]
    if name not in declared:
        if not _NAME.match(name):
            raise ParseFailed(tok, f"unexpected `{tok.text}`; expected an operator (! & | ^ $ ?), "
                              "a constant (1, 0) or a variable")
        names = sorted(declared)
        shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
        raise ParseFailed(tok, f"undeclared variable `{name}`; declared: {shown or 'none'}")
    v = Var(name)
    return Next(v) if primed else v


def _missing(stack: list[_Frame]) -> str:
    if not stack:
        return "empty formula"
    top = stack[-1]
    if top.op == "mem":
        return (f"the formula ends inside `$ {top.need}` after {len(top.args)} of its "
                f"{top.need} elements")
    return f"the formula ends early: `{top.tok.text}` needs {top.need - len(top.args)} more operand(s)"
