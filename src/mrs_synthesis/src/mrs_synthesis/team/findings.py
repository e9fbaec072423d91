"""The findings a product shows about the assumptions asked of it: each violated initial or
safety assumption with its first (breadth first: shortest) run, each deadlock, each
justice assumption with a fair cycle violating it (`fair`), as `Finding`s with their lassos.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from typing import TYPE_CHECKING

from .fair import EdgeArrays, fair_cycle
from .product import Violation
from .report import Finding

if TYPE_CHECKING:
    from .members import Assumption, Member
    from .product import Product, TeamTuple
    from .report import Lasso, TeamState

# robot name -> the indices of its assumptions to report (DEADLOCK: its deadlocks), or None: all
Wanted = Mapping[str, "Collection[int] | None"]

DEADLOCK = -1                 # "its deadlocks" among the wanted assumption indices


def findings_of(product: Product, wanted: Wanted, justice: bool = True) -> list[Finding]:
    """The findings of `product` about `wanted`: robot name -> the indices of its
    assumptions to report (``DEADLOCK`` for its deadlocks), or None for all of them.
    Fair cycles are looked for only with `justice`."""
    members = product.members

    def asked(name: str, what: int) -> bool:
        return name in wanted and (wanted[name] is None or what in wanted[name])  # type: ignore[operator]

    def keep(v: Violation) -> Violation | None:
        """`v` cut down to the wanted assumptions it breaks, or None."""
        m = members[v.robot]
        if not v.assumptions:
            return v if asked(m.name, DEADLOCK) else None
        picked = [a for a in v.assumptions if asked(m.name, m.assumptions.index(a))]
        return Violation(v.state, v.robot, v.inputs, picked, v.successor) if picked else None

    out: list[Finding] = []
    seen: set[tuple[str, ...]] = set()
    for S, v in product.initial_violations:
        kept = keep(v)
        if kept is not None:
            out += _step_findings(product, kept, S, seen)
    for v in product.violations:
        kept = keep(v)
        if kept is not None:
            out += _step_findings(product, kept, product.states[kept.state], seen)
    edges = None
    required = [_sensor_mask(mm) for mm in members]
    reads = [[product.offset[r] + i for i in range(len(mm.remote))] for r, mm in enumerate(members)]
    for k, m in enumerate(members if justice else ()):
        fair = [a for a in m.assumptions if a.kind == "justice"]
        for bit, a in enumerate(fair):
            if not a.mixed or not asked(m.name, m.assumptions.index(a)):
                continue
            edges = edges or EdgeArrays(product)
            got = fair_cycle(edges, len(members), k, bit, required, reads)
            if got is not None:
                out.append(_justice_finding(product, edges, m, a, got))
    return out


def _sensor_mask(member: Member) -> int:
    justice = [a for a in member.assumptions if a.kind == "justice"]
    return sum(1 << j for j, a in enumerate(justice) if not a.mixed)


def _step_findings(product: Product, v: Violation, S: TeamTuple,
                   seen: set[tuple[str, ...]]) -> list[Finding]:
    """The first-found violation of each assumption (and deadlock of each robot)."""
    m = product.members[v.robot]
    ins = ", ".join(f"{n}={int(v.inputs[n])}" for n in m.inputs if n in v.inputs)
    if len(v.inputs) < len(m.inputs):
        ins += " (its sensor assumptions allow no sensor values)"
    prefix: Lasso = _states(product, product.path_to(v.state)) if v.state >= 0 else \
        [(None, _team(product, S, skip=v.robot))]
    out: list[Finding] = []
    if not v.assumptions:
        key: tuple[str, ...] = ("deadlock", m.name)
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


def _justice_finding(product: Product, edges: EdgeArrays, member: Member, assumption: Assumption,
                     got: tuple[int, list[int]]) -> Finding:
    entry, cycle = got
    prefix = _states(product, product.path_to(entry))
    loop: Lasso = [(product.members[int(edges.robot[e])].name,
                    _team(product, product.states[int(edges.dst[e])])) for e in cycle]
    return Finding("justice", member.name, assumption.location, assumption.text, prefix, loop)


def _states(product: Product, path: list[tuple[int | None, int]]) -> Lasso:
    return [(product.members[k].name if k is not None else None, _team(product, product.states[i]))
            for k, i in path]


def _team(product: Product, S: TeamTuple, skip: int | None = None) -> TeamState:
    return team_state(product.members, S, skip)


def team_state(members: list[Member], S: TeamTuple, skip: int | None = None) -> TeamState:
    """{robot: (state id, region, [actions set])} of team state S (robot index `skip` left out)."""
    out: TeamState = {}
    for k, m in enumerate(members):
        if k == skip:
            continue
        s = m.states[S[k]]
        out[m.name] = (S[k], s["region"], [a for a in m.actions if s["outputs"][a]])
    return out
