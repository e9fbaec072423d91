"""The .mrs parser: text -> a syntax tree of blocks, sections and formulas with positions.

The grammar is `mrs.lark` (LALR, contextual lexer). This module is the single boundary
where lark's exceptions become `SpecErrors` (with the friendly messages of `syntax_errors`);
nothing lark-specific leaves it. Formulas are the shared AST of `logic.formula`, every node
carrying its `SourceSpan`. Names are not checked here (see `resolve`).
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from dataclasses import dataclass, field
from functools import cache
from typing import Any, overload

from lark import Lark, Token, Transformer_NonRecursive, v_args
from lark import __version__ as LARK_VERSION
from lark.exceptions import UnexpectedInput, VisitError
from lark.tree import Meta

from ..errors import ErrorCollector, Source, SourceSpan, SpecError, SpecErrors
from ..limits import MAX_NESTING
from ..logic.formula import (
    FALSE,
    TRUE,
    And,
    Finally,
    Formula,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Release,
    Until,
    Var,
    WeakUntil,
)
from . import syntax_errors
from .recovery import Recovery


@dataclass
class Statement:
    """One `;`-terminated item of a section: one formula, or several separated by `,`."""

    formulas: list[Formula]
    span: SourceSpan | None


@dataclass
class Section:
    name: str
    name_span: SourceSpan
    statements: list[Statement]
    span: SourceSpan | None


@dataclass
class Block:
    """A `main NAME { ... }` block: one robot."""

    name: str
    name_span: SourceSpan
    sections: list[Section]
    span: SourceSpan | None


@dataclass
class MapDecl:
    path: str
    span: SourceSpan | None


@dataclass
class SpecFile:
    source: Source
    blocks: list[Block] = field(default_factory=list)
    maps: list[MapDecl] = field(default_factory=list)
    syntax_errors: list[SpecError] = field(default_factory=list)   # with parse_spec(recover=True)
    skipped: list[tuple[int, int]] = field(default_factory=list)         # (start, end) offsets left out


GRAMMAR_OPTIONS = dict(parser="lalr", lexer="contextual", start=["start", "formula_only"],
                       propagate_positions=True, maybe_placeholders=False)


@cache
def grammar() -> Lark:
    """The LALR parser of mrs.lark, once per process, from the per-user parser cache.

    Building the LALR tables takes 0.1-0.8 s (most of a small spec's start-up); loading
    them takes 7 ms. The cache file (`Lark.save`, a pickle) lives in the user's cache
    folder (`$MRS_CACHE_DIR`, else `$XDG_CACHE_HOME/mrs`, else `~/.cache/mrs`), named by
    the sha256 of the grammar text, the options, lark's and Python's versions, so an edited
    grammar never loads stale tables; it is written to a temporary file and renamed, so a
    concurrent run never reads half a file. Without a usable cache folder the parser is
    built each time. Nothing generated is committed (STYLE.md "Grammars").
    """
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mrs.lark")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    key = hashlib.sha256("\0".join([text, repr(sorted(GRAMMAR_OPTIONS.items())), LARK_VERSION,
                                     sys.version]).encode()).hexdigest()[:24]
    folder = _cache_folder()
    cached = os.path.join(folder, f"mrs-lark-{key}.pickle") if folder else None
    if cached and os.path.isfile(cached):
        try:
            with open(cached, "rb") as f:
                return Lark.load(f)
        except Exception:   # noqa: BLE001  a damaged or foreign cache file is rebuilt, whatever
            pass            # unpickling it raised; it never decides whether a spec parses
    parser = Lark(text, **GRAMMAR_OPTIONS)
    if cached:
        _save(parser, folder, cached)  # type: ignore[arg-type]  # a cache file is in a folder
    return parser


def _cache_folder() -> str | None:
    folder = os.environ.get("MRS_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "mrs")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return None
    return folder


def _save(parser: Lark, folder: str, path: str) -> None:
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".mrs-lark-", suffix=".tmp")
    except OSError:
        return
    try:
        with os.fdopen(fd, "wb") as f:
            parser.save(f)
        os.replace(tmp, path)
    except OSError:
        try:
            os.unlink(tmp)
        except OSError:
            pass


def parse_spec(source: Source, recover: bool = False) -> SpecFile:
    """Parse a whole .mrs `Source` into a `SpecFile`; raises `SpecErrors`.

    With `recover`, syntax errors do not stop the parse (`recovery`): the `SpecFile` of
    what could be read is returned with every syntax error in `syntax_errors` (raises only
    when nothing could be read at all)."""
    return _parse(source, "start", recover)


def parse_formula(text: str | Source, path: str = "<string>") -> Formula:
    """One formula in .mrs syntax -> `Formula` (nodes carry spans); raises `SpecErrors`."""
    source = text if isinstance(text, Source) else Source(text, path)
    return _parse(source, "formula_only")


def _parse(source: Source, start: str, recover: bool = False) -> Any:
    rec = Recovery(source, start) if recover else None
    try:
        tree = grammar().parse(source.text, start=start,
                               on_error=rec.on_error if rec is not None else None)
    except UnexpectedInput as exc:
        if rec is None:
            raise SpecErrors([syntax_errors.describe(exc, source, start)]) from None
        raise SpecErrors(rec.errors or [syntax_errors.describe(exc, source, start)]) from None
    builder = _Builder(source)
    try:
        result = builder.transform(tree)
    except VisitError as exc:        # a bug in a callback, not a user error
        raise exc.orig_exc from None
    errors = ErrorCollector(source)
    formulas = [result] if start == "formula_only" else [
        f for b in result.blocks for s in b.sections for st in s.statements for f in st.formulas]
    for f in formulas:
        depth_span = _too_deep(f)
        if depth_span is not None:
            errors.add(depth_span, f"formula nested too deeply (more than {MAX_NESTING} levels)")
    if rec is not None and errors:
        errors.extend(rec.errors)       # a too deep formula stops before the name checks
    errors.raise_if_any()
    if rec is not None:
        result.syntax_errors = list(rec.errors)
        result.skipped = list(rec.skipped)
    return result


def _too_deep(formula: Formula) -> SourceSpan | None:
    """The span of the first node nested deeper than MAX_NESTING, or None (iterative)."""
    stack = [(formula, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_NESTING:
            return node.span
        stack.extend((c, depth + 1) for c in node.children)
    return None


@overload
def span_of(source: Source, meta_or_token: Token) -> SourceSpan: ...
@overload
def span_of(source: Source, meta_or_token: Meta) -> SourceSpan | None: ...
def span_of(source: Source, meta_or_token: Meta | Token) -> SourceSpan | None:
    """The `SourceSpan` of a lark token or rule meta."""
    m = meta_or_token
    if isinstance(m, Token):     # a token of the input has a position (lark types it Optional)
        return SourceSpan(source.path, m.line, m.column, m.end_line, m.end_column)  # type: ignore[arg-type]
    if getattr(m, "empty", False):
        return None
    return SourceSpan(source.path, m.line, m.column, m.end_line, m.end_column)


@v_args(meta=True)
class _Builder(Transformer_NonRecursive):
    """Turns lark's tree into `SpecFile` and `Formula` nodes (spans from `meta`)."""

    def __init__(self, source: Source) -> None:
        super().__init__()
        self.source = source

    def _span(self, meta: Meta) -> SourceSpan | None:
        return span_of(self.source, meta)

    # --- structure ---
    def start(self, meta: Meta, items: list[MapDecl | Block]) -> SpecFile:
        spec = SpecFile(self.source)
        for item in items:
            (spec.maps if isinstance(item, MapDecl) else spec.blocks).append(item)  # type: ignore[arg-type]
        return spec

    def formula_only(self, meta: Meta, children: list[Formula]) -> Formula:
        return children[0]

    def map_decl(self, meta: Meta, children: list[Token]) -> MapDecl:
        return MapDecl(str(children[0])[1:-1], self._span(meta))

    def block(self, meta: Meta, children: list[Any]) -> Block:
        name, *sections = children
        return Block(str(name), span_of(self.source, name), sections, self._span(meta))

    def section(self, meta: Meta, children: list[Any]) -> Section:
        name, *statements = children
        return Section(str(name), span_of(self.source, name), statements, self._span(meta))

    def statement(self, meta: Meta, formulas: list[Formula]) -> Statement:
        return Statement(list(formulas), self._span(meta))

    # --- formulas ---
    def var(self, meta: Meta, children: list[Token]) -> Formula:
        return Var(str(children[0]), span=self._span(meta))

    def true(self, meta: Meta, children: list[Any]) -> Formula:
        return TRUE.with_span(self._span(meta))

    def false(self, meta: Meta, children: list[Any]) -> Formula:
        return FALSE.with_span(self._span(meta))

    def not_(self, meta: Meta, children: list[Formula]) -> Formula:
        return Not(children[0], span=self._span(meta))

    def next_(self, meta: Meta, children: list[Formula]) -> Formula:
        return Next(children[0], span=self._span(meta))

    def globally(self, meta: Meta, children: list[Formula]) -> Formula:
        return Globally(children[0], span=self._span(meta))

    def eventually(self, meta: Meta, children: list[Formula]) -> Formula:
        return Finally(children[0], span=self._span(meta))

    def globally_finally(self, meta: Meta, children: list[Formula]) -> Formula:
        span = self._span(meta)
        return Globally(Finally(children[0], span=span), span=span)

    def and_(self, meta: Meta, children: list[Formula]) -> Formula:
        return And(children, span=self._span(meta))

    def or_(self, meta: Meta, children: list[Formula]) -> Formula:
        return Or(children, span=self._span(meta))

    def implies(self, meta: Meta, children: list[Formula]) -> Formula:
        return Implies(*children, span=self._span(meta))

    def iff(self, meta: Meta, children: list[Formula]) -> Formula:
        return Iff(*children, span=self._span(meta))

    def until(self, meta: Meta, children: list[Formula]) -> Formula:
        return Until(*children, span=self._span(meta))

    def weak_until(self, meta: Meta, children: list[Formula]) -> Formula:
        return WeakUntil(*children, span=self._span(meta))

    def release(self, meta: Meta, children: list[Formula]) -> Formula:
        return Release(*children, span=self._span(meta))
