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

from lark import Lark, Token, Transformer_NonRecursive, v_args
from lark import __version__ as LARK_VERSION
from lark.exceptions import UnexpectedInput, VisitError

from ..errors import ErrorCollector, Source, SourceSpan, SpecErrors
from ..limits import MAX_NESTING
from ..logic.formula import (
    FALSE,
    TRUE,
    And,
    Finally,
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

    formulas: list
    span: SourceSpan


@dataclass
class Section:
    name: str
    name_span: SourceSpan
    statements: list
    span: SourceSpan


@dataclass
class Block:
    """A `main NAME { ... }` block: one robot."""

    name: str
    name_span: SourceSpan
    sections: list
    span: SourceSpan


@dataclass
class MapDecl:
    path: str
    span: SourceSpan


@dataclass
class SpecFile:
    source: Source
    blocks: list = field(default_factory=list)
    maps: list = field(default_factory=list)
    syntax_errors: list = field(default_factory=list)   # with parse_spec(recover=True)
    skipped: list = field(default_factory=list)         # (start, end) offsets left out


GRAMMAR_OPTIONS = dict(parser="lalr", lexer="contextual", start=["start", "formula_only"],
                       propagate_positions=True, maybe_placeholders=False)


@cache
def grammar():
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
        _save(parser, folder, cached)
    return parser


def _cache_folder():
    folder = os.environ.get("MRS_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "mrs")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return None
    return folder


def _save(parser, folder, path) -> None:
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


def parse_spec(source, recover: bool = False):
    """Parse a whole .mrs `Source` into a `SpecFile`; raises `SpecErrors`.

    With `recover`, syntax errors do not stop the parse (`recovery`): the `SpecFile` of
    what could be read is returned with every syntax error in `syntax_errors` (raises only
    when nothing could be read at all)."""
    return _parse(source, "start", recover)


def parse_formula(text, path: str = "<string>"):
    """One formula in .mrs syntax -> `Formula` (nodes carry spans); raises `SpecErrors`."""
    source = text if isinstance(text, Source) else Source(text, path)
    return _parse(source, "formula_only")


def _parse(source, start, recover: bool = False):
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


def _too_deep(formula):
    """The span of the first node nested deeper than MAX_NESTING, or None (iterative)."""
    stack = [(formula, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_NESTING:
            return node.span
        stack.extend((c, depth + 1) for c in node.children)
    return None


def span_of(source, meta_or_token):
    """The `SourceSpan` of a lark token or rule meta."""
    m = meta_or_token
    if isinstance(m, Token):
        return SourceSpan(source.path, m.line, m.column, m.end_line, m.end_column)
    if getattr(m, "empty", False):
        return None
    return SourceSpan(source.path, m.line, m.column, m.end_line, m.end_column)


@v_args(meta=True)
class _Builder(Transformer_NonRecursive):
    """Turns lark's tree into `SpecFile` and `Formula` nodes (spans from `meta`)."""

    def __init__(self, source) -> None:
        super().__init__()
        self.source = source

    def _span(self, meta):
        return span_of(self.source, meta)

    # --- structure ---
    def start(self, meta, items):
        spec = SpecFile(self.source)
        for item in items:
            (spec.maps if isinstance(item, MapDecl) else spec.blocks).append(item)
        return spec

    def formula_only(self, meta, children):
        return children[0]

    def map_decl(self, meta, children):
        return MapDecl(str(children[0])[1:-1], self._span(meta))

    def block(self, meta, children):
        name, *sections = children
        return Block(str(name), span_of(self.source, name), sections, self._span(meta))

    def section(self, meta, children):
        name, *statements = children
        return Section(str(name), span_of(self.source, name), statements, self._span(meta))

    def statement(self, meta, formulas):
        return Statement(list(formulas), self._span(meta))

    # --- formulas ---
    def var(self, meta, children):
        return Var(str(children[0]), span=self._span(meta))

    def true(self, meta, children):
        return TRUE.with_span(self._span(meta))

    def false(self, meta, children):
        return FALSE.with_span(self._span(meta))

    def not_(self, meta, children):
        return Not(children[0], span=self._span(meta))

    def next_(self, meta, children):
        return Next(children[0], span=self._span(meta))

    def globally(self, meta, children):
        return Globally(children[0], span=self._span(meta))

    def eventually(self, meta, children):
        return Finally(children[0], span=self._span(meta))

    def globally_finally(self, meta, children):
        span = self._span(meta)
        return Globally(Finally(children[0], span=span), span=span)

    def and_(self, meta, children):
        return And(children, span=self._span(meta))

    def or_(self, meta, children):
        return Or(children, span=self._span(meta))

    def implies(self, meta, children):
        return Implies(*children, span=self._span(meta))

    def iff(self, meta, children):
        return Iff(*children, span=self._span(meta))

    def until(self, meta, children):
        return Until(*children, span=self._span(meta))

    def weak_until(self, meta, children):
        return WeakUntil(*children, span=self._span(meta))

    def release(self, meta, children):
        return Release(*children, span=self._span(meta))
