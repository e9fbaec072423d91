"""What a team check found, printable: `Finding`, `TeamReport`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TypeAlias

# {robot: (state id, region, [actions set])} of one team state
TeamState: TypeAlias = "dict[str, tuple[int, str | None, list[str]]]"
# [(the robot whose step led there, None at the start; the team state)]
Lasso: TypeAlias = "list[tuple[str | None, TeamState]]"

KINDS = ("initial", "safety", "justice", "deadlock")
MAX_LINES = 12          # lasso lines printed per finding part (the rest is elided)


@dataclass
class Finding:
    """One problem of the team.

    `kind`: ``"initial"``, ``"safety"`` or ``"justice"`` (an assumption of `robot` about
    another robot the team can violate) or ``"deadlock"`` (`robot`'s automaton has no
    successor for what the others do, though none of its assumptions is broken).
    `location` is the assumption's ``path:line:col`` (the robot's name for a deadlock),
    `text` its source text. `prefix` and `cycle` are the lasso: lists of ``(stepper,
    state)``, where `state` maps each robot of the product to ``(state id, region,
    [actions set])`` and `stepper` names the robot whose step led there (None at the
    start); `cycle` is empty for a finite run. `step` describes the last, bad step.
    `robots` is the sub-team whose product the run is in (the robots the finding
    involves); `free` the robots outside it whose outputs that product left unconstrained.
    `certain` is False for a run found only on a sub-team with free outputs, whose larger
    products were cut: the violation may be spurious (docs/team.md, "Team checks").
    """
    kind: str
    robot: str
    location: str
    text: str
    prefix: Lasso = field(default_factory=list)
    cycle: Lasso = field(default_factory=list)
    step: str = ""
    robots: list[str] = field(default_factory=list)
    free: list[str] = field(default_factory=list)
    certain: bool = True

    def headline(self) -> str:
        if self.kind == "deadlock":
            return f"{self.location}: deadlock: {self.robot} has no successor {self.step}"
        what = {"initial": "initially", "safety": "in a step",
                "justice": "for ever (on a fair cycle)"}[self.kind]
        can = "can be" if self.certain else "can possibly be"
        return f"{self.location}: {self.robot}'s assumption {self.text} {can} violated {what}"

    def lines(self) -> list[str]:
        out = [self.headline()]
        if self.robots:
            out.append(f"  robots: {', '.join(self.robots)}" + (
                f" (with {', '.join(self.free)} unconstrained: possibly spurious, the larger "
                "products were cut)" if self.free else ""))
        out += _run_lines("run", self.prefix)
        if self.cycle:
            out += _run_lines("loop", self.cycle)
        if self.step and self.kind != "deadlock":
            out.append(f"    then {self.step}")
        return out

    def __str__(self) -> str:
        return "\n".join(self.lines())


def _run_lines(title: str, run: Lasso) -> list[str]:
    out = [f"  {title}:"]
    shown = run if len(run) <= MAX_LINES else run[:MAX_LINES // 2] + [None] + run[-MAX_LINES // 2:]
    for item in shown:
        if item is None:
            out.append(f"    ... {len(run) - 2 * (MAX_LINES // 2)} more team states ...")
            continue
        stepper, state = item
        who = f"{stepper} steps:" if stepper else "start:"
        out.append(f"    {who:<14} " + " | ".join(_robot_text(r, s) for r, s in state.items()))
    return out


def _robot_text(robot: str, value: tuple[int, str | None, list[str]]) -> str:
    sid, region, actions = value
    where = f" {region}" if region is not None else ""
    return f"{robot} {sid}{where} {','.join(actions) or '-'}"


@dataclass
class ConeStats:
    """One explored product: its robots, team states, steps and time [s]; `free` the robots
    outside it whose outputs it left unconstrained (a sub-team's product); `method`
    ``explicit`` (`product`) or ``symbolic`` (`symbolic`, BDDs: `steps` is then the number
    of image computations)."""
    robots: list[str]
    states: int
    steps: int
    seconds: float
    truncated: bool = False
    free: list[str] = field(default_factory=list)
    method: str = "explicit"


@dataclass
class TeamReport:
    """The result of `check_team`: `ok` when no finding; `findings` in spec order;
    `products` the explored products (one per cone of influence); `checked` the number
    of assumptions about other robots that were checked; `notes` facts worth knowing (an
    automaton synthesized from another version of the spec)."""
    spec: str
    robots: list[str]
    findings: list[Finding] = field(default_factory=list)
    products: list[ConeStats] = field(default_factory=list)
    checked: int = 0
    seconds: float = 0.0
    semantics: str = "interleaved"
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.findings and not any(p.truncated for p in self.products)

    def lines(self) -> list[str]:
        states = sum(p.states for p in self.products)
        out = [f"team check: {len(self.robots)} robots ({', '.join(self.robots)}), "
               f"{self.semantics} steps, {self.checked} assumptions about other robots, "
               f"{states} team states in {len(self.products)} product(s), {self.seconds:.2f} s"]
        out += [f"team check: note: {n}" for n in self.notes]
        for f in self.findings:
            out += f.lines()
        for p in self.products:
            if p.truncated:
                out.append(f"team check: the product of {', '.join(p.robots)} was cut at "
                           f"{p.states} team states; the check is incomplete")
        sure = [f for f in self.findings if f.certain]
        n = {k: sum(f.kind == k for f in sure) for k in KINDS}
        violable = n["initial"] + n["safety"] + n["justice"]
        possible = len(self.findings) - len(sure)
        if self.ok:
            out.append("team check: OK (every assumption about other robots holds, no deadlock)")
        elif not self.findings:
            out.append("team check: INCOMPLETE (nothing found in the team states explored)")
        elif not sure:
            out.append(f"team check: INCOMPLETE ({possible} possible violation(s), seen only on "
                       "sub-teams whose larger products were cut)")
        else:
            out.append(f"team check: FAILED ({violable} violable assumption(s), "
                       f"{n['deadlock']} deadlock(s)" + (f", {possible} possible" if possible
                                                         else "") + ")")
        return out

    def __str__(self) -> str:
        return "\n".join(self.lines())
