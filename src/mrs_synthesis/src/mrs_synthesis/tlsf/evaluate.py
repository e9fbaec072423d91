"""Evaluation of a parsed TLSF specification: GLOBAL, signals and the formulas of MAIN.

Follows SyFCo's reader and evaluator (``Reader/Abstraction.hs``, ``Reader/Sugar.hs``,
``Reader/Bindings.hs``, ``Writer/Eval.hs``, reactive-systems/syfco 1.2):

- One namespace holds parameters, enum values, definitions and signals; a name defined
  twice is an error. Function parameters may shadow it; the variable of a big operator
  (``&&[0 <= i < n]``) and a name bound by a pattern may not.
- PARAMETERS are constants that `params` (``-P n=5``) overrides. DEFINITIONS are
  constants, sets and functions (recursion allowed; a cycle of constants is an error).
  A definition with several right-hand sides is a guarded case list
  ``c1 : e1  c2 : e2  otherwise : e3``; ``otherwise`` holds when no other guard does.
- ``&&[..]``, ``||[..]``, ``+[..]``, ``*[..]``, ``(+)[..]``, ``CAP[..]`` iterate over
  ``i IN S``, ``i <- S`` or ranges ``l <= i < u`` (``<`` or ``<=`` on either side), in
  the order SyFCo does (sets sorted, later bindings may use earlier ones).
- Buses ``r[n]`` have bits ``r_0 .. r_{n-1}``; enums ``enum C = A: 01 B: 1*`` (character
  ``k`` of a pattern is bit ``k``, ``*`` any) give ``c == A`` as a formula over the bits of
  an enum-typed signal ``C c``, and the values an enum misses become constraints (SyFCo adds
  them to REQUIRE for inputs and to ASSERT for outputs).
- ``X[n]``, ``X[!]``, ``G[a:b]``, ``F[a:b]`` unfold as SyFCo does; strong variants equal
  the weak ones under infinite semantics. Past-time operators (``Y H O S T``) and the
  ``Finite`` semantics have no GR(1) counterpart and are errors saying so.

Deliberate differences: when several guards hold, the first one in the source wins (SyFCo
takes the least value in its internal order); ``CUP[..]`` and ``(-)[..]`` are errors
because SyFCo reads them as an intersection and a union (its parser maps them so).

Every error is collected with its position; `Evaluator.run()` raises them as `SpecErrors`.
"""

from __future__ import annotations

import difflib
import itertools
from collections.abc import Callable, Collection, Mapping
from typing import TYPE_CHECKING, Any

from ..errors import SourceSpan, SpecError
from ..limits import (
    MAX_BUS_BITS,
    MAX_DIGITS,
    MAX_EVAL_DEPTH,
    MAX_EVAL_STEPS,
    MAX_INT,
    MAX_NESTING,
    MAX_SET_SIZE,
    recursion_limit,
)
from ..logic.formula import FALSE, TRUE, And, Const, Formula, Or, Var, conj, disj, nesting_depth
from . import values as v
from .operators import BINARY_EVAL, PATTERN_SHAPES, PREFIX_EVAL
from .values import BusValue, EnumValue, Problem, SignalValue

if TYPE_CHECKING:
    from ..errors import Source
    from .syntax import Binding, Node, Spec
    from .values import Value

Scope = Mapping[str, "Value"]      # the local names of an evaluation

# The canonical section names and their aliases.
SECTION_ALIASES = {
    "INITIALLY": "INITIALLY", "PRESET": "PRESET", "REQUIRE": "REQUIRE",
    "REQUIREMENTS": "REQUIRE", "ASSUME": "ASSUME", "ASSUMPTIONS": "ASSUME",
    "ASSERT": "ASSERT", "INVARIANTS": "ASSERT", "GUARANTEE": "GUARANTEE",
    "GUARANTEES": "GUARANTEE",
}
SECTIONS = ("INITIALLY", "PRESET", "REQUIRE", "ASSUME", "ASSERT", "GUARANTEE")
MAX_ENUM_BITS = 16


class Exhausted(Problem):
    """A bound on the work of evaluation is reached: the evaluation stops at once."""


class Entry:
    """A global name: what it is, where it was defined, and its value once known."""

    __slots__ = ("kind", "where", "binding", "value")

    def __init__(self, kind: str, where: Any, binding: Any = None, value: Value | None = None) -> None:
        self.kind = kind            # "param", "def", "enum", "signal", "bus", "typed"
        self.where = where
        self.binding = binding
        self.value = value


class Item:
    """One evaluated conjunct of a MAIN section: its formula and the node it came from."""

    __slots__ = ("formula", "node", "origin")

    def __init__(self, formula: Formula, node: Any, origin: str = "spec") -> None:
        self.formula = formula
        self.node = node
        self.origin = origin


def _pos(where: Any) -> tuple[int, int, int, int]:
    """(line, col, end_line, end_col) of a Node or a lark Token."""
    if hasattr(where, "kind"):
        return where.line, where.col, where.end_line, where.end_col
    return where.line, where.column, where.end_line, where.end_column


class Evaluator:
    """Evaluates one parsed specification (`syntax.Spec`) of a `Source`.

    After `run()`: `inputs`/`outputs` are the Boolean variables in declaration order,
    `sections` maps each canonical section name to its list of `Item`, `parameters` the
    values of the parameters used.
    """

    def __init__(self, source: Source, spec: Spec | None, params: Mapping[str, int | str] | None = None,
                 free_signals: bool = False) -> None:
        self.source = source
        self.free_signals = free_signals
        self.spec: Spec = spec  # type: ignore[assignment]  # None: a lone expression, nothing to run
        self.params = dict(params or {})
        self.names: dict[str, Entry] = {}
        self.errors: list[SpecError] = []
        self.inputs: list[str] = []
        self.outputs: list[str] = []
        self.sections: dict[str, list[Item]] = {name: [] for name in SECTIONS}
        self.parameters: dict[str, Value] = {}
        self._evaluating: list[str] = []
        self._memo: dict[Any, Value] = {}
        self.steps = 0              # evaluation steps so far (MAX_EVAL_STEPS)
        self.depth = 0              # nesting of `value` calls now (MAX_EVAL_DEPTH)
        self._calls: list[Node] = []            # the function calls under way, innermost last
        self._bits: dict[str, Any] = {}
        self._enum_types: dict[str, tuple[Any, int, dict[str, str]]] = {}

    # --- errors -------------------------------------------------------------------------

    def span(self, where: Any) -> SourceSpan:
        line, col, end_line, end_col = _pos(where)
        return SourceSpan(self.source.path, line, col, end_line, end_col)

    def error(self, where: Any, message: str) -> None:
        self.errors.append(SpecError.at(self.source, self.span(where), message))

    def where_text(self, where: Any) -> str:
        line, col, _, _ = _pos(where)
        return f"{line}:{col}"

    # --- the whole specification ------------------------------------------------------------

    def run(self) -> list[SpecError]:
        """Evaluate everything; return the list of `SpecError` (empty when fine).

        The work is bounded (`mrs_synthesis.limits`): evaluation steps, the nesting of
        evaluation (a recursive definition that does not end), set and bus sizes and the
        nesting of each resulting formula; reaching a bound is an error at the node."""
        try:
            with recursion_limit(8 * MAX_EVAL_DEPTH + 2000):
                self._run()
        except Exhausted as p:
            self.error(p.where, p.message)
        return self.errors

    def _run(self) -> None:
        self._declare()
        self._apply_overrides()
        self._evaluate_signals()
        self._evaluate_constants()
        enum_items = {name: list(items) for name, items in self.sections.items()}
        self.sections = {name: [] for name in SECTIONS}
        for tok, items in self.spec.sections:
            if tok.type != "FORMULA_SECTION":
                continue
            section = SECTION_ALIASES[str(tok)]
            for node in items:
                try:
                    f = self.formula(node, {})
                except Exhausted:
                    raise
                except Problem as p:
                    self.error(p.where, p.message)
                    continue
                depth = nesting_depth(f)
                if depth > MAX_NESTING:
                    self.error(node, f"the formula nests {depth} levels deep once evaluated; at "
                               f"most {MAX_NESTING} are supported")
                    continue
                self.sections[section].extend(Item(c, node) for c in _split(f))
        for name, items in enum_items.items():      # SyFCo appends them after the items
            self.sections[name].extend(items)

    def _declare(self) -> None:
        for b in self.spec.parameters:
            if b.params is not None:
                self.error(b.name, f"parameter `{b.name}` cannot take arguments")
            self._add(str(b.name), Entry("param", b.name, b))
        for d in self.spec.definitions:
            if hasattr(d, "values"):
                self._declare_enum(d)
            else:
                self._add(str(d.name), Entry("def", d.name, d))
        for tok, signals in self.spec.sections:
            if tok.type != "SIGNAL_SECTION":
                continue
            for s in signals:
                self._add(str(s.name), Entry({"single": "signal"}.get(s.kind, s.kind), s.name, s))

    def _add(self, name: str, entry: Entry) -> None:
        old = self.names.get(name)
        if old is not None:
            self.error(entry.where, f"`{name}` is already defined at {self.where_text(old.where)}")
            return
        self.names[name] = entry

    def _declare_enum(self, enum: Any) -> None:
        size = None
        covered: dict[str, str] = {}        # full assignment -> the value that names it
        for name_tok, bits in enum.values:
            pats: list[str] = []
            for b in bits:
                if size is None:
                    size = len(b)
                    if size > MAX_ENUM_BITS:
                        self.error(b, f"enum `{enum.name}` has {size} bits; at most {MAX_ENUM_BITS} "
                                   "are supported")
                        return
                if len(b) != size:
                    self.error(b, f"`{b}` has {len(b)} bits, but the values of enum `{enum.name}` "
                               f"have {size}")
                    continue
                pats.append(str(b))
                for full in _expand(str(b)):
                    prev = covered.get(full)
                    if prev is not None and prev != str(name_tok):
                        self.error(name_tok, f"enum `{enum.name}`: `{name_tok}` and `{prev}` both "
                                   f"match {full}")
                    covered[full] = str(name_tok)
            value = EnumValue(str(enum.name), str(name_tok), tuple(pats))
            self._add(str(name_tok), Entry("enum", name_tok, value=value))
        self._enum_types[str(enum.name)] = (enum, size or 0, covered)

    def _apply_overrides(self) -> None:
        for name, value in self.params.items():
            entry = self.names.get(name)
            if entry is None or entry.kind != "param":
                known = sorted(n for n, e in self.names.items() if e.kind == "param")
                listed = ", ".join(known) if known else "none"
                self.errors.append(SpecError(
                    f"{self.source.path}: -P {name}={value}: no parameter `{name}` in this "
                    f"specification; its parameters: {listed}"))
                continue
            if isinstance(value, bool) or not isinstance(value, int):
                self.errors.append(SpecError(f"-P {name}={value!r}: a parameter value is an integer"))
                continue
            if abs(value) > MAX_INT:
                self.errors.append(SpecError(f"-P {name}={value}: parameter values lie between "
                                             f"-{MAX_INT} and {MAX_INT}"))
                continue
            entry.value = value
            entry.kind = "const"
            self.parameters[name] = value

    def _evaluate_constants(self) -> None:
        """Evaluate every parameter and argument-less definition (SyFCo does, used or not)."""
        for name, entry in list(self.names.items()):
            if entry.kind in ("param", "def") and not entry.binding.params:
                try:
                    self.constant(name, entry, entry.where)
                except Exhausted:
                    raise
                except Problem as p:
                    self.error(p.where, p.message)

    # --- signals ------------------------------------------------------------------------------

    def _evaluate_signals(self) -> None:
        for tok, signals in self.spec.sections:
            if tok.type != "SIGNAL_SECTION":
                continue
            io = "input" if str(tok) == "INPUTS" else "output"
            for s in signals:
                try:
                    self._evaluate_signal(s, io)
                except Exhausted:
                    raise
                except Problem as p:
                    self.error(p.where, p.message)

    def _evaluate_signal(self, s: Any, io: str) -> None:
        name = str(s.name)
        entry = self.names.get(name)
        if entry is None or entry.binding is not s:
            return      # a duplicate, already reported
        target = self.inputs if io == "input" else self.outputs
        if s.kind == "single":
            entry.value = SignalValue(name, io)
            self._claim_bit(name, s.name)
            target.append(name)
            return
        if s.kind == "bus":
            size = self.number(s.size, {})
            if size < 0:
                raise Problem(s.size, f"bus `{name}` has size {size}; a size is at least 0")
            if size > MAX_BUS_BITS:
                raise Problem(s.size, f"bus `{name}` has size {size}; at most {MAX_BUS_BITS} "
                              "bits are supported")
            entry.value = BusValue(name, size, io)
        else:
            enum = self._enum_types.get(str(s.type_name))
            if enum is None:
                raise Problem(s.type_name, f"unknown enum `{s.type_name}`"
                              + _suggest(str(s.type_name), self._enum_types))
            entry.value = BusValue(name, enum[1], io)
            self._add_missing_values(s, entry.value, enum)
        for i in range(entry.value.size):
            self._claim_bit(entry.value.bit(i), s.name)
            target.append(entry.value.bit(i))

    def _claim_bit(self, bit: str, where: Any) -> None:
        other = self._bits.get(bit)
        if other is not None:
            self.error(where, f"signal `{bit}` clashes with `{bit}` declared at {self.where_text(other)}"
                       " (bit i of a bus r is r_i)")
        self._bits[bit] = where

    def _add_missing_values(self, s: Any, bus: BusValue, enum: tuple[Any, int, dict[str, str]]) -> None:
        _, size, covered = enum
        missing = [full for full in map("".join, itertools.product("01", repeat=size))
                   if full not in covered]
        if not missing:
            return
        # For each missing assignment, some bit differs from it.
        constraint = conj(disj(v.f_not(Var(bus.bit(i))) if bit == "1" else Var(bus.bit(i))
                               for i, bit in enumerate(full)) for full in missing)
        section = "REQUIRE" if bus.io == "input" else "ASSERT"
        self.sections[section].append(Item(constraint, s.name, origin="enum"))

    # --- names ------------------------------------------------------------------------------

    def lookup(self, name: str, node: Node, scope: Scope) -> Value:
        if name in scope:
            return scope[name]
        entry = self.names.get(name)
        if entry is None and self.free_signals:
            return SignalValue(name, "input")
        if entry is None:
            raise Problem(node, f"unknown identifier `{name}`" + _suggest(name, set(self.names) | set(scope)))
        if entry.kind in ("param", "def"):
            if entry.binding.params:
                raise Problem(node, f"`{name}` takes {len(entry.binding.params)} arguments; "
                              f"call it as {name}(...)")
            return self.constant(name, entry, node)
        if entry.value is None:
            raise Problem(node, f"`{name}` is used before its declaration could be evaluated")
        return entry.value

    def constant(self, name: str, entry: Entry, node: Any) -> Value:
        """The value of a parameter or a definition without arguments (evaluated once)."""
        if entry.kind == "const":
            return entry.value  # type: ignore[return-value]  # a const has its value
        if name in self._evaluating:
            cycle = self._evaluating[self._evaluating.index(name):] + [name]
            raise Problem(entry.where, "circular definition: " + " -> ".join(cycle))
        self._evaluating.append(name)
        try:
            value = self.apply(entry.binding, {}, node)
        finally:
            self._evaluating.pop()
        entry.kind, entry.value = "const", value
        if entry.binding in self.spec.parameters:
            self.parameters[name] = value
        return value

    def call(self, node: Node, scope: Scope) -> Value:
        name, arg_nodes = node.args
        entry = self.names.get(name)
        if entry is None or entry.kind not in ("param", "def", "const"):
            what = "unknown function" if entry is None else f"`{name}` is not a function;"
            raise Problem(node, f"{what} `{name}`" + (_suggest(name, self.names) if entry is None else ""))
        params = entry.binding.params or []
        if len(arg_nodes) != len(params):
            raise Problem(node, f"`{name}` takes {len(params)} arguments, got {len(arg_nodes)}")
        if not params:
            return self.lookup(name, node, {})
        args = tuple(self.value(a, scope) for a in arg_nodes)
        key: tuple[str, tuple[Value, ...]] | None = (name, args)
        try:
            return self._memo[key]
        except KeyError:
            pass
        except TypeError:           # an unhashable argument: no memo
            key = None
        local = {str(p): a for p, a in zip(params, args)}
        self._calls.append(node)
        try:
            result = self.apply(entry.binding, local, node)
        finally:
            self._calls.pop()
        if key is not None:
            self._memo[key] = result
        return result

    def apply(self, binding: Binding, local: dict[str, Value], call_node: Any) -> Value:
        """The value of `binding`'s right-hand side(s) with `local` bound (cases by guard)."""
        bodies = binding.bodies
        guarded = any(_is_colon(b) for b in bodies)
        if not guarded:
            if len(bodies) > 1:
                raise Problem(bodies[1], f"`{binding.name}` has {len(bodies)} right-hand sides but no "
                              "guards; write `condition : value` for each")
            return self.value(bodies[0], local)
        cases = [(b.args[1], b.args[2]) if _is_colon(b) else (None, b) for b in bodies]
        results: list[tuple[bool, dict[str, Formula]] | None] = []
        for guard, _ in cases:
            if guard is not None and guard.kind == "otherwise":
                results.append(None)
            else:
                results.append(self.guard(guard, local))
        any_true = any(r is not None and r[0] for r in results)
        for (_guard, body), r in zip(cases, results):
            holds = (not any_true) if r is None else r[0]
            if holds:
                scope = dict(local)
                if r is not None:
                    scope.update(r[1])
                return self.value(body, scope)
        args = ", ".join(f"{k}={_show(a)}" for k, a in local.items())
        raise Problem(call_node, f"no case of `{binding.name}` applies" + (f" to {args}" if args else ""))

    def guard(self, node: Node | None, scope: Scope) -> tuple[bool, dict[str, Formula]]:
        """(holds, names bound by a pattern) of a guard; None guard = true."""
        if node is None:
            return True, {}
        if node.kind == "bin" and node.args[0] == "~":
            bound: dict[str, Formula] = {}
            f = self.formula(node.args[1], scope)
            return self.match(f, node.args[2], scope, bound), bound
        value = self.value(node, scope)
        if isinstance(value, Const):
            return value.value, {}
        raise Problem(node, "a guard is a condition on numbers or sets (or a pattern `f ~ p`); "
                      f"this one is {v.describe(value)}")

    # --- evaluation -----------------------------------------------------------------------

    def value(self, node: Node, scope: Scope) -> Value:
        """The value of expression `node` with local names `scope` (one step of work)."""
        self.charge(1, node)
        self.depth += 1
        try:
            if self.depth > MAX_EVAL_DEPTH:
                where = self._calls[-1] if self._calls else node
                raise Exhausted(where, f"the evaluation nests more than {MAX_EVAL_DEPTH} levels deep "
                                "here (a recursive definition that does not end?)")
            return _DISPATCH[node.kind](self, node, scope)
        finally:
            self.depth -= 1

    def charge(self, steps: int, node: Any) -> None:
        """Count `steps` of work at `node`; `Exhausted` past MAX_EVAL_STEPS."""
        self.steps += steps
        if self.steps > MAX_EVAL_STEPS:
            raise Exhausted(node, f"the evaluation takes more than {MAX_EVAL_STEPS} steps "
                            "(a parameter, a set or a range too large?)")

    def int_result(self, x: int, node: Any) -> int:
        """`x` when within +-MAX_INT, else a Problem at `node`."""
        if abs(x) > MAX_INT:
            raise Problem(node, f"the result is out of range: numbers lie between -10^{MAX_DIGITS} "
                          f"and 10^{MAX_DIGITS}")
        return x

    def formula(self, node: Node, scope: Scope) -> Formula:
        return self.as_formula(self.value(node, scope), node)

    def number(self, node: Node, scope: Scope) -> int:
        x = self.value(node, scope)
        if isinstance(x, bool) or not isinstance(x, int):
            raise Problem(node, f"expected a number, found {v.describe(x)}")
        return x

    def set_value(self, node: Node, scope: Scope) -> frozenset[Value]:
        x = self.value(node, scope)
        if not isinstance(x, frozenset):
            raise Problem(node, f"expected a set, found {v.describe(x)}")
        return x

    def bus(self, node: Node, scope: Scope) -> BusValue:
        x = self.value(node, scope)
        if not isinstance(x, BusValue):
            raise Problem(node, f"expected a bus, found {v.describe(x)}")
        return x

    def as_formula(self, x: object, node: Any) -> Formula:
        if isinstance(x, Formula):
            return x
        if isinstance(x, SignalValue):
            return Var(x.name)
        if isinstance(x, BusValue):
            raise Problem(node, f"the bus `{x.name}` is not a formula; index it, as in {x.name}[0]")
        raise Problem(node, f"expected a formula, found {v.describe(x)}")

    def _num(self, node: Node, scope: Scope) -> int:
        return node.args[0]

    def _const(self, node: Node, scope: Scope) -> Formula:
        return TRUE if node.args[0] else FALSE

    def _ident(self, node: Node, scope: Scope) -> Value:
        return self.lookup(node.args[0], node, scope)

    def _otherwise(self, node: Node, scope: Scope) -> Value:
        raise Problem(node, "`otherwise` is only a guard of a definition's case list")

    def _wild(self, node: Node, scope: Scope) -> Value:
        raise Problem(node, "`_` is only allowed in a pattern (`f ~ G _ : ...`)")

    def _index(self, node: Node, scope: Scope) -> Formula:
        name, index = node.args
        bus = self.lookup(name, node, scope)
        if not isinstance(bus, BusValue):
            raise Problem(node, f"`{name}` is {v.describe(bus)}, not a bus; only buses are indexed")
        i = self.number(index, scope)
        if not 0 <= i < bus.size:
            raise Problem(index, f"index {i} is out of range for bus `{name}` of size {bus.size}"
                          + (f" (0..{bus.size - 1})" if bus.size else ""))
        return Var(bus.bit(i))

    def _set(self, node: Node, scope: Scope) -> frozenset[Value]:
        return frozenset([self.value(e, scope) for e in node.args])

    def _range(self, node: Node, scope: Scope) -> frozenset[Value]:
        first, second, last = (self.number(e, scope) for e in node.args)
        step = second - first
        if step == 0:
            raise Problem(node, "the range's first two elements are equal: its step would be 0")
        values = range(first, last + (1 if step > 0 else -1), step)
        self.set_size(len(values), node)
        return frozenset(values)

    def set_size(self, size: int, node: Any) -> None:
        """Charge building a set of `size` elements; a Problem beyond MAX_SET_SIZE."""
        if size > MAX_SET_SIZE:
            raise Problem(node, f"a set of {size} elements; at most {MAX_SET_SIZE} are supported")
        self.charge(size, node)

    def _size(self, node: Node, scope: Scope) -> int:
        return len(self.set_value(node.args[0], scope))

    def _bin(self, node: Node, scope: Scope) -> Value:
        op = node.args[0]
        return BINARY_EVAL[op](self, node, scope)

    def _prefix(self, node: Node, scope: Scope) -> Value:
        op = node.args[0]
        return PREFIX_EVAL[op](self, node, scope)

    # --- pattern matching (``f ~ p`` in a guard) ----------------------------------------------

    def match(self, f: Formula, p: Node, scope: Scope, bound: dict[str, Formula]) -> bool:
        """Whether formula `f` has the shape of pattern node `p`; binds names into `bound`."""
        if p.kind == "wild":
            return True
        if p.kind == "ident":
            name = p.args[0]
            if name in scope or name in self.names or name in bound:
                raise Problem(p, f"`{name}` is already defined; a pattern binds fresh names")
            bound[name] = f
            return True
        if p.kind == "const":
            return isinstance(f, Const) and f.value == p.args[0]
        cls = PATTERN_SHAPES.get((p.kind, p.args[0]) if p.kind in ("bin", "prefix") else None)  # type: ignore[arg-type]
        if cls is None:
            raise Problem(p, "a pattern is built from ! X G F && || -> <-> U W R, names, "
                          "true, false and _")
        if p.kind == "prefix":
            return isinstance(f, cls) and self.match(f.arg, p.args[2], scope, bound)  # type: ignore[attr-defined]
        if cls in (And, Or):
            if not isinstance(f, cls):
                return False
            rest = f.args[1:]
            left, right = f.args[0], rest[0] if len(rest) == 1 else cls(rest)
        elif isinstance(f, cls):
            left, right = f.left, f.right  # type: ignore[attr-defined]  # an instance of cls, binary
        else:
            return False
        return self.match(left, p.args[1], scope, bound) and self.match(right, p.args[2], scope, bound)


def _is_colon(node: Node) -> bool:
    return node.kind == "bin" and node.args[0] == ":"


def _split(f: Formula) -> list[Formula]:
    """The top-level conjuncts of `f` (SyFCo splits items at top-level conjunctions)."""
    if f == TRUE:
        return []
    if isinstance(f, And):
        return list(f.args)
    return [f]


def _expand(pattern: str) -> list[str]:
    """Every full assignment (string of 0/1) a pattern with `*` matches."""
    choices = ["01" if c == "*" else c for c in pattern]
    return ["".join(p) for p in itertools.product(*choices)]


def _suggest(name: str, candidates: Collection[str]) -> str:
    close = difflib.get_close_matches(name, list(candidates), n=3)
    return "; did you mean " + " or ".join(f"`{c}`" for c in close) + "?" if close else ""


def _show(value: object) -> str:
    if isinstance(value, (SignalValue, BusValue, EnumValue)):
        return value.name
    if isinstance(value, frozenset):
        return "{" + ", ".join(_show(x) for x in sorted(value, key=v.order_key)) + "}"
    return str(value)


_DISPATCH: dict[str, Callable[[Evaluator, Node, Scope], Value]] = {
    "num": Evaluator._num, "const": Evaluator._const, "ident": Evaluator._ident,
    "otherwise": Evaluator._otherwise, "wild": Evaluator._wild, "call": Evaluator.call,
    "index": Evaluator._index, "set": Evaluator._set, "range": Evaluator._range,
    "size": Evaluator._size, "bin": Evaluator._bin, "prefix": Evaluator._prefix,
}
