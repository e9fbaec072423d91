"""The formula AST shared by the .mrs language, TLSF, slugsin, the GR(1) game and exports.

Nodes are immutable; equality and hashing are structural and ignore `span` (where in a
source file the node came from). `And` and `Or` are n-ary: a parser makes one node for an
unparenthesised chain ``a && b && c`` and keeps ``(a && b) && c`` nested, so that printing
with `to_text` and parsing back gives the same tree. Programs that build formulas should use
`conj`, `disj` and `neg`, which flatten and simplify constants.

The printer uses TLSF's precedence as SyFCo reads it (reference/TLSF.md), loosest first:
``R`` (left associative) < ``U`` (right) < ``W`` (right) < ``-> <->`` (right) < ``||`` <
``&&`` < prefix ``! X G F``. So ``a -> b U c`` is ``(a -> b) U c``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from typing import TYPE_CHECKING, Any, Self

if TYPE_CHECKING:
    from ..errors import SourceSpan


class Formula:
    """Base class of formula nodes. `_fields` names the attributes that make a node."""

    __slots__ = ("span", "_hash")
    _fields: tuple[str, ...] = ()
    span: SourceSpan | None
    _hash: int | None

    def __init__(self, *values: object, span: SourceSpan | None = None) -> None:
        if len(values) != len(self._fields):
            raise TypeError(f"{type(self).__name__} takes {len(self._fields)} values, "
                            f"got {len(values)}")
        for name, value in zip(self._fields, values):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "span", span)
        object.__setattr__(self, "_hash", None)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def _key(self) -> tuple[Any, ...]:
        return tuple(getattr(self, name) for name in self._fields)

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        return type(self) is type(other) and hash(self) == hash(other) and self._key() == other._key()

    def __ne__(self, other: object) -> bool:
        return not self == other

    def __hash__(self) -> int:
        h = self._hash
        if h is None:
            h = hash((type(self).__name__,) + self._key())
            object.__setattr__(self, "_hash", h)
        return h

    def __repr__(self) -> str:
        inner = ", ".join(repr(getattr(self, name)) for name in self._fields)
        return f"{type(self).__name__}({inner})"

    def __str__(self) -> str:
        return to_text(self)

    @property
    def children(self) -> tuple[Formula, ...]:
        """The sub-formulas, in order."""
        return ()

    def with_span(self, span: SourceSpan | None) -> Self:
        """The same node, carrying `span`."""
        return type(self)(*self._key(), span=span)


class Const(Formula):
    __slots__ = ("value",)
    _fields: tuple[str, ...] = ("value",)
    value: bool


class Var(Formula):
    """A proposition or Boolean variable, by name (``Waste``, ``R2.Mail``, ``loc@0``)."""

    __slots__ = ("name",)
    _fields: tuple[str, ...] = ("name",)
    name: str


class _Unary(Formula):
    __slots__ = ("arg",)
    _fields: tuple[str, ...] = ("arg",)
    arg: Formula

    @property
    def children(self) -> tuple[Formula, ...]:
        return (self.arg,)


class _Binary(Formula):
    __slots__ = ("left", "right")
    _fields: tuple[str, ...] = ("left", "right")
    left: Formula
    right: Formula

    @property
    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)


class _Nary(Formula):
    __slots__ = ("args",)
    _fields: tuple[str, ...] = ("args",)
    args: tuple[Formula, ...]

    def __init__(self, args: Iterable[Formula], span: SourceSpan | None = None) -> None:
        args = tuple(args)
        if len(args) < 2:
            raise ValueError(f"{type(self).__name__} needs at least 2 arguments, got {len(args)}; "
                             "use conj()/disj()")
        super().__init__(args, span=span)

    @property
    def children(self) -> tuple[Formula, ...]:
        return self.args


class Not(_Unary):
    __slots__ = ()


class Next(_Unary):
    __slots__ = ()


class Globally(_Unary):
    __slots__ = ()


class Finally(_Unary):
    __slots__ = ()


class And(_Nary):
    __slots__ = ()


class Or(_Nary):
    __slots__ = ()


class Implies(_Binary):
    __slots__ = ()


class Iff(_Binary):
    __slots__ = ()


class Xor(_Binary):
    """Exclusive or (slugsin's ``^``); printed as ``!(a <-> b)``."""

    __slots__ = ()


class Until(_Binary):
    __slots__ = ()


class WeakUntil(_Binary):
    __slots__ = ()


class Release(_Binary):
    __slots__ = ()


TRUE = Const(True)
FALSE = Const(False)
TEMPORAL = (Globally, Finally, Until, WeakUntil, Release)


# --- building ---------------------------------------------------------------------------

def conj(*args: Formula | Iterable[Formula]) -> Formula:
    """The conjunction of `args` (formulas or iterables of them), flattened and simplified."""
    flat: list[Formula] = []
    for a in _flatten_args(args):
        if isinstance(a, And):
            flat.extend(a.args)
        elif a == TRUE:
            continue
        elif a == FALSE:
            return FALSE
        else:
            flat.append(a)
    if not flat:
        return TRUE
    return flat[0] if len(flat) == 1 else And(flat)


def disj(*args: Formula | Iterable[Formula]) -> Formula:
    """The disjunction of `args`, flattened and simplified."""
    flat: list[Formula] = []
    for a in _flatten_args(args):
        if isinstance(a, Or):
            flat.extend(a.args)
        elif a == FALSE:
            continue
        elif a == TRUE:
            return TRUE
        else:
            flat.append(a)
    if not flat:
        return FALSE
    return flat[0] if len(flat) == 1 else Or(flat)


def neg(f: Formula) -> Formula:
    """The negation of `f`, without double negations or negated constants."""
    if isinstance(f, Not):
        return f.arg
    if isinstance(f, Const):
        return Const(not f.value)
    return Not(f)


def _flatten_args(args: Iterable[Formula | Iterable[Formula]]) -> Iterator[Formula]:
    for a in args:
        if isinstance(a, Formula):
            yield a
        else:
            yield from a


# --- inspecting -------------------------------------------------------------------------

def walk(f: Formula) -> Iterator[Formula]:
    """Every node of `f` once (a DAG's shared nodes once), parents before children."""
    seen = set()
    stack = [f]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        yield node
        stack.extend(reversed(node.children))


def nesting_depth(f: Formula) -> int:
    """How deep `f` nests: 1 for a proposition or a constant, else 1 + its deepest child
    (iterative, and each shared node of a DAG visited once)."""
    return depth_and_size(f)[0]


def expanded_size(f: Formula) -> int:
    """The number of nodes of `f` written out as a tree (a DAG's shared nodes counted at
    every use), computed without writing it out."""
    return depth_and_size(f)[1]


def depth_and_size(f: Formula) -> tuple[int, int]:
    """(`nesting_depth(f)`, `expanded_size(f)`) in one iterative pass over the DAG."""
    memo: dict[int, tuple[int, int]] = {}
    stack = [f]
    while stack:
        node = stack[-1]
        if id(node) in memo:
            stack.pop()
            continue
        kids = node.children
        pending = [c for c in kids if id(c) not in memo]
        if pending:
            stack.extend(pending)
            continue
        stack.pop()
        depth = size = 0
        for c in kids:
            d, n = memo[id(c)]
            depth = d if d > depth else depth
            size += n
        memo[id(node)] = (depth + 1, size + 1)
    return memo[id(f)]


def flatten_chains(f: Formula) -> Formula:
    """`f` with every chain of `And` under `And` (of `Or` under `Or`) made one n-ary node, as
    `conj` builds them: ``And(a, And(b, c))`` becomes ``And(a, b, c)``. Iterative and linear
    in the size of the DAG `f`: a node shared by several parents stays one node (and is
    flattened once), so that memory-shared formulas (slugsin's `$`) keep their sharing. The
    long binary chains of prefix formats (``& a & b & c d``) so cost one level of nesting."""
    parents = _parent_counts(f)
    memo: dict[int, Formula] = {}
    stack = [(f, False)]
    while stack:
        node, ready = stack.pop()
        if id(node) in memo:
            continue
        kids = _chain_operands(node, parents) if isinstance(node, (And, Or)) else list(node.children)
        if not ready:
            stack.append((node, True))
            stack.extend((k, False) for k in kids if id(k) not in memo)
            continue
        new = [memo[id(k)] for k in kids]
        if isinstance(node, (And, Or)):
            same = len(new) == len(node.args) and all(a is b for a, b in zip(new, node.args))
            memo[id(node)] = node if same else type(node)(new, span=node.span)
        elif all(a is b for a, b in zip(new, kids)):
            memo[id(node)] = node
        else:
            memo[id(node)] = type(node)(*new, span=node.span)
    return memo[id(f)]


def _parent_counts(f: Formula) -> dict[int, int]:
    """id -> how many parent edges point at the node, over the DAG `f` (iterative)."""
    count = {id(f): 0}
    stack = [f]
    while stack:
        node = stack.pop()
        for c in node.children:
            seen = id(c) in count
            count[id(c)] = count.get(id(c), 0) + 1
            if not seen:
                stack.append(c)
    return count


def _chain_operands(node: And | Or, parents: Mapping[int, int]) -> list[Formula]:
    """The operands of the chain of `node`'s type (And or Or) rooted at `node`, in order; a
    node of the chain with other parents too is an operand, not inlined."""
    kind = type(node)
    out, stack = [], list(reversed(node.args))
    while stack:
        n = stack.pop()
        if type(n) is kind and parents[id(n)] == 1:
            stack.extend(reversed(n.args))
        else:
            out.append(n)
    return out


def variables(f: Formula) -> tuple[set[str], set[str]]:
    """The pair (names used now, names used under X) of the propositions in `f`."""
    now: set[str] = set()
    nxt: set[str] = set()
    _collect_vars(f, 0, now, nxt)
    return now, nxt


def _collect_vars(f: Formula, depth: int, now: set[str], nxt: set[str]) -> None:
    stack = [(f, depth)]
    seen = set()
    while stack:
        node, d = stack.pop()
        if (id(node), d) in seen:
            continue
        seen.add((id(node), d))
        if isinstance(node, Var):
            (now if d == 0 else nxt).add(node.name)
        elif isinstance(node, Next):
            stack.append((node.arg, d + 1))
        else:
            stack.extend((c, d) for c in node.children)


def next_depth(f: Formula) -> int:
    """The deepest nesting of X in `f` (0 for a formula without X)."""
    memo = {}

    def depth(node: Formula) -> int:
        key = id(node)
        if key not in memo:
            inner = max((depth(c) for c in node.children), default=0)
            memo[key] = inner + 1 if isinstance(node, Next) else inner
        return memo[key]

    return depth(f)


def is_temporal(f: Formula) -> bool:
    """Whether `f` has a temporal operator other than X (G, F, U, W, R)."""
    return any(isinstance(n, TEMPORAL) for n in walk(f))


def evaluate(f: Formula, now: Mapping[str, object], nxt: Mapping[str, object] | None = None) -> bool:
    """The truth value of `f` (Boolean connectives and X only) at a step.

    `now` and `nxt` map proposition names to bools for the current and the next step;
    a name missing from them is a `KeyError`. Raises `ValueError` on G, F, U, W or R.
    """
    memo: dict[tuple[int, int], bool] = {}

    def ev(node: Formula, step: int) -> bool:
        key = (id(node), step)
        if key in memo:
            return memo[key]
        if isinstance(node, Const):
            r = node.value
        elif isinstance(node, Var):
            if step == 0:
                r = bool(now[node.name])
            elif step == 1 and nxt is not None:
                r = bool(nxt[node.name])
            else:
                raise ValueError(f"{node.name} is needed {step} steps ahead")
        elif isinstance(node, Not):
            r = not ev(node.arg, step)
        elif isinstance(node, And):
            r = all(ev(c, step) for c in node.args)
        elif isinstance(node, Or):
            r = any(ev(c, step) for c in node.args)
        elif isinstance(node, Implies):
            r = (not ev(node.left, step)) or ev(node.right, step)
        elif isinstance(node, Iff):
            r = ev(node.left, step) == ev(node.right, step)
        elif isinstance(node, Xor):
            r = ev(node.left, step) != ev(node.right, step)
        elif isinstance(node, Next):
            r = ev(node.arg, step + 1)
        else:
            raise ValueError(f"cannot evaluate {type(node).__name__} at one step")
        memo[key] = r
        return r

    return ev(f, 0)


def substitute(f: Formula, mapping: Mapping[str, Formula]) -> Formula:
    """`f` with every `Var` whose name is in `mapping` replaced by `mapping[name]`."""
    memo: dict[int, Formula] = {}

    def sub(node: Any) -> Formula:
        key = id(node)
        if key in memo:
            return memo[key]
        if isinstance(node, Var):
            r = mapping.get(node.name, node)
        elif isinstance(node, Const):
            r = node
        elif isinstance(node, _Nary):
            r = type(node)([sub(c) for c in node.args], span=node.span)
        elif isinstance(node, _Binary):
            r = type(node)(sub(node.left), sub(node.right), span=node.span)
        else:
            r = type(node)(sub(node.arg), span=node.span)
        memo[key] = r
        return r

    return sub(f)


# --- printing ---------------------------------------------------------------------------

# Binding strength, higher binds tighter; (level, associativity) for binary operators.
_BINARY = {
    Release: ("R", 1, "left"),
    Until: ("U", 2, "right"),
    WeakUntil: ("W", 3, "right"),
    Implies: ("->", 4, "right"),
    Iff: ("<->", 4, "right"),
}
_NARY = {Or: ("||", 5), And: ("&&", 6)}
_PREFIX = {Not: "!", Next: "X", Globally: "G", Finally: "F"}
_PREFIX_LEVEL = 7
_ATOM_LEVEL = 8


def level(f: Formula) -> int:
    """How tightly `f`'s top operator binds when printed (see the module docstring)."""
    t = type(f)
    if t in _BINARY:
        return _BINARY[t][1]
    if t in _NARY:
        return _NARY[t][1]
    if t in _PREFIX or t is Xor:
        return _PREFIX_LEVEL
    return _ATOM_LEVEL


def to_text(f: Formula) -> str:
    """`f` in the syntax of .mrs and TLSF basic format, with only the parentheses needed."""
    return _text(f)


def _paren(f: Formula, min_level: int) -> str:
    s = _text(f)
    return s if level(f) >= min_level else f"({s})"


def _text(f: Any) -> str:
    t = type(f)
    if t is Const:
        return "true" if f.value else "false"
    if t is Var:
        return f.name
    if t in _PREFIX:
        op = _PREFIX[t]
        inner = _paren(f.arg, _PREFIX_LEVEL)
        if op == "!":
            return "!" + inner
        return op + inner if inner.startswith("(") else f"{op} {inner}"
    if t is Xor:
        return f"!({_paren(f.left, 5)} <-> {_paren(f.right, 4)})"
    if t in _NARY:
        op, lv = _NARY[t]
        return f" {op} ".join(_paren(a, lv + 1) for a in f.args)
    if t in _BINARY:
        op, lv, assoc = _BINARY[t]
        left_min = lv if assoc == "left" else lv + 1
        right_min = lv if assoc == "right" else lv + 1
        return f"{_paren(f.left, left_min)} {op} {_paren(f.right, right_min)}"
    raise TypeError(f"not a formula: {f!r}")
