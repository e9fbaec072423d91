"""`check_team`: do the robots' assumptions about each other hold in the composed team?

Each robot's controller is correct only while its assumptions hold (Bloem et al., JCSS
2012: a GR(1) strategy guarantees ``assumptions -> guarantees``); some of them are about
other robots (the paper's Fig. 2: R1 assumes ``GF(R2.act2)``). This composes the robots'
automata (`product`, interleaved steps) and decides, for every assumption of every robot
that mentions another robot's propositions, whether the team can violate it: an initial
or safety assumption by a reachable step that breaks it, a justice assumption by a
reachable fair cycle on which it never holds (`fair`). It also reports deadlocks.

Cone of influence: robot k's steps depend only on the robots it reads, theirs on the
robots those read, and so on; the check of robot k's assumptions explores the product of
that cone only (exact: the robots outside it neither influence the cone nor are needed
for its fairness). Robots with the same cone share one product.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ..automaton import read_automaton
from ..errors import MrsError
from .findings import findings_of
from .members import Member
from .product import explore
from .report import ConeStats, TeamReport
from .subteam import check_subteams, cone

if TYPE_CHECKING:
    from ..game import Game
    from ..spec import MrsSpec
    from .report import Finding

DEFAULT_LIMIT = 2_000_000     # team states per explicit product before BDDs take over


def check_team(spec: str | os.PathLike[str] | MrsSpec,
               automata: Mapping[str, str | os.PathLike[str] | dict[str, Any]] | None = None,
               init: str = "default", cones: bool = True, limit: int = DEFAULT_LIMIT,
               subteams: bool = True, symbolic: bool = True) -> TeamReport:
    """The `TeamReport` of the team of `spec` (a .mrs path, read under the synchronous
    semantics, or a loaded `MrsSpec` of either semantics).

    `automata` maps robot names to automaton files or loaded automaton dicts; robots
    missing from it (all, when None) are synthesized with initial semantics `init`.
    `subteams` (the default) checks each assumption on the smallest sub-team that can
    affect it first (`subteam`); `subteams=False` explores each robot's whole cone of
    influence, and `cones=False` the whole team's product. `limit` bounds the team states
    of one explicit product; a product past it is checked with BDDs (`symbolic`) unless
    `symbolic` is False. Raises `MrsError` for a robot that is unrealizable or an
    automaton that does not fit its robot.
    """
    t0 = time.perf_counter()
    spec = _load(spec)
    members = _members(spec, automata or {}, init)
    names = [m.name for m in members]
    report = TeamReport(spec=spec.path, robots=names, notes=_stale_notes(spec, members))
    report.checked = sum(a.mixed for m in members for a in m.assumptions)
    if subteams and cones:
        findings = check_subteams(members, report, limit, symbolic)
    else:
        findings = _check_cones(members, report, cones, limit)
    order = {n: i for i, n in enumerate(names)}
    findings.sort(key=lambda f: (order[f.robot], f.kind == "deadlock", _line_key(f.location)))
    report.findings = findings
    report.seconds = time.perf_counter() - t0
    return report


def _check_cones(members: list[Member], report: TeamReport, cones: bool, limit: int) -> list[Finding]:
    """The findings of every robot on the product of its cone (of the team if not
    `cones`), each product's statistics into `report.products`."""
    names = [m.name for m in members]
    by_cone: dict[frozenset[str], list[str]] = {}
    for m in members:
        group = cone(m.name, members) if cones else frozenset(names)
        by_cone.setdefault(group, []).append(m.name)
    findings: list[Finding] = []
    for group, owners in by_cone.items():
        cone_members = [m for m in members if m.name in group]
        t1 = time.perf_counter()
        product = explore(cone_members, limit=limit)
        wanted = {n: None for n in owners}
        findings += findings_of(product, wanted)
        report.products.append(ConeStats([m.name for m in cone_members], len(product.states),
                                         len(product.src), time.perf_counter() - t1,
                                         product.truncated))
    return findings


def _load(spec: str | os.PathLike[str] | MrsSpec) -> MrsSpec:
    if isinstance(spec, (str, os.PathLike)):
        from ..spec import load_mrs
        return load_mrs(os.fspath(spec))
    return spec


def _members(spec: MrsSpec, automata: Mapping[str, str | os.PathLike[str] | dict[str, Any]],
             init: str) -> list[Member]:
    names = {r.name for r in spec.robots}
    unknown = sorted(set(automata) - names)
    if unknown:
        raise MrsError(f"automata given for {', '.join(unknown)}, which the spec does not have; "
                       f"robots: {', '.join(r.name for r in spec.robots)}")
    out: list[Member] = []
    for r in spec.robots:
        given = automata.get(r.name)
        if given is None:
            data, origin = _synthesize(r.game, init), f"<{r.name} synthesized>"
        elif isinstance(given, dict):
            data, origin = given, f"<{r.name}'s automaton>"
        else:
            data, origin = read_automaton(os.fspath(given)), os.fspath(given)
        out.append(Member(r.game, data, names, origin))
    return out


def _stale_notes(spec: MrsSpec, members: list[Member]) -> list[str]:
    """A note for each given automaton synthesized from another version of the spec file."""
    from ..strategy.props import spec_entry
    here = spec_entry(spec.robots[0].game)["sha256"] if spec.robots else None
    notes: list[str] = []
    for m in members:
        theirs = (m.automaton.get("spec") or {}).get("sha256")
        if here and theirs and theirs != here:
            notes.append(f"{m.name}'s automaton ({m.origin}) was synthesized from another "
                         f"version of {spec.path}")
    return notes


def _synthesize(game: Game, init: str) -> dict[str, Any]:
    from ..solver import solve
    from ..strategy import explicit_strategy
    solution = solve(game, init=init)
    if not solution.realizable:
        raise MrsError(f"{game.name} is unrealizable (--init {init}); "
                       "the team check needs every robot's automaton")
    return explicit_strategy(solution)


def _line_key(location: str) -> tuple[str, int, int]:
    parts = location.rsplit(":", 2)
    try:
        return (parts[0], int(parts[1]), int(parts[2]))
    except (IndexError, ValueError):
        return (location, 0, 0)
