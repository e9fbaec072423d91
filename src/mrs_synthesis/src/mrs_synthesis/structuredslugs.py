"""Reading slugs' structured input format (``.structuredslugs``) into a `Game`.

The format of slugs' ``tools/StructuredSlugsParser/compiler.py`` (VerifiableRobotics/slugs),
which compiles it to ``.slugsin``; this module does the same compilation, so that a game
read from a ``.structuredslugs`` file is the game of its compiled ``.slugsin`` (a test
compares the BDDs of every part on the benchmark corpus):

- Declarations: a Boolean variable ``name``, or an integer ``name: min...max``, encoded as
  ``value - min`` in binary on the smallest number of bits n with 2^n > max - min, least
  significant first, named ``name@0.min.max``, ``name@1``, ... (the first bit carries the
  range). When 2^n is not the range's size, the range is enforced: in ``[ENV_INIT]`` and
  ``[ENV_TRANS]`` (next value) for inputs, ``[SYS_INIT]`` and ``[SYS_TRANS]`` for outputs.
- Formulas, one per line, infix, loosest first: ``<->`` (also ``<-->``), ``->`` (``-->``),
  ``^``, ``|`` (``||``, ``\\/``), ``&`` (``&&``, ``/\\``), then the prefix ``!`` (``~``) and
  ``X`` (``next``); all binary operators associate to the left. Atoms: ``TRUE``,
  ``FALSE``, Boolean variables (``a``, ``a'``), brackets ``( )`` and ``[ ]``, and
  comparisons ``e1 op e2`` (``= != < <= > >=``) of natural-number expressions made of
  integer variables (``x``, ``x'``), numerals and ``+``. Arithmetic is unbounded (sums get
  a carry bit; a comparison pads the shorter side with zeros), as in slugs' compiler.
  Subtraction and multiplication are refused, as slugs refuses them.
- A line that already is a slugsin prefix formula is taken as such (slugs does the same).

Errors are `SpecErrors` positioned ``path:line:col`` with the line and a caret.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from .errors import ErrorCollector, Source
from .game import Conjunct, Game
from .limits import MAX_DIGITS, MAX_NESTING, MAX_SUM_TERMS, recursion_limit, too_many_digits
from .logic.formula import FALSE, TRUE, Iff, Implies, Next, Var, Xor, conj, disj, flatten_chains, neg
from .slugsin import (
    SECTIONS,
    ParseFailed,
    formula_size_problem,
    game_name,
    line_conjunct,
    parse_prefix,
    section_of,
    split_sections,
)

if TYPE_CHECKING:
    import os

    from .logic.formula import Formula
    from .slugsin import Sections, Tok

Bits = list["Formula"]              # a natural number, bit-blasted, least significant first
# A parse result (kind, value, column): value a Formula for kind "bool", Bits for "num".
Result = tuple[str, Any, int]
Token = tuple[str, str, int]        # (kind, text, column)

_DECL = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_.]*)\s*(?::\s*(-?\d+)\s*\.\.\.\s*(-?\d+)\s*)?$")
_TOKENS = re.compile(r"\s*(?:(?P<word>[A-Za-z_.'@][A-Za-z0-9_.'@]*)|(?P<num>\d+)|"
                     r"(?P<op><-->|<->|-->|->|&&|\|\||/\\|\\/|!=|<=|>=|[!~&|^()\[\]=<>+*-]))")
_BINARY = [("<->", ("<->", "<-->")), ("->", ("->", "-->")), ("^", ("^",)),
           ("|", ("|", "||", "\\/")), ("&", ("&", "&&", "/\\"))]
_COMPARE = ("=", "!=", "<", "<=", ">", ">=")


class IntDecl:
    """An integer variable: its range and bits (least significant first)."""

    def __init__(self, name: str, low: int, high: int, owner: str) -> None:
        self.name, self.low, self.high, self.owner = name, low, high, owner
        n = 0
        while 2 ** n <= high - low:
            n += 1
        self.bits = [f"{name}@{i}" + (f".{low}.{high}" if i == 0 else "") for i in range(n)]


def load_structuredslugs(path: str | os.PathLike[str]) -> Game:
    """The `Game` of the ``.structuredslugs`` file at `path` (`SpecErrors`/`FileError`)."""
    source = Source.read(path)
    return parse_structuredslugs(source.text, str(path), source=source)


def parse_structuredslugs(text: str, path: str = "<string>", source: Source | None = None) -> Game:
    source = source or Source(text, path)
    errors = ErrorCollector(source)
    sections = split_sections(source, errors)
    game = Game(name=game_name(path), source=str(path))
    booleans, integers = _declare(game, sections, source, errors)
    compiler = _Compiler(booleans, integers)
    for key in ("env_init", "sys_init", "env_safety", "sys_safety", "env_justice", "sys_justice"):
        for line_no, toks in sections.get(key, []):
            formula = _line_formula(source, line_no, toks, booleans, compiler, errors)
            if formula is not None:
                getattr(game, key).append(line_conjunct(source, line_no, toks, formula))
    for decl in integers.values():
        _add_range(game, decl)
    for conjunct, part, message in game.check_scopes():
        errors.add(conjunct.span, f"{message} (section [{section_of(part)}])")
    errors.raise_if_any()
    return game


def _declare(game: Game, sections: Sections, source: Source, errors: ErrorCollector,
             ) -> tuple[dict[str, str], dict[str, IntDecl]]:
    booleans: dict[str, str] = {}
    integers: dict[str, IntDecl] = {}
    for key, owner in (("inputs", "env"), ("outputs", "sys")):
        for number, toks in sections.get(key, []):
            raw = source.line(number).split("#", 1)[0]
            col = toks[0].col
            span = source.span(number, col, number, col + len(raw.strip()))
            m = _DECL.match(raw)
            if not m:
                errors.add(span, f"`{raw.strip()}` is not a declaration (`name` or `name: min...max`; "
                           "names may not contain `@` or `'`)")
                continue
            name = m.group(1)
            long = next((g for g in m.groups()[1:] if g is not None and too_many_digits(g)), None)
            if long is not None:
                errors.add(span, f"a number of {len(long.lstrip('-'))} digits; numbers have at "
                           f"most {MAX_DIGITS}")
                continue
            if name in booleans or name in integers:
                errors.add(span, f"variable `{name}` is declared twice")
                continue
            variables = game.inputs if owner == "env" else game.outputs
            if m.group(2) is None:
                booleans[name] = owner
                variables.append(name)
                continue
            low, high = int(m.group(2)), int(m.group(3))
            if low > high:
                errors.add(span, f"the range {low}...{high} of `{name}` is empty")
                continue
            if low < 0:
                errors.add(span, f"the range of `{name}` starts below 0; slugs' integers are natural numbers")
                continue
            integers[name] = IntDecl(name, low, high, owner)
            variables.extend(integers[name].bits)
            for b in integers[name].bits:
                booleans[b] = owner
    return booleans, integers


def _add_range(game: Game, decl: IntDecl) -> None:
    """slugs' range constraint `value - min <= max - min` when the bits allow more."""
    if 2 ** len(decl.bits) == decl.high - decl.low + 1:
        return
    size = decl.high - decl.low + 1
    for part, primed in (("init", False), ("safety", True)):
        f: Formula = FALSE
        for i, bit in enumerate(decl.bits):
            v: Formula = Var(bit)
            v = Next(v) if primed else v
            f = disj(neg(v), f) if (size >> i) & 1 else conj(neg(v), f)
        key = ("env_" if decl.owner == "env" else "sys_") + part
        text = f"{decl.low}<={decl.name}{chr(39) if primed else ''}<={decl.high}"
        getattr(game, key).append(Conjunct(f, None, f"range of {decl.name}: {text}", "range"))


def _line_formula(source: Source, line_no: int, toks: list[Tok], booleans: dict[str, str],
                  compiler: _Compiler, errors: ErrorCollector) -> Formula | None:
    """A line's formula: prefix slugsin if it parses as such, else infix."""
    formula: Formula | None = None
    try:
        prefix, used = parse_prefix(toks, booleans)
        if used == len(toks):
            formula = flatten_chains(prefix)
    except ParseFailed:
        pass
    if formula is None:
        raw = source.line(line_no).split("#", 1)[0]
        try:
            # the parser recurses about ten frames per level of nesting, which it bounds
            with recursion_limit(12 * MAX_NESTING + 1000):
                formula = _Parser(raw, booleans, compiler).formula()
        except _InfixError as exc:
            col = exc.col
            errors.add(source.span(line_no, col, line_no, col + max(1, exc.width)), exc.message)
            return None
    problem = formula_size_problem(formula)
    if problem:
        errors.add(source.span(line_no, toks[0].col, line_no, toks[0].col + len(toks[0].text)), problem)
        return None
    return formula


class _InfixError(Exception):
    def __init__(self, message: str, col: int, width: int = 1) -> None:
        super().__init__(message)
        self.message, self.col, self.width = message, col, width


class _Parser:
    """Precedence climbing over one line: (kind, value) results, kind "bool" or "num"."""

    def __init__(self, text: str, booleans: dict[str, str], compiler: _Compiler) -> None:
        self.toks: list[Token] = []
        pos = 0
        while pos < len(text):
            m = _TOKENS.match(text, pos)
            if not m or m.end() == pos:
                if text[pos:].strip() == "":
                    break
                start = len(text) - len(text[pos:].lstrip())
                raise _InfixError(f"unexpected character `{text[start]}`", start + 1)
            kind = m.lastgroup
            self.toks.append((kind, m.group(kind), m.start(kind) + 1))  # type: ignore[arg-type]  # a group matched
            pos = m.end()
        self.end_col = len(text.rstrip()) + 1
        self.i = 0
        self.depth = 0              # nesting of brackets and prefix operators now
        self.booleans = booleans
        self.c = compiler

    def peek(self) -> Token:
        return self.toks[self.i] if self.i < len(self.toks) else ("end", "", self.end_col)

    def take(self) -> Token:
        tok = self.peek()
        self.i += 1
        return tok

    def formula(self) -> Formula:
        kind, value, col = self.expr(0)
        if self.i < len(self.toks):
            _, text, c = self.peek()
            raise _InfixError(f"unexpected `{text}` after a complete formula", c, len(text))
        if kind != "bool":
            raise _InfixError("a number is not a formula (compare it: `x = 3`)", col)
        return value

    def expr(self, level: int) -> Result:
        if level == len(_BINARY):
            return self.comparison()
        left = self.expr(level + 1)
        name, spellings = _BINARY[level]
        while self.peek()[0] == "op" and self.peek()[1] in spellings:
            _, op, col = self.take()
            right = self.expr(level + 1)
            self._boolean(left, op, col)
            self._boolean(right, op, col)
            left = ("bool", self.c.boolean(name, left[1], right[1]), left[2])
        return left

    def comparison(self) -> Result:
        left = self.sum()
        if self.peek()[0] == "op" and self.peek()[1] in _COMPARE:
            _, op, col = self.take()
            right = self.sum()
            for side in (left, right):
                if side[0] != "num":
                    raise _InfixError(f"`{op}` compares numbers, not formulas", side[2])
            return ("bool", self.c.compare(op, left[1], right[1]), left[2])
        return left

    def sum(self) -> Result:
        left = self.unary()
        terms = 1
        while self.peek()[0] == "op" and self.peek()[1] in "+-*":
            _, op, col = self.take()
            if op != "+":
                raise _InfixError(f"`{op}` is not supported (slugs' compiler supports only `+`)", col)
            terms += 1
            if terms > MAX_SUM_TERMS:
                raise _InfixError(f"a sum of more than {MAX_SUM_TERMS} terms", col)
            right = self.unary()
            for side in (left, right):
                if side[0] != "num":
                    raise _InfixError("`+` adds numbers, not formulas", side[2])
            left = ("num", self.c.add(left[1], right[1]), left[2])
        return left

    def unary(self) -> Result:
        self.depth += 1
        try:
            return self._unary()
        finally:
            self.depth -= 1

    def _unary(self) -> Result:
        kind, text, col = self.take()
        if self.depth > MAX_NESTING:
            raise _InfixError(f"formula nested too deeply (more than {MAX_NESTING} levels)", col)
        if kind == "op" and text in ("!", "~"):
            inner = self.unary()
            self._boolean(inner, text, col)
            return ("bool", neg(inner[1]), col)
        if kind == "word" and text in ("X", "next"):
            inner = self.unary()
            self._boolean(inner, text, col)
            return ("bool", self.c.next(inner[1], col), col)
        if kind == "op" and text in ("(", "["):
            inner = self.expr(0)
            close = ")" if text == "(" else "]"
            k2, t2, c2 = self.take()
            if t2 != close:
                raise _InfixError(f"expected `{close}` to close the `{text}` at column {col}", c2, len(t2))
            return inner
        if kind == "num":
            if too_many_digits(text):
                raise _InfixError(f"a number of {len(text)} digits; numbers have at most "
                                  f"{MAX_DIGITS}", col, len(text))
            return ("num", self.c.numeral(int(text)), col)
        if kind == "word":
            return self.atom(text, col)
        if kind == "end":
            raise _InfixError("the formula ends early", col)
        raise _InfixError(f"unexpected `{text}`", col, len(text))

    def atom(self, text: str, col: int) -> Result:
        if text in ("TRUE", "FALSE"):
            return ("bool", TRUE if text == "TRUE" else FALSE, col)
        if text in ("F", "G", "U", "W"):
            raise _InfixError(f"temporal operator `{text}` is not allowed in a GR(1) section", col)
        primed = text.endswith("'")
        name = text[:-1] if primed else text
        if name in self.c.integers:
            return ("num", self.c.integer(name, primed), col)
        if name in self.booleans:
            v = Var(name)
            return ("bool", Next(v) if primed else v, col)
        known = sorted(n for n in self.booleans if "@" not in n) + sorted(self.c.integers)
        shown = ", ".join(known[:12]) + (", ..." if len(known) > 12 else "")
        raise _InfixError(f"undeclared variable `{name}`; declared: {shown or 'none'}", col, len(text))

    @staticmethod
    def _boolean(side: Result, op: str, col: int) -> None:
        if side[0] != "bool":
            raise _InfixError(f"`{op}` needs formulas, not numbers (compare numbers: `x = 3`)", side[2])


class _Compiler:
    """Bit-blasting of natural-number expressions: lists of formulas, least significant first."""

    def __init__(self, booleans: dict[str, str], integers: dict[str, IntDecl]) -> None:
        self.booleans = booleans
        self.integers = integers

    def integer(self, name: str, primed: bool) -> Bits:
        decl = self.integers[name]
        bits: Bits = [Next(Var(b)) if primed else Var(b) for b in decl.bits]
        return self.add(bits, self.numeral(decl.low)) if decl.low else bits

    @staticmethod
    def numeral(n: int) -> Bits:
        if n < 0:
            raise _InfixError("negative numbers are not supported", 1)
        bits: Bits = []
        while n:
            bits.append(TRUE if n & 1 else FALSE)
            n >>= 1
        return bits

    @staticmethod
    def add(a: Sequence[Formula], b: Sequence[Formula]) -> Bits:
        """Ripple-carry sum with a final carry bit (unbounded, as slugs)."""
        if not a:
            return list(b)
        if not b:
            return list(a)
        if len(b) < len(a):
            a, b = b, a
        out: Bits = []
        carry: Formula = FALSE
        for i, bi in enumerate(b):
            ai = a[i] if i < len(a) else FALSE
            out.append(_xor(_xor(ai, bi), carry))
            carry = disj(conj(ai, bi), conj(carry, disj(ai, bi)))
        out.append(carry)
        return out

    @staticmethod
    def compare(op: str, a: Sequence[Formula], b: Sequence[Formula]) -> Formula:
        n = max(len(a), len(b))
        a = list(a) + [FALSE] * (n - len(a))
        b = list(b) + [FALSE] * (n - len(b))
        if op in ("=", "!="):
            eq = conj([neg(_xor(x, y)) for x, y in zip(a, b)])
            return eq if op == "=" else neg(eq)
        lt_ab: Formula = FALSE          # from the least significant bit up
        lt_ba: Formula = FALSE
        for x, y in zip(a, b):
            same = neg(_xor(x, y))
            lt_ab = disj(conj(neg(x), y), conj(same, lt_ab))
            lt_ba = disj(conj(neg(y), x), conj(same, lt_ba))
        return {"<": lt_ab, "<=": neg(lt_ba), ">": lt_ba, ">=": neg(lt_ab)}[op]

    @staticmethod
    def boolean(name: str, a: Formula, b: Formula) -> Formula:
        if name == "&":
            return conj(a, b)
        if name == "|":
            return disj(a, b)
        if name == "^":
            return _xor(a, b)
        if name == "->":
            return Implies(a, b)
        return Iff(a, b)

    @staticmethod
    def next(f: Formula, col: int) -> Formula:
        from .logic.formula import next_depth
        if next_depth(f) > 0:
            raise _InfixError("X of a formula that already uses next values", col)
        return Next(f)


def _xor(a: Formula, b: Formula) -> Formula:
    if a == FALSE:
        return b
    if b == FALSE:
        return a
    if a == TRUE:
        return neg(b)
    if b == TRUE:
        return neg(a)
    return Xor(a, b)


__all__ = ["load_structuredslugs", "parse_structuredslugs", "SECTIONS"]
