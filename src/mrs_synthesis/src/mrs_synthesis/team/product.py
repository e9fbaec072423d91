"""The interleaved composition of the robots' automata, explored breadth first.

A team state is one automaton state per robot. In a team step one robot steps, as its
executor does on its own (the paper's Algorithm 1, Zhao et al., Sect. III.C): it reads the
latest propositions the others published (their current states' actions, sensors and
regions) and new values of its own sensors, which the environment picks among those the
robot's sensor safety assumptions allow, and it moves to the successor with those inputs.
The others keep their states. A step whose inputs break an assumption of the robot about
another robot is a safety violation; a step without a successor that breaks none is a
deadlock. Breadth first order makes the path recorded to each team state a shortest one.

Initial team states are the combinations of the robots' initial states in which every
robot's inputs agree with what the others publish.
"""

from __future__ import annotations

from array import array
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..errors import MrsError
from ..logic.formula import variables

if TYPE_CHECKING:
    from .members import Assumption, Member, Valuation

TeamTuple = tuple[int, ...]               # one automaton state id per robot
Reader = Callable[[TeamTuple], tuple[bool, ...]]
# (sensor values or None, successor or -1, broken mixed safety assumptions, justice mask)
Move = tuple["tuple[bool, ...] | None", int, "list[Assumption]", int]
Link = tuple[int, str, int, str]          # (reader index, input name, read robot index, prop)


@dataclass
class Violation:
    """A step of robot `robot` (an index into the product's members) from team state
    `state` reading `inputs`: it breaks `assumptions` (mixed safety ones), or, with
    `assumptions` empty, has no successor (a deadlock). `state` is -1 for the initial step."""
    state: int
    robot: int
    inputs: dict[str, bool]
    assumptions: list[Assumption]
    successor: int = -1


@dataclass
class Product:
    """The reachable team states of `members` (in that order) and the steps between them.

    `states[i]` is a tuple of state ids; `parent[i]`/`by[i]` give the team state and the
    robot whose step first reached i (-1 for initial ones), `depth[i]` its distance.
    Edge e goes `src[e] -> dst[e]` by robot `robot[e]`, and `mask[e]` has bit j set when
    the stepping robot's j-th justice assumption holds on that step. `stale[i]` has bit
    ``offset[k] + j`` set when robot k's j-th remote input in team state i differs from
    what the others publish (robot k has a change to read).
    """
    members: list[Member]
    states: list[TeamTuple] = field(default_factory=list)
    parent: array = field(default_factory=lambda: array("q"))
    by: array = field(default_factory=lambda: array("b"))
    depth: array = field(default_factory=lambda: array("q"))
    src: array = field(default_factory=lambda: array("q"))
    dst: array = field(default_factory=lambda: array("q"))
    robot: array = field(default_factory=lambda: array("b"))
    mask: array = field(default_factory=lambda: array("q"))
    stale: array = field(default_factory=lambda: array("q"))
    offset: list[int] = field(default_factory=list)
    violations: list[Violation] = field(default_factory=list)
    initial_violations: list[tuple[TeamTuple, Violation]] = field(default_factory=list)
    truncated: bool = False

    def path_to(self, i: int) -> list[tuple[int | None, int]]:
        """The team states from an initial one to i, each with the index of the robot that
        stepped into it (None for the initial one)."""
        out: list[tuple[int | None, int]] = []
        while i >= 0:
            out.append((self.by[i] if self.parent[i] >= 0 else None, i))
            i = self.parent[i]
        return out[::-1]


def explore(members: list[Member], limit: int | None = None) -> Product:
    """The `Product` of `members` (`Member`s): every reachable team state and step.

    `limit` bounds the number of team states (a stop before memory runs out: the product
    is then incomplete and `Product.truncated` True).
    """
    product = Product(members)
    pos = {m.name: k for k, m in enumerate(members)}
    readers = [_reader(m, members, pos) for m in members]
    product.offset = [sum(len(mm.remote) for mm in members[:k]) for k in range(len(members))]
    steppers = [_Stepper(m, product.offset[k]) for k, m in enumerate(members)]
    firsts: set[tuple[int, int | None]] = set()
    if sum(len(mm.remote) for mm in members) > 63:
        raise MrsError("the team check handles at most 63 remote inputs per product; "
                       f"{', '.join(m.name for m in members)} read "
                       f"{sum(len(mm.remote) for mm in members)}")
    index: dict[TeamTuple, int] = {}
    for tup in initial_states(members, readers, product):
        index[tup] = len(product.states)
        product.states.append(tup)
        product.parent.append(-1)
        product.by.append(-1)
        product.depth.append(0)
    head = 0
    while head < len(product.states):
        S = product.states[head]
        stale = 0
        for k in range(len(members)):
            s = S[k]
            remote = readers[k](S)
            got = steppers[k].moves(s, remote)
            stale |= got[0]
            fresh = got[2]       # after its first use a list's violations are all recorded
            got[2] = False
            for sensors, t, broken, mask in got[1]:
                if fresh and (broken or t < 0):
                    _violation(product, firsts, head, k, sensors, remote, broken, t)
                if t < 0:
                    continue
                T = S[:k] + (t,) + S[k + 1:]
                j = index.get(T)
                if j is None:
                    if limit is not None and len(product.states) >= limit:
                        product.truncated = True
                        continue
                    j = index[T] = len(product.states)
                    product.states.append(T)
                    product.parent.append(head)
                    product.by.append(k)
                    product.depth.append(product.depth[head] + 1)
                product.src.append(head)
                product.dst.append(j)
                product.robot.append(k)
                product.mask.append(mask)
        product.stale.append(stale)
        head += 1
    return product


def _violation(product: Product, firsts: set[tuple[int, int | None]], head: int, k: int,
               sensors: tuple[bool, ...] | None, remote: tuple[bool, ...], broken: list[Assumption],
               t: int) -> None:
    """Record the first (so, breadth first, a shortest) violation of each assumption and
    the first deadlock of each robot."""
    keys: list[tuple[int, int | None]] = [(k, id(a)) for a in broken] or [(k, None)]
    if all(key in firsts for key in keys):
        return
    firsts.update(keys)
    m = product.members[k]
    inputs = dict(zip(m.remote_inputs, remote)) if sensors is None else m.next_inputs(sensors, remote)
    product.violations.append(Violation(head, k, inputs, broken, t))


class _Stepper:
    """The moves of one robot from a state for given remote values, memoized."""

    def __init__(self, member: Member, offset: int) -> None:
        self.m = member
        self.offset = offset
        self.safety = member.of("safety", True)
        self.justice = [a for a in member.assumptions if a.kind == "justice"]
        if len(self.justice) > 62:
            raise MrsError(f"the team check handles at most 62 justice assumptions per robot; "
                           f"{member.name} has {len(self.justice)}")
        self._moves: dict[tuple[int, tuple[bool, ...]], list] = {}
        self._masks: dict[tuple[int, int], int] = {}
        # the input valuation of (sensor values, remote values): the same in every state
        self._inputs: dict[tuple[tuple[bool, ...], tuple[bool, ...]], Valuation] = {}
        # the broken assumptions of a step depend on the state only through the values
        # the assumptions read now: memoized on those (`_now_keys`), the sensor and remote values
        self._now_vars = sorted(set().union(*(variables(a.conjunct.formula)[0]
                                               for a in self.safety)))
        self._now_keys: dict[int, tuple[bool | None, ...]] = {}
        self._broken: dict[tuple[tuple[bool | None, ...], tuple[bool, ...], tuple[bool, ...]],
                           list[Assumption]] = {}

    def moves(self, s: int, remote: tuple[bool, ...]) -> list:
        """[stale bits, [(sensor values, successor or -1, [broken mixed safety
        assumptions], justice mask of the step)], whether any move breaks an assumption or
        has no successor] (a list: `explore` clears the last item once it has recorded
        them, since `_violation` keeps only the first of each)."""
        key = (s, remote)
        got = self._moves.get(key)
        if got is None:
            m = self.m
            moves: list[Move] = []
            now = m.values[s]
            now_key = self._now_keys.get(s)
            if now_key is None:
                now_key = self._now_keys[s] = tuple(now.get(v) for v in self._now_vars)
            if not m.allowed[s]:
                moves.append((None, -1, [], 0))      # the environment has no move
            for sensors in m.allowed[s]:
                t = m.succ[s].get((sensors, remote), -1)
                broken = self._broken.get((now_key, sensors, remote))
                if broken is None:
                    nxt = self._inputs.get((sensors, remote))
                    if nxt is None:
                        nxt = self._inputs[sensors, remote] = m.next_inputs(sensors, remote)
                    broken = [a for a in self.safety if not a.test(now, nxt)]
                    self._broken[now_key, sensors, remote] = broken
                moves.append((sensors, t, broken, self.justice_mask(s, t) if t >= 0 else 0))
            bad = any(broken or t < 0 for _, t, broken, _ in moves)
            got = self._moves[key] = [m.stale(s, remote) << self.offset, moves, bad]
        return got

    def justice_mask(self, s: int, t: int) -> int:
        key = (s, t)
        got = self._masks.get(key)
        if got is None:
            now, nxt = self.m.values[s], self.m.values[t]
            got = 0
            for j, a in enumerate(self.justice):
                if a.test(now, nxt):
                    got |= 1 << j
            self._masks[key] = got
        return got


def _reader(member: Member, members: list[Member], pos: dict[str, int]) -> Reader:
    """A function from a team state to the remote input values `member` reads in it."""
    columns: list[tuple[int, list[bool]]] = []
    for robot, prop in member.remote:
        if robot not in pos:
            raise KeyError(f"{member.name} reads {robot}, which is not in the product")
        other = members[pos[robot]]
        columns.append((pos[robot], [other.prop(i, prop) for i in range(len(other.states))]))
    if not columns:
        return lambda S: ()
    return lambda S: tuple(col[S[k]] for k, col in columns)


def initial_states(members: list[Member], readers: list[Reader], product: Product) -> list[TeamTuple]:
    """The consistent combinations of initial states (backtracking over the robots), and,
    into `product.initial_violations`, each robot's initial assumptions about the others
    that the others' initial states break."""
    links = _links(members)
    for k, m in enumerate(members):
        _check_initial_assumptions(k, m, members, readers, links, product)
    return list(_consistent([m.initial for m in members], members, links))  # type: ignore[arg-type]  # no skip: no None


def _links(members: list[Member]) -> list[Link]:
    """[(reader index, input name, read robot index, prop)] of the team."""
    pos = {m.name: k for k, m in enumerate(members)}
    return [(k, name, pos[robot], prop)
            for k, m in enumerate(members)
            for name, (robot, prop) in zip(m.remote_inputs, m.remote)]


def _agree(members: list[Member], links: list[Link], i: int, j: int, si: int, sj: int) -> bool:
    """Do robot i in state si and robot j in state sj read each other right?"""
    for reader, name, read, prop in links:
        if (reader, read) == (i, j):
            if members[i].states[si]["inputs"][name] != members[j].prop(sj, prop):
                return False
        elif (reader, read) == (j, i):
            if members[j].states[sj]["inputs"][name] != members[i].prop(si, prop):
                return False
    return True


def _consistent(choices: Sequence[Sequence[int]], members: list[Member], links: list[Link],
                skip: int | None = None) -> Iterator[tuple[int | None, ...]]:
    """Tuples picking one state of each `choices[i]` (None where i == skip) such that
    every pair of robots reads each other right."""
    n = len(choices)
    picked: list[int | None] = []

    def extend() -> Iterator[tuple[int | None, ...]]:
        i = len(picked)
        if i == n:
            yield tuple(picked)
            return
        for s in ([None] if i == skip else choices[i]):
            if s is None or all(picked[j] is None or _agree(members, links, j, i, picked[j], s)  # type: ignore[arg-type]
                                for j in range(i)):
                picked.append(s)
                yield from extend()
                picked.pop()

    yield from extend()


def _check_initial_assumptions(k: int, m: Member, members: list[Member], readers: list[Reader],
                               links: list[Link], product: Product) -> None:
    """Robot k's initial assumptions about the others, against every consistent
    combination of the others' initial states (their own readings of robot k aside)."""
    tests = m.of("initial", True)
    sensor_init = m.of("initial", False)
    seen: set[tuple[tuple[bool, ...], tuple[int, ...]]] = set()
    for combo in _consistent([mm.initial for mm in members], members, links, skip=k):
        S = tuple(0 if s is None else s for s in combo)
        remote = readers[k](S)
        for sensors in m.sensor_choices:
            now = m.next_inputs(sensors, remote)
            if not all(a.test(now, None) for a in sensor_init):
                continue
            broken = [a for a in tests if not a.test(now, None)]
            has = any(all(m.states[s]["inputs"][x] == now[x] for x in m.inputs)
                      for s in m.initial)
            key = (remote, tuple(id(a) for a in broken))
            if (broken or not has) and key not in seen:
                seen.add(key)
                product.initial_violations.append((S, Violation(-1, k, now, broken)))
