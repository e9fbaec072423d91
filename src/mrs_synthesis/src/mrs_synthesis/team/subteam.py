"""Each assumption checked on the smallest sub-team that can affect it, grown only as far
as a violation needs.

An assumption of robot k reads the propositions of the robots `Assumption.about`; its
first sub-team is k and those robots. Every other input of the sub-team's robots (what
robots outside it publish) is *free*: the product treats it as a sensor that no
assumption constrains, with no compassion for it. That over-approximates the team: a run
of the whole team, with the steps of the robots outside the sub-team taken as steps that
change free values, is a run of the sub-team's product with the same fairness (each
robot of the sub-team steps infinitely often, its sensor justice holds, it reads a change
of an input from another robot of the sub-team infinitely often if offered one
infinitely often). So an assumption that holds on the sub-team holds on the team (the
cone-of-influence reduction of Clarke, Grumberg, Peled, "Model Checking", 1999, Sect.
13.2, taken below the cone, as in localization reduction: Kurshan, "Computer-Aided
Verification of Coordinating Processes", 1994). A violation found there may be spurious:
the sub-team then grows by the robots it reads (one step of the read graph) and the
assumption is checked again, until the violation goes away or the sub-team is the
assumption's robot's cone, where the product is exact and the violation real. A product
past the limit is checked with BDDs (`symbolic`); a violation only seen on a sub-team
whose larger products are out of reach is reported as possible (`Finding.certain`).

A robot's deadlocks start from the robot alone, every input free.
"""

from __future__ import annotations

import time
from collections.abc import Collection, Iterable, Mapping
from typing import TYPE_CHECKING

from .findings import DEADLOCK, findings_of
from .members import Member
from .product import explore
from .report import ConeStats

if TYPE_CHECKING:
    from .findings import Wanted
    from .members import Assumption
    from .report import Finding, TeamReport

Team = frozenset[str]
What = tuple[str, int]     # (robot, assumption index or DEADLOCK)

SWITCH = 50_000    # team states an explicit product may have before BDDs take over


def cone(name: str, members: Iterable[Member]) -> Team:
    """The robots robot `name` depends on, transitively, itself included."""
    reads = {m.name: m.reads for m in members}
    out, todo = {name}, [name]
    while todo:
        for r in reads[todo.pop()]:
            if r not in out:
                out.add(r)
                todo.append(r)
    return frozenset(out)


def first_team(member: Member, assumption: Assumption) -> Team:
    """The sub-team an assumption is checked on first: its robot and the robots it reads."""
    return frozenset({member.name} | assumption.about)


def grow(team: Iterable[str], by_name: Mapping[str, Member]) -> Team:
    """`team` and every robot one of its robots reads."""
    return frozenset(team).union(*(by_name[n].reads for n in team))


def check_subteams(members: list[Member], report: TeamReport, limit: int,
                   symbolic: bool = True) -> list[Finding]:
    """The findings of every assumption about other robots and every deadlock of
    `members` (`Member`s of the whole team), by sub-teams; each product explored goes
    into `report.products`."""
    by_name = {m.name: m for m in members}
    names = [m.name for m in members]
    asks: dict[Team, set[What]] = {}                   # sub-team -> {(robot, assumption index or DEADLOCK)}
    items: dict[What, _Item] = {}                  # (robot, what) -> _Item

    def ask(team: Team, item: What) -> None:
        asks.setdefault(team, set()).add(item)

    for m in members:
        for i, a in enumerate(m.assumptions):
            if a.mixed:
                items[(m.name, i)] = _Item(first_team(m, a))
        items[(m.name, DEADLOCK)] = _Item(frozenset({m.name}))
    for item, st in items.items():
        ask(st.grown, item)
    built: dict[tuple[str, Team], Member] = {}
    findings: list[Finding] = []
    while asks:
        # smallest first: every ask for a sub-team comes from a smaller one
        team = min(asks, key=lambda t: (len(t), sorted(t)))
        pending = {i for i in asks.pop(team) if not items[i].done}
        if not pending:
            continue
        wanted: dict[str, set[int]] = {}
        for robot, what in pending:
            wanted.setdefault(robot, set()).add(what)
        sub = [_member(by_name[n], names, team, built) for n in names if n in team]
        free = sorted({r for mm in sub for r in mm.freed})
        got, stats = _check(sub, wanted, limit, symbolic)
        stats.free = free
        report.products.append(stats)
        seen: dict[What, Finding] = {}
        for f in got:
            f.robots, f.free = [m.name for m in sub], free
            for what in _whats(by_name[f.robot], f):
                seen.setdefault((f.robot, what), f)
        for item in sorted(pending, key=str):
            st, found = items[item], seen.get(item)
            if found is not None and (not free or stats.truncated):
                found.certain = not free    # exact, or past the limit: say so
                findings.append(found)
                st.done = True
            elif found is None and not stats.truncated:
                st.done = True              # holds on an over-approximation
            else:
                st.finding = found or st.finding
                for nxt in st.advance(team, by_name):
                    ask(nxt, item)
    for st in items.values():
        if not st.done and st.finding is not None:
            st.finding.certain = False      # seen on a sub-team, its larger ones cut
            findings.append(st.finding)
    return _unique(findings)


class _Item:
    """Where the check of one assumption (or a robot's deadlocks) stands: `grown` is the
    sub-team of the last growth step; `waiting` the one-robot extensions of it still to
    be checked; `finding` the last violation seen (on an over-approximation)."""

    def __init__(self, first: Team) -> None:
        self.grown = first
        self.waiting: set[Team] = set()
        self.finding: Finding | None = None
        self.done = False

    def advance(self, team: Team, by_name: Mapping[str, Member]) -> list[Team]:
        """The sub-teams to check next after a violation (or a cut product) on `team`:
        after a growth step, each extension of it by one robot it reads (a violation
        that one more robot rules out needs no bigger product); when every extension
        shows it too, the sub-team with every robot read (the next growth step)."""
        self.waiting.discard(team)
        if team == self.grown:
            more = sorted(grow(team, by_name) - team)
            if len(more) > 1:
                self.waiting = {team | {r} for r in more}
                return sorted(self.waiting, key=sorted)
        elif self.waiting:
            return []
        bigger = grow(self.grown, by_name)
        if bigger == self.grown:
            return []                       # the cone, cut: nothing left to try
        self.grown = bigger
        self.waiting = set()
        return [self.grown]


def _check(sub: list[Member], wanted: Wanted, limit: int,
           symbolic: bool) -> tuple[list[Finding], ConeStats]:
    """(findings, `ConeStats`) of the product of `sub` about `wanted`: explicit up to
    `limit` team states (`SWITCH` with `symbolic`), with BDDs past it."""
    t0 = time.perf_counter()
    product = explore(sub, limit=min(limit, SWITCH) if symbolic else limit)
    names = [m.name for m in sub]
    if product.truncated and symbolic:
        from .symbolic import check_symbolic
        got, states, steps = check_symbolic(product, wanted)
        return got, ConeStats(names, states, steps, time.perf_counter() - t0,
                              method="symbolic")
    got = findings_of(product, wanted, justice=not product.truncated)
    stats = ConeStats(names, len(product.states), len(product.src),
                      time.perf_counter() - t0, product.truncated)
    return got, stats


def _member(member: Member, names: Collection[str], team: Team,
            built: dict[tuple[str, Team], Member]) -> Member:
    """`member` with the inputs it reads from robots outside `team` free (memoized)."""
    key = (member.name, frozenset(member.reads) & team)
    got = built.get(key)
    if got is None:
        if key[1] == frozenset(member.reads):
            got = member
        else:
            got = Member(member.game, member.automaton, names, member.origin, present=team)
        built[key] = got
    return got


def _whats(member: Member, finding: Finding) -> list[int]:
    """The indices of `member`'s assumptions a finding is about (DEADLOCK for a deadlock)."""
    if finding.kind == "deadlock":
        return [DEADLOCK]
    return [i for i, a in enumerate(member.assumptions)
            if a.location == finding.location and a.text == finding.text]


def _unique(findings: list[Finding]) -> list[Finding]:
    seen: set[tuple[str, str, str, str]] = set()
    out: list[Finding] = []
    for f in findings:
        key = (f.kind, f.robot, f.location, f.text)
        if key not in seen:
            seen.add(key)
            out.append(f)
    return out
