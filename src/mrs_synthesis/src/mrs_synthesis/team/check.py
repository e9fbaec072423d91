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

import os
import time

from ..automaton import read_automaton
from ..errors import MrsError
from .fair import EdgeArrays, fair_cycle
from .members import Member
from .product import explore
from .report import ConeStats, Finding, TeamReport

DEFAULT_LIMIT = 2_000_000     # team states per product before the check gives up


def check_team(spec, automata=None, init="default", cones=True, limit=DEFAULT_LIMIT):
    """The `TeamReport` of the team of `spec` (a .mrs path, read under the synchronous
    semantics, or a loaded `MrsSpec` of either semantics).

    `automata` maps robot names to automaton files or loaded automaton dicts; robots
    missing from it (all, when None) are synthesized with initial semantics `init`.
    `cones=False` explores the whole team's product instead of each cone of influence.
    `limit` bounds the team states of one product. Raises `MrsError` for a robot that
    is unrealizable or an automaton that does not fit its robot.
    """
    t0 = time.perf_counter()
    spec = _load(spec)
    members = _members(spec, automata or {}, init)
    names = [m.name for m in members]
    report = TeamReport(spec=spec.path, robots=names, notes=_stale_notes(spec, members))
    report.checked = sum(a.mixed for m in members for a in m.assumptions)
    by_cone = {}
    for m in members:
        cone = _cone(m.name, members) if cones else frozenset(names)
        by_cone.setdefault(cone, []).append(m.name)
    findings = []
    for cone, owners in by_cone.items():
        cone_members = [m for m in members if m.name in cone]
        t1 = time.perf_counter()
        product = explore(cone_members, limit=limit)
        findings += _findings(product, owners)
        report.products.append(ConeStats([m.name for m in cone_members], len(product.states),
                                         len(product.src), time.perf_counter() - t1,
                                         product.truncated))
    order = {n: i for i, n in enumerate(names)}
    findings.sort(key=lambda f: (order[f.robot], f.kind == "deadlock", _line_key(f.location)))
    report.findings = findings
    report.seconds = time.perf_counter() - t0
    return report


def _load(spec):
    if isinstance(spec, (str, os.PathLike)):
        from ..spec import load_mrs
        return load_mrs(os.fspath(spec))
    return spec


def _members(spec, automata, init):
    names = {r.name for r in spec.robots}
    unknown = sorted(set(automata) - names)
    if unknown:
        raise MrsError(f"automata given for {', '.join(unknown)}, which the spec does not have; "
                       f"robots: {', '.join(r.name for r in spec.robots)}")
    out = []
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


def _stale_notes(spec, members):
    """A note for each given automaton synthesized from another version of the spec file."""
    from ..strategy.props import spec_entry
    here = spec_entry(spec.robots[0].game)["sha256"] if spec.robots else None
    notes = []
    for m in members:
        theirs = (m.automaton.get("spec") or {}).get("sha256")
        if here and theirs and theirs != here:
            notes.append(f"{m.name}'s automaton ({m.origin}) was synthesized from another "
                         f"version of {spec.path}")
    return notes


def _synthesize(game, init):
    from ..solver import solve
    from ..strategy import explicit_strategy
    solution = solve(game, init=init)
    if not solution.realizable:
        raise MrsError(f"{game.name} is unrealizable (--init {init}); "
                       "the team check needs every robot's automaton")
    return explicit_strategy(solution)


def _cone(name, members):
    """The robots robot `name` depends on, transitively, itself included."""
    reads = {m.name: m.reads for m in members}
    cone, todo = {name}, [name]
    while todo:
        for r in reads[todo.pop()]:
            if r not in cone:
                cone.add(r)
                todo.append(r)
    return frozenset(cone)


def _findings(product, owners):
    """The findings about the robots `owners` (those whose cone `product` is)."""
    members = product.members
    out, seen = [], set()
    for S, v in product.initial_violations:
        if members[v.robot].name in owners:
            out += _step_findings(product, v, S, seen)
    for v in product.violations:
        if members[v.robot].name in owners:
            out += _step_findings(product, v, product.states[v.state], seen)
    edges = EdgeArrays(product)
    required = [_sensor_mask(mm) for mm in members]
    reads = [[product.offset[r] + i for i in range(len(mm.remote))] for r, mm in enumerate(members)]
    for k, m in enumerate(members):
        if m.name not in owners:
            continue
        justice = [a for a in m.assumptions if a.kind == "justice"]
        for bit, a in enumerate(justice):
            if not a.mixed:
                continue
            got = fair_cycle(edges, len(members), k, bit, required, reads)
            if got is not None:
                out.append(_justice_finding(product, edges, m, a, got))
    return out


def _sensor_mask(member):
    justice = [a for a in member.assumptions if a.kind == "justice"]
    return sum(1 << j for j, a in enumerate(justice) if not a.mixed)


def _step_findings(product, v, S, seen):
    """The first-found violation of each assumption (and deadlock of each robot)."""
    m = product.members[v.robot]
    ins = ", ".join(f"{n}={int(v.inputs[n])}" for n in m.inputs if n in v.inputs)
    if len(v.inputs) < len(m.inputs):
        ins += " (its sensor assumptions allow no sensor values)"
    prefix = _states(product, product.path_to(v.state)) if v.state >= 0 else \
        [(None, _team(product, S, skip=v.robot))]
    out = []
    if not v.assumptions:
        key = ("deadlock", m.name)
        if key not in seen:
            seen.add(key)
            where = "initially" if v.state < 0 else f"in state {S[v.robot]}"
            out.append(Finding("deadlock", m.name, m.name, "", prefix,
                               step=f"{where} for inputs {ins}"))
        return out
    for a in v.assumptions:
        key = (m.name, a.location, a.text)
        if key in seen:
            continue
        seen.add(key)
        kind = "initial" if v.state < 0 else "safety"
        what = "starts reading" if v.state < 0 else f"steps from state {S[v.robot]} reading"
        out.append(Finding(kind, m.name, a.location, a.text, prefix, step=f"{m.name} {what} {ins}"))
    return out


def _justice_finding(product, edges, member, assumption, got):
    entry, cycle = got
    prefix = _states(product, product.path_to(entry))
    loop = [(product.members[int(edges.robot[e])].name, _team(product, product.states[int(edges.dst[e])]))
            for e in cycle]
    return Finding("justice", member.name, assumption.location, assumption.text, prefix, loop)


def _states(product, path):
    return [(product.members[k].name if k is not None else None, _team(product, product.states[i]))
            for k, i in path]


def _team(product, S, skip=None):
    out = {}
    for k, m in enumerate(product.members):
        if k == skip:
            continue
        s = m.states[S[k]]
        out[m.name] = (S[k], s["region"], [a for a in m.actions if s["outputs"][a]])
    return out


def _line_key(location):
    parts = location.rsplit(":", 2)
    try:
        return (parts[0], int(parts[1]), int(parts[2]))
    except (IndexError, ValueError):
        return (location, 0, 0)
