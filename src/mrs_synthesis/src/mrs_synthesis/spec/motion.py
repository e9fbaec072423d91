"""The fast/slow semantics of a robot that moves (docs/language.md "Motion under fast/slow semantics").

After Raman, Finucane, Kress-Gazit, "Temporal logic robot mission planning for slow and
fast actions", IROS 2012, and Raman, Piterman, Finucane, Kress-Gazit, "Timing semantics
for abstraction and execution of synthesized high-level robot control", IEEE T-RO 31(3),
2015: motion is a *slow* action. The robot commands a region (output ``goto``, an
`IntVar` over the map's regions) and senses where it is (inputs ``loc``, the region it was
last sensed inside, and ``loc@inside``, whether it is inside that region now, away from
its border). Actions are *fast*: they take effect in the step that sets them. The
environment's side of the motion is part of the encoding, not of the user's spec:

- ``motion``: the sensed region changes only to the commanded region, and only when the
  robot is inside it (``loc = r -> X loc = r || goto = t && X loc = t && X loc@inside``
  for each t adjacent to r); a robot commanded to stay where it is inside stays inside;
  it starts inside a region, without a command (``goto = loc``);
- ``motion`` justice: the robot gets inside its commanded region, or the command changes
  (``GF(loc = goto && loc@inside || X goto != goto)``), so a move cannot be cut short
  for ever by the environment, nor won by a system that keeps moving the goal;
- the system's side: it commands only the region it is in or an adjacent one, and keeps
  its command while it is between regions (``!X loc@inside -> X goto = goto``).

The strategy steps on every change of its inputs, also while the robot moves. So that a
formula holds at *every instant* of a move and not only where the automaton changes
state, a robot's own region names are read over the regions it may really be in during
a state, its sensed region and its commanded one (between them it crosses their border):

- a maximal propositional part of a formula (X allowed, no G F U W R) that occurs
  positively must hold for every choice of those regions (``G(Drop -> Staging)``: Drop
  only while sensed in Staging *and* commanded to stay there, so Drop is off before the
  robot leaves); one that occurs negatively (the trigger of a response) for some choice.
  Assumptions are read the same way, so that an assumption about another robot says
  what that robot's guarantees, read so, give (``G(P -> X !R2.P)``: R2 keeps out of P
  while this robot is in it *or is commanded there*), and the team check verifies it;
- another robot's region ``R2.P`` is read by the polarity of each occurrence: negatively
  (a trigger, or under one `!`, the common case: ``G(X R2.P -> X !P)``) as ``R2.P``,
  "R2 may be in P" (sensed there or commanded there), positively as ``R2.P@in``, "R2 is
  certainly in P" (sensed there and commanded to stay). Only the readings used become
  inputs of the game.

An initial guarantee that names only the robot's own regions (``Yard;``) says where the
robot starts, which the robot does not choose: it becomes an initial assumption.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Collection, Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ..game import INSIDE, Conjunct, IntVar
from ..gr1 import Item
from ..logic.formula import (
    TEMPORAL,
    And,
    Const,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
    Xor,
    conj,
    disj,
    is_temporal,
    neg,
    walk,
)

if TYPE_CHECKING:
    from ..game import Game
    from ..maps.regions import RegionMap

SEMANTICS = ("sync", "fastslow")
SENSED = "loc"
COMMAND = "goto"
CERTAIN = "@in"        # suffix of another robot's "certainly in" reading


def sensed_var(regions: Sequence[str]) -> IntVar:
    """The environment `IntVar` of the region the robot was last sensed inside."""
    return _int_var(SENSED, regions, "env")


def command_var(regions: Sequence[str]) -> IntVar:
    """The system `IntVar` of the region the robot is commanded to."""
    return _int_var(COMMAND, regions, "sys")


def _int_var(name: str, regions: Sequence[str], owner: str) -> IntVar:
    nbits = max(1, (len(regions) - 1).bit_length())
    return IntVar(name, [f"{name}@{i}" for i in range(nbits)], list(regions), owner)


def at(region: str, var: IntVar) -> str:
    """The derived proposition "`var` has value `region`" (``Yard@loc``, ``Yard@goto``)."""
    return f"{region}@{var.name}"


def region_defines(sensed: IntVar, command: IntVar) -> dict[str, Formula]:
    """``Yard@loc`` and ``Yard@goto`` for each region, as formulas over the bits."""
    defines: dict[str, Formula] = {}
    for var in (sensed, command):
        for i, region in enumerate(var.values):
            defines[at(region, var)] = var.value_formula(i)
    return defines


# --- reading the user's formulas ---------------------------------------------------------

class Reader:
    """Rewrites a robot's formulas into the fast/slow game's propositions (module doc).

    `regions`: the robot's own region names (the map's); `remote_regions`: the names
    ``R2.P`` of other robots' locations. `used` collects the remote readings the
    formulas need (``R2.P``, ``R2.P@in``).
    """

    def __init__(self, regions: Iterable[str], remote_regions: Iterable[str], sensed: IntVar | None,
                 command: IntVar | None) -> None:
        self.regions = set(regions)
        self.remote = set(remote_regions)
        self.sources: tuple[IntVar, IntVar] = (sensed, command)  # type: ignore[assignment]  # None: no own regions to read
        self.used: set[str] = set()

    def guarantee(self, formula: Formula) -> Formula:
        return self._read(formula, True)

    def assumption(self, formula: Formula) -> Formula:
        return self._read(formula, True)

    def placement(self, formula: Formula) -> Formula:
        """A formula that places the robot (`initial_placement`), over its sensed region."""
        return _by_depth(formula, self.regions, {0: self.sources[0]})

    def initial_placement(self, formula: Formula) -> bool:
        """Whether `formula` (a conjunct of a guarantee) only places the robot: no temporal
        operator, no X, and only the robot's own region names."""
        if is_temporal(formula) or any(isinstance(n, Next) for n in walk(formula)):
            return False
        names = {n.name for n in walk(formula) if isinstance(n, Var)}
        return bool(names) and names <= self.regions

    def _read(self, f: Formula, positive: bool) -> Formula:
        """`f` with each maximal propositional part read for `positive` occurrence."""
        return _by_polarity(f, positive, lambda g: not is_temporal(g), self._propositional)

    def _propositional(self, f: Formula, positive: bool) -> Formula:
        """A propositional part: every (positive) or some (negative) choice of the sensed
        or the commanded region at each X-depth where own regions occur."""
        f = self._polarize(f, positive)
        depths = sorted(_region_depths(f, self.regions))
        if not depths:
            return f
        instances: list[Formula] = []
        for choice in itertools.product(self.sources, repeat=len(depths)):
            by_depth = dict(zip(depths, choice))
            instances.append(_by_depth(f, self.regions, by_depth))
        return (conj if positive else disj)(instances).with_span(f.span)

    def _polarize(self, f: Formula, positive: bool) -> Formula:
        """`f` with each occurrence of another robot's region read by its polarity."""
        def leaf(g: Formula) -> bool:
            return isinstance(g, Var) or not any(isinstance(n, Var) and n.name in self.remote
                                                  for n in walk(g))
        return _by_polarity(f, positive, leaf, self._remote_reading)

    def _remote_reading(self, f: Formula, positive: bool) -> Formula:
        if not isinstance(f, Var) or f.name not in self.remote:
            return f
        name = f.name + CERTAIN if positive else f.name
        self.used.add(name)
        return Var(name, span=f.span)


def _by_polarity(f: Any, positive: bool, is_leaf: Callable[[Formula], bool],
                 leaf: Callable[[Formula, bool], Formula]) -> Formula:
    """`f` rebuilt with ``leaf(g, positive)`` in place of each maximal subformula g for
    which ``is_leaf(g)``, `positive` being the polarity of its occurrence (``<->`` and
    ``^`` are expanded so that each operand has one)."""
    if is_leaf(f):
        return leaf(f, positive)
    t = type(f)
    if t is Not:
        return Not(_by_polarity(f.arg, not positive, is_leaf, leaf), span=f.span)
    if t is Implies:
        return Implies(_by_polarity(f.left, not positive, is_leaf, leaf),
                       _by_polarity(f.right, positive, is_leaf, leaf), span=f.span)
    if t in (Iff, Xor):
        return _by_polarity(_expand(f), positive, is_leaf, leaf)
    if t in (And, Or):
        return t([_by_polarity(a, positive, is_leaf, leaf) for a in f.args], span=f.span)
    if isinstance(f, Next) or isinstance(f, TEMPORAL):
        return type(f)(*[_by_polarity(c, positive, is_leaf, leaf) for c in f.children],
                       span=f.span)
    raise TypeError(f"unexpected {t.__name__}")  # pragma: no cover - every node is above


def _expand(f: Iff | Xor) -> Formula:
    """``a <-> b`` as ``(a -> b) && (b -> a)``; ``a ^ b`` as ``(a || b) && !(a && b)``."""
    a, b = f.left, f.right
    if isinstance(f, Iff):
        return And((Implies(a, b), Implies(b, a)), span=f.span)
    return And((Or((a, b)), Not(And((a, b)))), span=f.span)


def _region_depths(f: Formula, regions: Collection[str]) -> set[int]:
    """The X-depths at which names of `regions` occur in `f`."""
    out: set[int] = set()
    stack = [(f, 0)]
    while stack:
        node, d = stack.pop()
        if isinstance(node, Var):
            if node.name in regions:
                out.add(d)
        else:
            stack.extend((c, d + isinstance(node, Next)) for c in node.children)
    return out


def _by_depth(f: Any, regions: Collection[str], by_depth: dict[int, IntVar], depth: int = 0) -> Formula:
    """`f` with each region name at X-depth d replaced by its reading `by_depth[d]`."""
    t = type(f)
    if t is Var:
        if f.name in regions:
            return Var(at(f.name, by_depth[depth]), span=f.span)
        return f
    if t is Const:
        return f
    inner = depth + (t is Next)
    return type(f)(*[_rebuild(c, regions, by_depth, inner) for c in _fields(f)], span=f.span)


def _rebuild(value: Formula | tuple[Formula, ...], regions: Collection[str], by_depth: dict[int, IntVar],
             depth: int) -> Formula | tuple[Formula, ...]:
    if isinstance(value, tuple):
        return tuple(_by_depth(c, regions, by_depth, depth) for c in value)
    return _by_depth(value, regions, by_depth, depth)


def _fields(f: Formula) -> list[Any]:
    return [getattr(f, name) for name in f._fields]


def read_items(reader: Reader, assumptions: Iterable[Item], guarantees: Iterable[Item],
               ) -> tuple[list[Item], list[Item]]:
    """(assumptions, guarantees) as `gr1.Item` lists over the game's propositions.

    A guarantee's top-level conjuncts that only place the robot become assumptions."""
    from ..gr1.shapes import split
    asm = [Item(reader.assumption(i.formula), i.span, i.text) for i in assumptions]
    gar: list[Item] = []
    for item in guarantees:
        parts = split(item.formula)
        placing = [p for p in parts if reader.initial_placement(p)]
        for p in placing:
            asm.append(Item(reader.placement(p), p.span or item.span,
                            _text(p, item, len(parts))))
        rest = [p for p in parts if not any(p is q for q in placing)]
        if not rest:
            continue
        body = rest[0] if len(rest) == 1 else And(tuple(rest), span=item.formula.span)
        gar.append(Item(reader.guarantee(body), item.span, item.text))
    return asm, gar


def _text(part: Formula, item: Item, count: int) -> str:
    return item.text if count == 1 else str(part)


# --- the motion parts of the game ----------------------------------------------------------

def add_motion(game: Game, sensed: IntVar, command: IntVar, region_map: RegionMap) -> None:
    """Append the environment's and the system's motion conjuncts (module doc) to `game`."""
    name = game.name
    regions = sensed.values
    n = len(regions)
    order = {r: i for i, r in enumerate(regions)}
    adjacency = {r: sorted(region_map.adjacency[r], key=order.__getitem__) for r in regions}
    inside = Var(INSIDE)

    def is_(var: IntVar, region: str, primed: bool = False) -> Formula:
        v = Var(at(region, var))
        return Next(v) if primed else v

    def add(part: str, formula: Formula, text: str, origin: str = "motion") -> None:
        getattr(game, part).append(Conjunct(formula, None, text, origin))

    if n < 2 ** len(sensed.bits):
        sensed_some = disj(is_(sensed, r) for r in regions)
        command_some = disj(is_(command, r) for r in regions)
        add("env_init", sensed_some, f"{name} is sensed in one of its {n} regions")
        add("env_safety", Next(sensed_some), f"{name} is sensed in one of its {n} regions")
        add("sys_init", command_some, f"{name} commands one of its {n} regions")
        add("sys_safety", Next(command_some), f"{name} commands one of its {n} regions")
    add("env_init", inside, f"{name} starts inside a region")
    same = disj(conj(is_(sensed, r), is_(command, r)) for r in regions)
    add("sys_init", same, f"{name} starts without a motion command (goto = loc)")
    for r in regions:
        moves = [conj(is_(command, t), is_(sensed, t, True), Next(inside)) for t in adjacency[r]]
        where = ", ".join(adjacency[r]) or "nowhere"
        add("env_safety", Implies(is_(sensed, r), disj([is_(sensed, r, True)] + moves)),
            f"{name} leaves {r} only for the region it is commanded to ({where}), "
            "arriving inside it")
    add("env_safety", Implies(conj(inside, same), Next(inside)),
        f"{name} stays inside the region it is commanded to stay in")
    changed = disj(conj(is_(command, r), Next(neg(is_(command, r)))) for r in regions)
    add("env_justice", disj(conj(same, inside), changed),
        f"{name} gets inside the region it is commanded to, unless the command changes")
    for r in regions:
        targets = [r] + adjacency[r]
        add("sys_safety", Implies(is_(sensed, r, True),
                                  disj(is_(command, t, True) for t in targets)),
            f"{name} in {r} commands only {', '.join(targets)}")
    keep = conj(Implies(is_(command, r), Next(is_(command, r))) for r in regions)
    add("sys_safety", Implies(Next(neg(inside)), keep),
        f"{name} keeps its motion command while it is between regions")


def add_remote_mutex(game: Game, used: Collection[str], region_names: Sequence[str]) -> None:
    """What the environment knows of another robot's readings ``R2.P`` and ``R2.P@in``.

    Per other robot: it is certainly in at most one region, and then possibly in no other
    one; what it is certainly in it is possibly in; it is possibly in at most two regions
    (its sensed and its commanded one); and in at least one when every region is read.
    """
    regions = set(region_names)
    by_robot: dict[str, set[str]] = {}
    for name in sorted(used):
        base = name[:-len(CERTAIN)] if name.endswith(CERTAIN) else name
        owner, _, prop = base.partition(".")
        if prop in regions:
            by_robot.setdefault(owner, set()).add(prop)
    for owner, props in sorted(by_robot.items()):
        ordered = [r for r in region_names if r in props]
        maybe = {p: f"{owner}.{p}" for p in ordered if f"{owner}.{p}" in used}
        sure = {p: f"{owner}.{p}{CERTAIN}" for p in ordered if f"{owner}.{p}{CERTAIN}" in used}
        parts: list[Formula] = []
        names = list(sure.values())
        parts += [neg(conj(Var(a), Var(b))) for i, a in enumerate(names) for b in names[i + 1:]]
        for p, c in sure.items():
            parts += [Implies(Var(c), Var(maybe[p]))] if p in maybe else []
            parts += [Implies(Var(c), neg(Var(m))) for q, m in maybe.items() if q != p]
        m = list(maybe.values())
        parts += [neg(conj(Var(a), Var(b), Var(c))) for a, b, c in itertools.combinations(m, 3)]
        if len(m) == len(region_names):
            parts.append(disj(Var(a) for a in m))
        formula = conj(parts)
        if formula == conj():
            continue
        text = f"{owner} is certainly in at most one region, possibly in at most two"
        game.env_init.append(Conjunct(formula, None, text, "mutex"))
        game.env_safety.append(Conjunct(Next(formula), None, text, "mutex"))
