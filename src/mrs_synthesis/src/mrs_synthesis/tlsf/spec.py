"""A loaded TLSF specification: its INFO, semantics, signals, sections and GR(1) items.

How the sections make one formula (SyFCo, ``Writer/Eval.hs``; ../shared/reference/TLSF.md),
with es = INITIALLY, ss = PRESET, rs = REQUIRE, as = ASSUME, is = ASSERT, gs = GUARANTEE:

    phi        = es -> (ss && ((G rs && as) -> (G is && gs)))
    phi_strict = es -> (ss && (is W !rs) && ((G rs && as) -> gs))

Strict semantics is kept as a flag (`TlsfSpec.strict`) with the formula. Moore semantics
(or a Moore target) is turned into Mealy as SyFCo's ``-os Mealy`` does: when every output
occurrence is directly under an X, those X are removed; otherwise every input is put
under an X.

For the GR(1) game the sections become items for the shared sorter
(`mrs_synthesis.gr1.sort_into_game`): INITIALLY e -> assumption e; REQUIRE r -> assumption
G r; ASSUME a -> assumption a; PRESET s -> guarantee s; ASSERT i -> guarantee G i;
GUARANTEE g -> guarantee g. The GR(1) game reads safety strictly (the system keeps its
safety until the environment first breaks its own), so a specification whose reading
differs gets an explanation in `game.notes` (`semantic_notes`).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

from ..errors import Source, SpecError, SpecErrors
from ..logic.formula import And, Globally, Next, Var, conj, is_temporal, substitute
from . import values as v
from .evaluate import SECTIONS, Evaluator
from .syntax import parse_expression, parse_tlsf
from .values import Problem

if TYPE_CHECKING:
    from lark import Token

    from ..errors import SourceSpan
    from ..game import Game
    from ..logic.formula import Formula
    from .syntax import Node


@dataclass
class TlsfInfo:
    """The INFO section: title, description, semantics and target words, tags."""

    title: str = ""
    description: str = ""
    semantics: str = "Mealy"
    strict: bool = False
    target: str = "Mealy"
    tags: list[str] = field(default_factory=list)


@dataclass
class TlsfItem:
    """One conjunct of a section after evaluation: formula, span, source text, origin."""

    formula: Formula
    span: SourceSpan | None
    text: str
    origin: str = "spec"


class TlsfSpec:
    """A TLSF specification read and evaluated (see the module docstring).

    `sections` maps INITIALLY, PRESET, REQUIRE, ASSUME, ASSERT, GUARANTEE to lists of
    `TlsfItem` (top-level conjunctions split, as SyFCo does; Moore already converted).
    `inputs`/`outputs` are the Boolean variables (bus bits ``r_0 ..``) in declaration
    order; `parameters` the parameter values used.
    """

    def __init__(self, name: str, source: Source, info: TlsfInfo, inputs: list[str], outputs: list[str],
                 sections: dict[str, list[TlsfItem]], parameters: dict[str, Any]) -> None:
        self.name = name
        self.source = source
        self.info = info
        self.inputs = inputs
        self.outputs = outputs
        self.sections = sections
        self.parameters = parameters
        self.moore_conversion: str | None = None

    @property
    def semantics(self) -> str:
        """``"Mealy"`` or ``"Moore"`` (the INFO SEMANTICS word without Strict)."""
        return self.info.semantics

    @property
    def strict(self) -> bool:
        return self.info.strict

    @property
    def path(self) -> str:
        return self.source.path

    def section_formula(self, section: str) -> Formula:
        return conj(item.formula for item in self.sections[section])

    def formula(self, strict: bool | None = None) -> Formula:
        """The whole specification as one LTL formula (strict when the flag says so)."""
        strict = self.strict if strict is None else strict
        es, ss, rs, as_, is_, gs = (self.section_formula(s) for s in SECTIONS)
        env = v.f_and(v.f_globally(rs), as_)
        if strict:
            body = conj(ss, v.f_weak(is_, v.f_not(rs)), v.f_implies(env, gs))
        else:
            body = v.f_and(ss, v.f_implies(env, v.f_and(v.f_globally(is_), gs)))
        return v.f_implies(es, body)

    def gr1_items(self) -> tuple[list[TlsfItem], list[TlsfItem]]:
        """(assumptions, guarantees): `TlsfItem` lists for the GR(1) sorter (module docstring).

        The sorter turns an environment safety ``G p`` over current inputs only into ``p``
        and ``G X p`` (docs/language.md "Rewrites to GR(1)"), as the AMBA specifications need.
        """
        def items(section: str, wrap: bool) -> list[TlsfItem]:
            return [TlsfItem(v.f_globally(it.formula) if wrap else it.formula, it.span, it.text,
                             it.origin) for it in self.sections[section]]
        assumptions = items("INITIALLY", False) + items("REQUIRE", True) + items("ASSUME", False)
        guarantees = items("PRESET", False) + items("ASSERT", True) + items("GUARANTEE", False)
        return assumptions, guarantees

    @cached_property
    def game(self) -> Game:
        """The GR(1) game (built on first use); `SpecErrors` explains a non-GR(1) spec."""
        from ..gr1 import Item, sort_into_game
        assumptions, guarantees = self.gr1_items()
        # TLSF lets a guarantee speak about inputs only: no .mrs ownership rule here.
        game = sort_into_game(
            self.name, list(self.inputs), list(self.outputs),
            [Item(i.formula, i.span, i.text) for i in assumptions],
            [Item(i.formula, i.span, i.text) for i in guarantees],
            source=self.source, check_ownership=False)
        game.notes.extend(semantic_notes(self, game))
        return game


# --- semantics notes ------------------------------------------------------------------------

def semantic_notes(spec: TlsfSpec, game: Game | None = None) -> list[str]:
    """Why a GR(1) game's verdict may differ from the TLSF reading, one note per cause.

    The game reads every safety strictly: the system keeps it until the environment first
    breaks its own safety. TLSF asks for ASSERT that way only under Strict semantics, for
    safety in GUARANTEE only on runs where the environment keeps its safety forever, and
    for safety in PRESET unconditionally. These differ only when the environment has
    safety (REQUIRE, or ``G`` formulas in ASSUME).
    """
    notes = [spec.moore_conversion] if spec.moore_conversion else []
    env = environment_safety(spec)
    if not env:
        return notes
    env_where = env[0].span
    if not spec.strict and spec.sections["ASSERT"]:
        notes.append(
            f"{spec.path}: non-strict semantics with environment safety (e.g. {env_where}): TLSF "
            "asks for the ASSERT invariants only on runs where the environment keeps its safety "
            "forever; the GR(1) game asks for them until the environment first breaks it, so "
            "UNREALIZABLE here may be an artifact (REALIZABLE carries over)")
    guarantee = _safety_items(spec, "GUARANTEE")
    if guarantee:
        notes.append(
            f"{spec.path}: the safety guarantee at {guarantee[0].span} holds in TLSF only on runs "
            "where the environment keeps its safety forever; the GR(1) game asks for it until the "
            "environment first breaks its safety, so UNREALIZABLE here may be an artifact")
    preset = _safety_items(spec, "PRESET")
    if preset:
        notes.append(
            f"{spec.path}: the PRESET safety at {preset[0].span} must hold unconditionally in TLSF; "
            "the GR(1) game excuses it once the environment breaks its safety, so REALIZABLE here "
            "may be an artifact")
    return notes


def environment_safety(spec: TlsfSpec) -> list[TlsfItem]:
    """The items that give the environment safety: REQUIRE, and ``G`` safety in ASSUME."""
    return spec.sections["REQUIRE"] + _safety_items(spec, "ASSUME")


def _safety_items(spec: TlsfSpec, section: str) -> list[TlsfItem]:
    return [i for i in spec.sections[section] if _is_safety(i.formula)]


def _is_safety(f: Formula) -> bool:
    """Whether `f` is, or has as a conjunct under G, a safety formula (G of an X-only formula)."""
    if not isinstance(f, Globally):
        return False
    parts = f.arg.args if isinstance(f.arg, And) else [f.arg]
    return any(not is_temporal(p) for p in parts)


# --- Moore to Mealy -------------------------------------------------------------------------

def moore_to_mealy(formulas: Sequence[Formula], inputs: Iterable[str],
                   outputs: Iterable[str]) -> tuple[list[Formula], str]:
    """SyFCo's conversion of Moore semantics to Mealy: (new formulas, description)."""
    outs, ins = set(outputs), set(inputs)
    if all(_guarded(f, outs) for f in formulas):
        return [_unguard(f, outs) for f in formulas], "every output under X: those X removed"
    mapping = {name: Next(Var(name)) for name in ins}
    return [substitute(f, mapping) for f in formulas], "every input put under X"


def _guarded(f: Formula, names: set[str]) -> bool:
    """Whether every occurrence of `names` in `f` is directly under an X (SyFCo's test)."""
    if isinstance(f, Next) and isinstance(f.arg, Var) and f.arg.name in names:
        return True
    if isinstance(f, Var):
        return f.name not in names
    return all(_guarded(c, names) for c in f.children)


def _unguard(f: Any, names: set[str]) -> Formula:
    if isinstance(f, Next) and isinstance(f.arg, Var) and f.arg.name in names:
        return f.arg
    if not f.children:
        return f
    kids = [_unguard(c, names) for c in f.children]
    if hasattr(f, "args"):
        return type(f)(kids)
    return type(f)(*kids)


# --- loading --------------------------------------------------------------------------------

def spec_name(path: object) -> str:
    """The game name of a TLSF file: its name without ``.tlsf`` (and ``.basic``)."""
    base = os.path.basename(str(path))
    for suffix in (".tlsf", ".basic"):
        if base.endswith(suffix):
            base = base[: -len(suffix)]
    return base or "tlsf"


def read_info(source: Source, entries: Iterable[tuple[Token, Any]], errors: list[SpecError]) -> TlsfInfo:
    """`TlsfInfo` from the INFO entries; missing or repeated entries are errors."""
    info = TlsfInfo()
    seen: dict[str, Any] = {}
    for key, value in entries:
        k = str(key)
        if k in seen:
            errors.append(SpecError.at(source, _tok_span(source, key),
                                       f"{k} is given twice (first at line {seen[k].line})"))
            continue
        seen[k] = key
        if k in ("TITLE", "DESCRIPTION"):
            if not hasattr(value, "type"):
                errors.append(SpecError.at(source, _tok_span(source, key), f"{k} needs a string"))
                continue
            setattr(info, k.lower(), _unquote(str(value)))
        elif k == "TAGS":
            info.tags = [str(t) for t in value] if isinstance(value, list) else []
        else:
            _read_mode(source, info, k, key, value, errors)
    for k in ("TITLE", "DESCRIPTION", "SEMANTICS", "TARGET"):
        if k not in seen:
            errors.append(SpecError.at(source, source.span(1, 1), f"the INFO section has no {k}"))
    return info


def _read_mode(source: Source, info: TlsfInfo, k: str, key: Token, value: Any,
               errors: list[SpecError]) -> None:
    words = [str(w) for w in value] if isinstance(value, list) else []
    where = _tok_span(source, value[0] if words else key)
    if k == "TARGET":
        if words not in (["Mealy"], ["Moore"]):
            errors.append(SpecError.at(source, where, "TARGET is Mealy or Moore"))
            return
        info.target = words[0]
        return
    modes = {w for w in words if w in ("Mealy", "Moore")}
    extra = [w for w in words if w not in ("Mealy", "Moore", "Strict", "Finite")]
    if "Finite" in words:
        errors.append(SpecError.at(source, where, "Finite (LTLf) semantics is not supported: a "
                                   "GR(1) game is played forever"))
    elif extra or len(modes) != 1 or len(words) != len(set(words)) or len(words) > 2:
        errors.append(SpecError.at(source, where, "SEMANTICS is Mealy or Moore, optionally with "
                                   "Strict (`Mealy,Strict`)"))
    else:
        info.semantics = modes.pop()
        info.strict = "Strict" in words


def _tok_span(source: Source, tok: Token) -> SourceSpan:
    return source.span(tok.line, tok.column, tok.end_line, tok.end_column)  # type: ignore[arg-type]  # a lexed token has its position


def _unquote(text: str) -> str:
    return text[1:-1].replace('\\"', '"')


def node_text(source: Source, node: Node) -> str:
    """The source text of `node` (joined to one line)."""
    if node.line == node.end_line:
        return source.line(node.line)[node.col - 1: node.end_col - 1]
    lines = [source.line(node.line)[node.col - 1:]]
    lines += [source.line(n) for n in range(node.line + 1, node.end_line)]
    lines.append(source.line(node.end_line)[: node.end_col - 1])
    return " ".join(s.strip() for s in lines)


def load_source(source: Source, params: Mapping[str, int | str] | None = None) -> TlsfSpec:
    """The `TlsfSpec` of a `Source` (see `load_tlsf`)."""
    tree = parse_tlsf(source)
    errors: list[SpecError] = []
    info = read_info(source, tree.info, errors)
    ev = Evaluator(source, tree, params)
    errors.extend(ev.run())
    if errors:
        raise SpecErrors(errors)
    sections: dict[str, list[TlsfItem]] = {}
    for section in SECTIONS:
        items: list[TlsfItem] = []
        for it in ev.sections[section]:
            span = ev.span(it.node)
            text = node_text(source, it.node) if it.origin == "spec" else \
                f"the values of the enum type of `{it.node}` that no enum value names"
            items.append(TlsfItem(it.formula, span, text, it.origin))
        sections[section] = items
    spec = TlsfSpec(spec_name(source.path), source, info, ev.inputs, ev.outputs, sections,
                    dict(ev.parameters))
    if info.semantics == "Moore" or info.target == "Moore":
        _convert_moore(spec)
    return spec


def _convert_moore(spec: TlsfSpec) -> None:
    flat = [(s, it) for s in SECTIONS for it in spec.sections[s]]
    converted, how = moore_to_mealy([it.formula for _, it in flat], spec.inputs, spec.outputs)
    for (_, it), f in zip(flat, converted):
        it.formula = f
    why = "SEMANTICS Moore" if spec.info.semantics == "Moore" else "TARGET Moore"
    spec.moore_conversion = f"{spec.path}: {why} read as a Mealy game: {how}"


def load_tlsf(path: str | os.PathLike[str], params: Mapping[str, int | str] | None = None) -> TlsfSpec:
    """Read a TLSF file (full or basic format) into a `TlsfSpec`.

    `params` maps parameter names to ints and overrides the file's PARAMETERS (``-P n=5``).
    Raises `FileError` for an unreadable file and `SpecErrors` for mistakes in it.
    """
    return load_source(Source.read(path), params)


def load_tlsf_games(path: str | os.PathLike[str],
                    params: Mapping[str, int | str] | None = None) -> list[Game]:
    """The GR(1) games of a TLSF file: a list of one `Game`."""
    return [load_tlsf(path, params).game]


def parse_tlsf_formula(text: str, path: str = "<formula>") -> Formula:
    """A lone TLSF expression as a formula; every unknown name is a signal (for tests)."""
    source = Source(text, path)
    node = parse_expression(text, path)
    ev = Evaluator(source, None, free_signals=True)
    try:
        return ev.formula(node, {})
    except Problem as p:
        ev.error(p.where, p.message)
        raise SpecErrors(ev.errors) from None
