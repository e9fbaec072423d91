"""Friendly syntax errors for .mrs, from a table of example mistakes.

As lark's own grammar loader does (`lark.load_grammar.GRAMMAR_ERRORS` with
`UnexpectedInput.match_examples`), each message comes with a few malformed snippets; an
error is given the message of the example that fails in the same parser state, preferring
one that fails on the same token. Unlike `match_examples`, the comparison ignores the
depth of the parser stack, so one example of "missing `;` after `)`" covers
`G(a)` and `G((a))` alike. Unknown operators (`=>`, `~`, `and`, ...) come from a second
table of lexemes. What no example matches gets a message built from the tokens lark
expected.

Messages are templates: ``{token}`` is the unexpected text, ``{prev}`` the token before it,
``{expected}`` what could come, ``{open}`` where the unclosed bracket is, ``{suggest}``
a "did you mean" for misspelt keywords.
"""

from __future__ import annotations

import bisect
import difflib
import re
from collections.abc import Iterable
from functools import cache, lru_cache
from typing import Any

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.lexer import Lexer, LexerThread

from ..errors import Source, SourceSpan, SpecError

# A token the lexer made: lark's `Token`, whose positions (line, column, start_pos, ...) lark
# types Optional though a lexed token has them all; Any, so that their arithmetic checks.
LexedToken = Any
# (1) what lark raises (and passes to on_error) is an UnexpectedToken or an UnexpectedCharacters.

AFTER_PREVIOUS = "after-previous"   # the error is reported just after the previous token

# (key, message template, where, examples); `where` is AFTER_PREVIOUS or "token".
EXAMPLES = [
    ("missing-semicolon", "missing `;` after `{prev}`", AFTER_PREVIOUS, [
        "main R { env { a } }",
        "main R { env { a b; } }",
        "main R { env { R2.a } }",
        "main R { env { a, b } }",
        "main R { gar { G(a -> X b) } }",
        "main R { gar { G(a) G(b); } }",
        "main R { gar { true } }",
        "main R { gar { false } }",
        'map "m.yaml" main R { }',
    ]),
    ("missing-semicolon-section", "missing `;`: `{token}` cannot follow `{prev}`; "
     "end the item with `;`", "token", [
        "main R { env { a; } sys { b } }",
    ]),
    ("unclosed-paren", "missing `)`: the `(` at {open} is not closed", "token", [
        "main R { gar { G(a -> X b; } }",
        "main R { gar { (a; } }",
        "main R { gar { G((a); } }",
    ]),
    ("unclosed-brace", "missing `}}`: the `{{` at {open} is not closed", "token", [
        "main R { gar { a; }",
        "main R {",
        "main R { env { a;",
        "main R { env { a; } sys {",
    ]),
    ("extra-paren", "unbalanced `)`: no `(` is open here", "token", [
        "main R { gar { a); } }",
        "main R { gar { G(a)); } }",
    ]),
    ("missing-operand", "missing a formula after `{prev}`", "token", [
        "main R { gar { a -> ; } }",
        "main R { gar { a && ; } }",
        "main R { gar { a || ; } }",
        "main R { gar { a <-> ; } }",
        "main R { gar { a U ; } }",
        "main R { gar { G ; } }",
        "main R { gar { !; } }",
        "main R { gar { X; } }",
        "main R { gar { (); } }",
    ]),
    ("missing-left-operand", "`{token}` needs a formula on its left", "token", [
        "main R { gar { -> a; } }",
        "main R { gar { && a; } }",
        "main R { gar { || a; } }",
        "main R { gar { U a; } }",
        "main R { gar { (-> a); } }",
    ]),
    ("stray-semicolon", "stray `;`: an item is empty", "token", [
        "main R { gar { a;; } }",
        "main R { gar { ; } }",
        "main R { env { a; }; ; }",
    ]),
    ("not-a-section", "expected a section (`env {{ ... }}`, `sys {{ ... }}`, `asm {{ ... }}`, "
     "`gar {{ ... }}`) or the `}}` that ends the robot, found `{token}`", "token", [
        "main R { G(a); }",
        "main R { !a; }",
        "main R { (a); }",
    ]),
    ("section-without-brace", "a section is `{prev} {{ ... }}`: missing `{{` after `{prev}`",
     "token", [
        "main R { env a; }",
        "main R { gar G a; }",
        "main R { gar ; }",
    ]),
    ("block-without-name", "`main` needs the robot's name: `main R1 {{ ... }}`", "token", [
        "main { }",
        "main ;",
    ]),
    ("block-without-brace", "missing `{{` after `main {prev}`", "token", [
        "main R env { }",
        "main R ;",
    ]),
    ("top-level", "expected `main NAME {{ ... }}` or `map \"FILE\";` at the top level, "
     "found `{token}`{suggest}", "token", [
        "mian R { }",
        "R { }",
        "main R { } G a;",
        "env { a; }",
    ]),
    ("extra-brace", "unbalanced `}}`: no block or section is open here", "token", [
        "main R { } }",
        "}",
    ]),
    ("map-in-block", "`map` goes at the top level of the file, outside the `main` blocks",
     "token", [
        'main R { map "m.yaml"; }',
    ]),
    ("map-without-string", "`map` needs a file name in double quotes: `map \"home.yaml\";`",
     "token", [
        "map home.yaml;",
        "map ;",
    ]),
]

# Unknown operators, by the text at the error position (longest first).
BAD_OPERATORS = [
    ("<==>", "<->", "equivalence"), ("<=>", "<->", "equivalence"), ("==>", "->", "implication"),
    ("-->", "->", "implication"), ("=>", "->", "implication"), ("==", "<->", "equivalence"),
    ("!=", "!(a <-> b)", "inequality"), ("/\\", "&&", "conjunction"),
    ("\\/", "||", "disjunction"), ("[]", "G", "always"), ("<>", "F", "eventually"),
    ("=", "<->", "equivalence"), ("~", "!", "negation"), ("^", "!(a <-> b)", "exclusive or"),
    ("'", "X a", "the next value"), ("-", "->", "implication"), (">", "->", "implication"),
]

# Word operators that lex as names (TLSF's word forms and English).
WORD_OPERATORS = {
    "and": "&&", "AND": "&&", "or": "||", "OR": "||", "not": "!", "NOT": "!",
    "implies": "->", "IMPLIES": "->", "iff": "<->", "EQUIV": "<->", "xor": "!(a <-> b)",
    "next": "X", "always": "G", "eventually": "F", "until": "U",
}

TERMINAL_TEXT = {
    "NAME": "a name", "QNAME": "a name", "STRING": "a file name in quotes",
    "_AND": "&&", "_OR": "||", "$END": "the end of the file",
}
KEYWORDS = ("main", "map")
SECTIONS = ("env", "sys", "asm", "gar")


def describe(exc: UnexpectedInput, source: Source, start: str) -> SpecError:
    """The `SpecError` for lark's `UnexpectedInput` `exc` raised while parsing `source`."""
    ctx = _Context(exc, source)
    split = _name_read_as_operator(ctx)
    if split is not None:
        return split
    if isinstance(exc, UnexpectedCharacters):
        bad = _bad_character(ctx)
        if bad is not None:
            return bad
    else:
        token = exc.token  # type: ignore[attr-defined]  # (1)
        if token.type == "NAME" and str(token) in WORD_OPERATORS and _expects_operator(ctx):
            op = WORD_OPERATORS[str(token)]
            return ctx.error(ctx.token_span(), f"unknown operator `{token}`; write `{op}`")
    glued = _glued_operators(ctx)
    if glued is not None:
        return glued
    key = _match_example(ctx, start)
    if key is not None:
        return _from_template(ctx, key, start)
    return _from_expected(ctx, start)


class _Context:
    """What the messages need to know about one error: its tokens and brackets."""

    def __init__(self, exc: UnexpectedInput, source: Source) -> None:
        self.exc = exc
        self.source = source
        self.pos = _error_pos(exc, source)
        self.tokens = _tokens_before(source.text, self.pos)
        self.prev = self.tokens[-1] if self.tokens else None
        self.expected = set(exc.expected if isinstance(exc, UnexpectedToken) else exc.allowed)  # type: ignore[attr-defined]  # (1)
        self.at_end = isinstance(exc, UnexpectedToken) and exc.token.type == "$END"
        self.line = exc.token.line if isinstance(exc, UnexpectedToken) else exc.line

    def token_text(self) -> str:
        exc = self.exc
        if isinstance(exc, UnexpectedToken):
            if exc.token.type == "$END":
                return "end of file"
            return str(exc.token)
        return self.source.text[self.pos:self.pos + 1]

    def token_span(self) -> SourceSpan:
        exc = self.exc
        if isinstance(exc, UnexpectedToken) and exc.token.type == "$END":
            return self.source.end_span()
        if isinstance(exc, UnexpectedToken):
            t = exc.token
            return SourceSpan(self.source.path, t.line, t.column, t.end_line, t.end_column)
        return SourceSpan(self.source.path, exc.line, exc.column, exc.line, exc.column + 1)

    def after_previous_span(self) -> SourceSpan:
        p = self.prev
        if p is None:
            return self.token_span()
        return SourceSpan(self.source.path, p.end_line, p.end_column, p.end_line, p.end_column + 1)

    def open_bracket(self, opening: str, closing: str) -> LexedToken | None:
        """The innermost bracket `opening` still open before the error, or None."""
        stack: list[LexedToken] = []
        for t in self.tokens:
            if t == opening:
                stack.append(t)
            elif t == closing and stack:
                stack.pop()
        return stack[-1] if stack else None

    def error(self, span: SourceSpan | None, message: str) -> SpecError:
        return SpecError.at(self.source, span, message)


def _error_pos(exc: UnexpectedInput, source: Source) -> int:
    if isinstance(exc, UnexpectedToken):
        if exc.token.type == "$END":
            return len(source.text)
        return exc.token.start_pos
    return exc.pos_in_stream  # type: ignore[return-value]  # (1): it has a position


def _tokens_before(text: str, pos: int) -> list[LexedToken]:
    """The tokens of `text` that end at or before offset `pos` (comments and spaces
    dropped; a character the lexer refuses, an earlier mistake of the file, is skipped)."""
    lexed = _lexed(text)
    lexed.extend(pos)
    return lexed.tokens[:bisect.bisect_right(lexed.ends, pos)]


@lru_cache(maxsize=2)
def _lexed(text: str) -> _Lexed:
    return _Lexed(text)


class _Lexed:
    """The tokens of one text, lexed once and only as far as asked (a file with a hundred
    errors asks for the tokens before each of them, in order): linear in the text."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.tokens: list[LexedToken] = []
        self.ends: list[int] = []
        self.base, self.line, self.col = 0, 1, 1      # where lexing resumes
        self.cut: LexedToken | None = None                 # the last token, if cut at the end

    def _advance(self, to: int) -> None:
        """Move the resume point to offset `to`, keeping its line and column."""
        text = self.text
        newlines = text.count("\n", self.base, to)
        if newlines:
            self.line += newlines
            self.col = to - text.rfind("\n", self.base, to)
        else:
            self.col += to - self.base
        self.base = to

    def extend(self, pos: int) -> None:
        """Lex `text[base:pos]`: the tokens of `text[:pos]` are then known (the last one
        as `text[:pos]` cuts it: it is lexed again when more is asked for)."""
        if self.cut is not None and pos > self.cut.end_pos:
            t = self.tokens.pop()                   # lex the cut token again, whole
            self.ends.pop()
            self.base, self.line, self.col = t.start_pos, t.line, t.column
        self.cut = None
        while self.base < pos:
            part = self.text[self.base:pos]
            try:
                for t in LexerThread.from_text(_basic_lexer(), part).lex(None):
                    self._add(_shifted(t, self.base, self.line, self.col))
            except UnexpectedCharacters as exc:
                skip = self.base + exc.pos_in_stream + 1          # the refused character  # type: ignore[operator]  # as LexedToken's
                if self.tokens and self.ends[-1] > self.base:
                    self._advance(self.ends[-1])
                self._advance(skip)
                continue
            except UnexpectedInput:
                pass
            if self.tokens and self.ends[-1] > self.base:
                self._advance(self.ends[-1])
            if self.tokens and self.ends[-1] == pos < len(self.text):
                self.cut = self.tokens[-1]          # `text[pos]` may continue it
            return

    def _add(self, token: LexedToken) -> None:
        if not self.tokens or token.start_pos >= self.ends[-1]:
            self.tokens.append(token)
            self.ends.append(token.end_pos)


@cache
def _basic_lexer() -> Lexer:
    """The grammar's plain (not contextual) lexer, built once: `Lark.lex` builds one per
    call when the parser's lexer is contextual."""
    from .parser import grammar
    return grammar()._build_lexer()


def _shifted(t: LexedToken, base: int, line0: int, col0: int) -> LexedToken:
    """Token `t` lexed from `text[base:]`, placed in the whole text (which has line `line0`
    and column `col0` at `base`)."""
    if base == 0:
        return t
    def col(line: int, column: int) -> int:
        return column + col0 - 1 if line == 1 else column
    return Token(t.type, str(t), t.start_pos + base, t.line + line0 - 1, col(t.line, t.column),
                 t.end_line + line0 - 1, col(t.end_line, t.end_column), t.end_pos + base)


def unclosed_block(source: Source, keyword: LexedToken) -> SpecError:
    """The error of a `main` (or `map`) token `keyword` met inside a block: the block (or
    section) before it is not closed."""
    ctx_tokens = _tokens_before(source.text, keyword.start_pos)
    stack: list[LexedToken] = []
    for t in ctx_tokens:
        if t == "{":
            stack.append(t)
        elif t == "}" and stack:
            stack.pop()
    where = f" at {stack[0].line}:{stack[0].column}" if stack else ""
    span = SourceSpan(source.path, keyword.line, keyword.column, keyword.end_line,
                      keyword.end_column)
    return SpecError.at(source, span, f"missing `}}` before `{keyword}`: the `{{`{where} "
                        "is not closed")


def _name_read_as_operator(ctx: _Context) -> SpecError | None:
    """`a R2.Mail`: after a formula, the contextual lexer reads the `R` of `R2.Mail` as the
    release operator, and fails at the `2`. Report the whole name instead."""
    p = ctx.prev
    text = ctx.source.text
    if p is None or p.type not in ("R", "U", "W") or p.end_pos != ctx.pos:
        return None
    m = re.compile(r"[A-Za-z][A-Za-z0-9_]*(\.[A-Za-z][A-Za-z0-9_]*)?").match(text, p.start_pos)
    if m is None or m.end() <= ctx.pos:
        return None
    word = m.group(0)
    before = ctx.tokens[-2] if len(ctx.tokens) >= 2 else None
    span = SourceSpan(ctx.source.path, p.line, p.column, p.line, p.column + len(word))
    if before is not None and (before.type in ("NAME", "QNAME", "RPAR", "TRUE", "FALSE")):
        return ctx.error(span, f"missing `;` (or an operator) between `{before}` and `{word}`")
    return ctx.error(span, f"unexpected `{word}`")


def _glued_operators(ctx: _Context) -> SpecError | None:
    """`FG p`, `XX p`: prefix operators written without spaces lex as one name."""
    p = ctx.prev
    if p is None or p.type != "NAME" or not re.fullmatch(r"[XGF]{2,}", str(p)) or str(p) == "GF":
        return None
    if not _expects_operator(ctx):
        return None
    spaced = " ".join(str(p))
    span = SourceSpan(ctx.source.path, p.line, p.column, p.end_line, p.end_column)
    return ctx.error(span, f"`{p}` is read as a name; write the operators apart: `{spaced} ...`")


def _expects_operator(ctx: _Context) -> bool:
    return "SEMICOLON" in ctx.expected and ("_AND" in ctx.expected or "U" in ctx.expected)


@cache
def _example_signatures() -> tuple[tuple[str, int, str, str], ...]:
    """(key, parser state, unexpected text, previous token) of every example, parsed once."""
    from .parser import grammar
    out: list[tuple[str, int, str, str]] = []
    for key, _, _, examples in EXAMPLES:
        for text in examples:
            try:
                grammar().parse(text, start="start")
            except UnexpectedInput as exc:
                ctx = _Context(exc, Source(text))
                prev = str(ctx.prev) if ctx.prev is not None else ""
                out.append((key, exc.state.position, ctx.token_text(), prev))
                continue
            raise AssertionError(f"syntax example {text!r} ({key}) parses")
    return tuple(out)


def _match_example(ctx: _Context, start: str) -> str | None:
    """The key of the best example failing in the same parser state: one with the same
    unexpected text and previous token, else the same previous token, else the same
    unexpected text, else the first."""
    if start != "start" or ctx.exc.state is None:
        return None
    state, text = ctx.exc.state.position, ctx.token_text()
    prev = str(ctx.prev) if ctx.prev is not None else ""
    best, best_score = None, -1
    for key, ex_state, ex_text, ex_prev in _example_signatures():
        if ex_state != state:
            continue
        score = 2 * (ex_prev == prev) + (ex_text == text)
        if score > best_score:
            best, best_score = key, score
    return best


def _template(key: str) -> tuple[str, str]:
    for k, message, where, _ in EXAMPLES:
        if k == key:
            return message, where
    raise AssertionError(f"no syntax example {key!r}")


def _from_template(ctx: _Context, key: str, start: str) -> SpecError:
    if key == "section-without-brace" and not difflib.get_close_matches(
            str(ctx.prev), SECTIONS, n=1, cutoff=0.5):
        message, _ = _template("not-a-section")
        p = ctx.prev
        span = SourceSpan(ctx.source.path, p.line, p.column, p.end_line, p.end_column)  # type: ignore[union-attr]  # the key needs a previous token
        return ctx.error(span, message.format(token=str(p)))
    message, where = _template(key)
    if key == "unclosed-paren":
        bracket = ctx.open_bracket("(", ")")
        if bracket is None:
            return _from_expected(ctx, start)
        fields: dict[str, str] = {"open": f"{bracket.line}:{bracket.column}"}
    elif key == "unclosed-brace":
        bracket = ctx.open_bracket("{", "}")
        if bracket is None:
            return _from_expected(ctx, start)
        fields = {"open": f"{bracket.line}:{bracket.column}"}
    else:
        fields = {}
    token = ctx.token_text()
    suggest = ""
    close = difflib.get_close_matches(token, KEYWORDS, n=1)
    if close:
        suggest = f"; did you mean `{close[0]}`?"
    fields.update(token=token, prev=str(ctx.prev) if ctx.prev is not None else "",
                  suggest=suggest)
    span = ctx.after_previous_span() if where == AFTER_PREVIOUS else ctx.token_span()
    return ctx.error(span, message.format(**fields))


def _bad_character(ctx: _Context) -> SpecError | None:
    text = ctx.source.text[ctx.pos:]
    span = ctx.token_span()
    if text.startswith('"'):
        return ctx.error(span, "unterminated string: a file name ends with `\"` on the same line")
    for bad, good, meaning in BAD_OPERATORS:
        if text.startswith(bad):
            span = SourceSpan(span.path, span.line, span.col, span.line, span.col + len(bad))
            return ctx.error(span, f"unknown operator `{bad}`; {meaning} is `{good}`")
    char = text[:1]
    if char.isalnum() or char in "._;,(){}!&|":
        return None          # a known character in the wrong place: a parse error
    shown = repr(char) if not char.isprintable() or char.isspace() else f"`{char}`"
    return ctx.error(span, f"unexpected character {shown}; formulas use names, "
                     "`! && || -> <-> X G F U W R true false` and parentheses")


def _from_expected(ctx: _Context, start: str) -> SpecError:
    """A message from what lark expected, for errors no example matches."""
    expected = ctx.expected
    token = ctx.token_text()
    if "RPAR" in expected and token in (";", "}", ",", "end of file"):
        bracket = ctx.open_bracket("(", ")")
        where = f" at {bracket.line}:{bracket.column}" if bracket is not None else ""
        return ctx.error(ctx.token_span(), f"missing `)`: the `(`{where} is not closed")
    if token == "}" and ctx.open_bracket("{", "}") is None:
        message, _ = _template("extra-brace")
        return ctx.error(ctx.token_span(), message.format())
    if "SEMICOLON" in expected and ctx.prev is not None and (
            token in ("}", "end of file") or ctx.line > ctx.prev.end_line):
        return ctx.error(ctx.after_previous_span(), f"missing `;` after `{ctx.prev}`")
    if ctx.at_end and "RBRACE" in expected:
        brace = ctx.open_bracket("{", "}")
        where = f" at {brace.line}:{brace.column}" if brace is not None else ""
        return ctx.error(ctx.token_span(), f"missing `}}`: the `{{`{where} is not closed")
    if start != "start":
        expected = expected - {"SEMICOLON", "COMMA"}
    names = sorted({_terminal_text(t) for t in expected})
    return ctx.error(ctx.token_span(),
                     f"unexpected `{token}`; expected " + _or_list(names))


def _terminal_text(name: str) -> str:
    if name in TERMINAL_TEXT:
        return TERMINAL_TEXT[name]
    from .parser import grammar
    for t in grammar().terminals:
        if t.name == name:
            return f"`{t.pattern.value}`"
    return name


def _or_list(items: Iterable[str]) -> str:
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " or " + items[-1]
