"""Running an automaton: the paper's Algorithms 1 and 2 as a pure state machine.

Zhao et al., *Controller Synthesis for ROS-based Multi-Robot Collaboration*, Section III.C:

- Algorithm 1 (discrete automaton to continuous controllers): start in an initial state
  q0, execute its actions; then repeatedly sense the inputs (own sensors, other robots),
  find the successor of the current state whose inputs equal them, execute the transition;
  when none matches, report 'Invalid Input' and stop.
- Algorithm 2 (execution of a transition q -> q'): when q' lies in another region than q,
  run the navigation controller to that region first, then the actions of q'; otherwise
  the actions at once.

This module is that loop without ROS. The binding (`ros_executor`) feeds it observations
(`observe`, and `observe_location` for the region a fast/slow robot is sensed in), steps
(`step` on an input change, `tick` at a steady rate), and the ends of navigation
(`navigation_done`) and of actions (`actions_done`); each call returns the commands to
carry out (`Navigate`, `Stop`, `Execute`). Where the paper is weak it goes further:

- the successor is found by a lookup indexed on the input valuation (O(1)); the paper's
  scan over the successors is kept as ``lookup="scan"`` for comparison;
- the initial state is chosen to match the current inputs and the robot's region;
- inputs with no value yet, or stale past `stale_timeout`, keep the robot waiting
  (stopped) with the status naming them; a navigation under way is stopped and resumed;
- on invalid input the status names the environment assumption the inputs break (its text
  and path:line:col, evaluated from the file's `assumptions`), and a policy decides what
  follows: ``halt`` (the paper: stop for good), ``wait`` (stay stopped until a successor
  matches again, then go on), ``resync`` (move to a state consistent with the current
  inputs, region and outputs).

Under fast/slow semantics (an automaton with `semantics` "fastslow", docs/language.md "Motion under
fast/slow semantics") motion is not part of a transition: a state's inputs include the
region the robot is sensed in and whether it is inside it, its outputs the region it is
commanded to (`State.goto`). Every input change is a step at once, also while the robot
drives; a transition executes the new state's actions first (so an action the state turns
off is off before the robot moves), then sends the robot to the commanded region, or lets
a navigation already heading there go on, or stops one heading elsewhere.
"""

from __future__ import annotations

import enum
import logging
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

from mrs_synthesis.files import shown

from . import assumption

if TYPE_CHECKING:
    from .assumption import Assumption
    from .automaton import Automaton, State

log = logging.getLogger(__name__)

POLICIES = ("halt", "wait", "resync")
LOOKUPS = ("indexed", "scan")


class Phase(enum.IntEnum):
    """As mrs_msgs/ExecutorStatus."""
    IDLE = 0
    NAVIGATING = 1
    ACTING = 2
    WAITING = 3
    HALTED = 4


@dataclass(frozen=True)
class Navigate:
    """Send the robot to `region` (the navigation controller of Algorithm 2)."""
    region: str


@dataclass(frozen=True)
class Stop:
    """Stop the robot: cancel a navigation under way, zero velocity."""
    reason: str


@dataclass(frozen=True)
class Execute:
    """Execute the actions of `state` (the execute controller of Algorithm 2).

    `actions`: every action's value in that state; `changed`: those that differ from the
    actions executed so far (all of them for the first state). Answer with `actions_done`.
    """
    state: int
    actions: dict[str, bool]
    changed: dict[str, bool]


Command = Navigate | Stop | Execute    # what the binding is to carry out


class Props(NamedTuple):
    """What /R/props says: the actions, the region (sensed, under fast/slow semantics),
    the state id, whether the robot is inside the region and the commanded region."""
    actions: dict[str, bool]
    region: str
    state: int
    inside: bool = True
    goto: str = ""


@dataclass(frozen=True)
class Status:
    """What the executor is doing; the fields of mrs_msgs/ExecutorStatus."""
    phase: Phase
    state: int
    goal: int
    region: str
    from_state: int
    to_state: int
    trigger: str
    inputs: tuple[tuple[str, bool], ...] = ()   # ((name, bool), ...) seen at the last step
    waiting_for: tuple[str, ...] = ()
    error: str = ""
    assumption: str = ""
    assumption_location: str = ""
    target_region: str = ""       # fast/slow: the commanded region


@dataclass
class _Violation:
    error: str
    values: dict[str, bool] | None = None
    assumption: str = ""
    location: str = ""
    broken: list[Assumption] = field(default_factory=list)


class Inputs:
    """The latest value of each input and when it arrived [s]."""

    def __init__(self, names: Iterable[str], stale_timeout: float | None = None) -> None:
        self.names = tuple(names)
        self.stale_timeout = stale_timeout    # [s]; None or 0: never stale
        self._values: dict[str, bool] = {}
        self._stamps: dict[str, float] = {}
        self.version = 0      # counts value changes

    def set(self, name: str, value: object, stamp: float) -> bool:
        """Record `name` = `value` at time `stamp` [s]; return whether the value changed."""
        changed = self._values.get(name) is not bool(value)
        self._values[name] = bool(value)
        self._stamps[name] = stamp
        self.version += changed
        return changed

    def forget(self, name: str) -> None:
        """Drop what is known of `name` (it becomes missing)."""
        self._values.pop(name, None)
        self._stamps.pop(name, None)

    def missing(self, now: float) -> list[str]:
        """Inputs with no value yet or older than the stale timeout, in input order."""
        limit = self.stale_timeout
        out: list[str] = []
        for name in self.names:
            stamp = self._stamps.get(name)
            if stamp is None or (limit and now - stamp > limit):
                out.append(name)
        return out

    def values(self) -> dict[str, bool]:
        return dict(self._values)


class Runtime:
    """Algorithm 1 and 2 over one automaton (`mrs_executor.automaton.Automaton`).

    `region`: the robot's region at start, when known (a mobile robot's initial state must
    then lie in it). `nav_retries`: failed navigations retried before halting.
    """

    def __init__(self, automaton: Automaton, policy: str = "halt", lookup: str = "indexed",
                 stale_timeout: float | None = None, region: str | None = None,
                 nav_retries: int = 1) -> None:
        if policy not in POLICIES:
            raise ValueError(f"unknown policy {policy!r}; valid: {', '.join(POLICIES)}")
        if lookup not in LOOKUPS:
            raise ValueError(f"unknown lookup {lookup!r}; valid: {', '.join(LOOKUPS)}")
        if region is not None and automaton.mobile and region not in automaton.regions:
            raise ValueError(f"start region {region!r} is not one of {', '.join(automaton.regions)}")
        self.automaton = automaton
        self.policy = policy
        self.lookup = lookup
        self.inputs = Inputs(automaton.inputs, stale_timeout)
        self.region: str | None = region if automaton.mobile else None   # where the robot is
        self.sensed: bool = automaton.sensed   # fast/slow: the region is an input (observe_location)
        self.inside = True
        self._location_stamp: float | None = None  # when the sensed region was last observed
        self._nav_goal: str | None = None    # fast/slow: the region the navigator drives to
        self._arrived: str | None = None     # fast/slow: reached by the navigator, not yet sensed
        self.nav_retries = nav_retries
        self.current: State | None = None  # State entered last (None before the initial state)
        self.pending: State | None = None  # State being entered (navigating to it or acting)
        self.phase = Phase.WAITING if automaton.inputs or self.sensed else Phase.IDLE
        self._outputs: tuple[bool, ...] | None = None  # outputs executed so far (None: nothing yet)
        self._seen: dict[str, bool] = {}
        self._waiting_for: tuple[str, ...] = tuple(automaton.inputs) + (
            ("region",) if self.sensed else ())
        self._violation: _Violation | None = None  # the last invalid input, while it is unresolved
        self._last: tuple[int, int, str] = (-1, -1, "")  # from_state, to_state, trigger
        self._pending_trigger = ""
        self._nav_failures = 0
        self._navigated = False
        self._version = 0          # inputs.version when the pending transition began
        self._interrupted = False  # a navigation stopped for missing inputs, to resume

    # -- observations -------------------------------------------------------------------

    def observe(self, name: str, value: object, stamp: float) -> bool:
        """Record input `name` at time `stamp` [s]; return whether its value changed."""
        return self.inputs.set(name, value, stamp)

    def forget(self, name: str) -> None:
        """Input `name` is no longer known (its source sent bad data)."""
        self.inputs.forget(name)

    def observe_location(self, region: str | None, inside: object, stamp: float) -> bool:
        """Record where a fast/slow robot is sensed: `region` (the region it was last
        sensed inside) and whether it is `inside` it now; return whether that changed."""
        changed = (region, bool(inside)) != (self.region, self.inside) or \
            self._location_stamp is None
        self.region, self.inside = region, bool(inside)
        self._location_stamp = stamp
        self.inputs.version += changed
        return changed

    def _missing(self, now: float) -> list[str]:
        missing = self.inputs.missing(now)
        if self.sensed:
            limit = self.inputs.stale_timeout
            stamp = self._location_stamp
            if stamp is None or (limit and now - stamp > limit) or self.region is None:
                missing.append("region")
        return missing

    # -- Algorithm 1 --------------------------------------------------------------------

    def step(self, now: float, trigger: str) -> list[Command]:
        """One iteration of Algorithm 1's loop with the inputs observed so far."""
        if self.phase in (Phase.HALTED, Phase.ACTING):
            return []    # halted for good, or a state's actions still under way
        if self.phase is Phase.NAVIGATING and not self.sensed:
            return []    # Algorithm 2: the synchronous step waits for the navigation
        missing = self._missing(now)
        if missing:
            return self._wait_for(missing)
        self._waiting_for = ()
        values = self.inputs.values()
        self._seen = values
        if self._interrupted:
            self._interrupted = False
            self.phase = Phase.NAVIGATING
            # NAVIGATING (sync) only follows a target with a region (`_transition`)
            return [Navigate(_state(self.pending).region)]  # type: ignore[arg-type]
        if self.current is None:
            return self._start(values, trigger)
        target = self._lookup(values)
        if target is None:
            return self._invalid(values, trigger)
        if self._violation is not None:
            if self.phase is Phase.WAITING:    # the `wait` policy (or `resync` found none)
                trigger = f"inputs valid again ({trigger})"
            self._violation = None
        return self._transition(target, trigger)

    def tick(self, now: float) -> list[Command]:
        """The steady-rate step; also stops a navigation whose inputs went stale."""
        self._arrived = None
        if self.phase is Phase.NAVIGATING and not self.sensed:
            missing = self.inputs.missing(now)
            if missing:
                self._interrupted = True
                return self._wait_for(missing)
            return []
        return self.step(now, "steady rate")

    def _key(self, values: Mapping[str, bool]) -> int:
        return self.automaton.input_key(values, self.region, self.inside)

    def _lookup(self, values: Mapping[str, bool]) -> State | None:
        a = self.automaton
        current = _state(self.current)
        if self.lookup == "indexed":
            return a.successor(current, self._key(values))
        found = a.scan_successor(current, tuple(values[n] for n in a.inputs))
        if found is not None and self.sensed and found.key != self._key(values):
            found = next((a.states[i] for i in current.successors
                          if a.states[i].key == self._key(values)), None)
        return found

    def _start(self, values: Mapping[str, bool], trigger: str) -> list[Command]:
        a = self.automaton
        key = self._key(values)
        found = a.initial_states(key, self.region)
        if found:
            return self._transition(found[0], f"initial state ({trigger})")
        return self._invalid(values, trigger)

    def _wait_for(self, missing: Sequence[str]) -> list[Command]:
        cmds: list[Command] = []
        if self.phase is not Phase.WAITING:
            cmds.append(Stop("waiting for inputs: " + ", ".join(missing)))
            self._nav_goal = None
        self.phase = Phase.WAITING
        self._waiting_for = tuple(missing)
        return cmds

    # -- invalid input and the policies -------------------------------------------------

    def _invalid(self, values: Mapping[str, bool], trigger: str) -> list[Command]:
        repeated = (self.phase is Phase.WAITING and self._violation is not None
                    and self._violation.values == values)
        violation = self._violation
        if not repeated or violation is None:
            violation = self._violation = self._diagnose(values)
            log.warning("%s: %s", self.automaton.robot, violation.error)
        if self.policy == "resync":
            target = self._resync_target(values)
            if target is not None:
                return self._transition(target, f"resync to state {target.id} ({trigger})")
        if repeated:
            return []     # still stopped, already reported
        self.phase = Phase.HALTED if self.policy == "halt" else Phase.WAITING
        self._nav_goal = None
        return [Stop(violation.error)]

    def _diagnose(self, values: Mapping[str, bool]) -> _Violation:
        """Which environment assumptions the observed `values` break, as a _Violation."""
        a = self.automaton
        shown = ", ".join(f"{n}={'true' if values[n] else 'false'}" for n in a.inputs)
        if self.sensed:
            shown = ", ".join(filter(None, [shown, f"region={self.region}",
                                            f"inside={'true' if self.inside else 'false'}"]))
        cur: dict[str, bool | None]
        if self.current is None:
            cur = dict(values)
            if self.region is not None:
                cur.update(self._location_values(self.region, self.inside, None))
            broken = assumption.broken(a.assumptions, "initial", cur, {})
            where = "no initial state has inputs " + (shown or "(none)")
            if self.region is not None and not self.sensed:
                where += f" and region {self.region}"
        else:
            q = self.current
            cur = dict(zip(a.inputs, q.inputs))
            cur.update(zip(a.outputs, q.outputs))
            if q.region is not None:
                cur.update(self._location_values(q.region, q.inside, q.goto))
            nxt: dict[str, bool | None] = dict(values)
            if self.sensed:
                nxt.update(self._location_values(self.region, self.inside, None))
            broken = assumption.broken(a.assumptions, "safety", cur, nxt)
            where = f"no successor of state {q.id} has inputs {shown}"
        if not broken:
            return _Violation(f"invalid input: {where}; they break no environment assumption "
                              "of the file (the automaton lacks this case)", dict(values))
        first = broken[0]
        more = f" (and {len(broken) - 1} more: " + ", ".join(b.location for b in broken[1:]) + ")" \
            if len(broken) > 1 else ""
        return _Violation(f"invalid input: {where}; they break the assumption {first.text} "
                          f"at {first.location}{more}", dict(values), first.text, first.location,
                          broken)

    def _location_values(self, region: str | None, inside: bool,
                         goto: str | None) -> dict[str, bool]:
        """The propositions of the automaton's assumptions that name the robot's location:
        ``Yard`` (synchronous), or ``Yard@loc``, ``loc@inside`` and (when `goto` is known)
        ``Yard@goto`` (fast/slow)."""
        regions = self.automaton.regions
        if not self.sensed:
            return {r: r == region for r in regions}
        out = {f"{r}@loc": r == region for r in regions}
        out["loc@inside"] = bool(inside)
        if goto is not None:
            out.update({f"{r}@goto": r == goto for r in regions})
        return out

    def _resync_target(self, values: Mapping[str, bool]) -> State | None:
        """A state with the observed inputs: same region and outputs, else same region, else any."""
        a = self.automaton
        found = a.states_with_inputs(self._key(values))
        if not found:
            return None
        region = self.region if not self.sensed else (self._nav_goal or self.region)
        outputs = self._outputs
        tests: tuple[Callable[[State], bool], ...] = (
            lambda s: s.goto == region and s.outputs == outputs,
            lambda s: s.goto == region,
            lambda s: True)
        for ok in tests:
            for state in found:
                if ok(state):
                    return state
        return None  # pragma: no cover - the last test accepts every state

    # -- Algorithm 2 --------------------------------------------------------------------

    def _transition(self, target: State, trigger: str) -> list[Command]:
        self.pending = target
        self._pending_trigger = trigger
        self._version = self.inputs.version
        if self.sensed:                        # fast/slow: actions first, then motion
            self._navigated = False
            return [self._execute(target)]
        if target.region is not None and target.region != self.region:
            self.phase = Phase.NAVIGATING
            self._nav_failures = 0
            self._navigated = True
            return [Navigate(target.region)]
        self._navigated = False
        return [self._execute(target)]

    def _execute(self, target: State) -> Execute:
        self.phase = Phase.ACTING
        a = self.automaton
        actions = a.action_values(target)
        if self._outputs is None:
            changed = dict(actions)
        else:
            before = dict(zip(a.outputs, self._outputs))
            changed = {n: v for n, v in actions.items() if before[n] != v}
        return Execute(target.id, actions, changed)

    def _motion(self) -> list[Command]:
        """Fast/slow: the navigation the current state asks for (its `goto`)."""
        q = _state(self.current)
        if q.goto is None:
            return []
        if q.goto != q.region:
            if self._nav_goal != q.goto and self._arrived != q.goto:
                self._nav_goal = q.goto
                self._nav_failures = 0
                return [Navigate(q.goto)]
            return []
        if self._nav_goal is not None and self._nav_goal != q.goto:
            self._nav_goal = None
            return [Stop(f"commanded to stay in {q.region}")]
        return []   # a navigation into the region it is in finishes; else the robot stands

    def _sensed_phase(self) -> Phase:
        return Phase.NAVIGATING if self._nav_goal is not None else Phase.IDLE

    def _navigation_done_sensed(self, success: bool, message: str, now: float) -> list[Command]:
        region = self._nav_goal
        if region is None:
            return []
        if success:
            # the navigator says the robot is there; until the sensed region says so too
            # (it asks for more depth when the localization is uncertain), the goal is not
            # sent again before the next tick
            self._nav_goal = None
            self._arrived = region
            if self.phase is Phase.NAVIGATING:
                self.phase = Phase.IDLE
            return self.step(now, "navigation done")
        self._nav_failures += 1
        if self._nav_failures <= self.nav_retries:
            log.warning("%s: navigation to %s failed (%s); retrying", self.automaton.robot,
                        region, message)
            return [Navigate(region)]
        self.phase = Phase.HALTED
        self._nav_goal = None
        q = _state(self.current)
        self._violation = _Violation(f"navigation to {region} for state {q.id} failed: {message}")
        return [Stop(self._violation.error)]

    def navigation_done(self, success: bool, message: str, now: float) -> list[Command]:
        """The navigation to the pending state's region ended (`message` says why on failure)."""
        if self.sensed:
            return self._navigation_done_sensed(success, message, now)
        if self.phase is not Phase.NAVIGATING:
            return []
        target = _state(self.pending)
        if success:
            self.region = target.region
            return [self._execute(target)]
        self._nav_failures += 1
        if self._nav_failures <= self.nav_retries:
            log.warning("%s: navigation to %s failed (%s); retrying", self.automaton.robot,
                        target.region, message)
            # NAVIGATING (sync) only follows a target with a region (`_transition`)
            return [Navigate(target.region)]  # type: ignore[arg-type]
        self.phase = Phase.HALTED
        self._violation = _Violation(f"navigation to {target.region} for state {target.id} "
                                     f"failed: {message}")
        return [Stop(self._violation.error)]

    def actions_done(self, ok: bool, message: str, now: float) -> list[Command]:
        """The actions of the pending state are executed (or failed: `message` says why)."""
        if self.phase is not Phase.ACTING:
            return []
        target = _state(self.pending)
        if not ok:
            self.phase = Phase.HALTED
            self._violation = _Violation(f"actions of state {target.id} failed: {message}")
            return [Stop(self._violation.error)]
        before = self.current
        self.current = target
        self.pending = None
        self._outputs = target.outputs
        if before is None or before.id != target.id:
            self._last = (before.id if before is not None else -1, target.id, self._pending_trigger)
        self.phase = Phase.IDLE
        if self.sensed:
            cmds = self._motion()
            self.phase = self._sensed_phase()
            if self.inputs.version != self._version:
                cmds += self.step(now, "inputs changed while acting")
            return cmds
        if self._navigated:
            self._navigated = False
            return self.step(now, "navigation done")
        if self.inputs.version != self._version:
            return self.step(now, "inputs changed while acting")
        return []

    # -- what the binding publishes -----------------------------------------------------

    def props(self) -> Props:
        """`Props` for /R/props: every action false and state -1 before the initial state."""
        a = self.automaton
        q = self.current
        if q is None:
            region = self.region or ""
            return Props({n: False for n in a.actions}, region, -1, self.inside, region)
        return Props(a.action_values(q), q.region or "", q.id, q.inside, q.goto or "")

    def status(self) -> Status:
        q = self.current
        v = self._violation
        return Status(
            phase=self.phase,
            state=q.id if q is not None else -1,
            goal=q.goal if q is not None else -1,
            region=(q.region or "") if q is not None else (self.region or ""),
            from_state=self._last[0], to_state=self._last[1], trigger=self._last[2],
            inputs=tuple((n, self._seen[n]) for n in self.automaton.inputs if n in self._seen),
            waiting_for=self._waiting_for,
            error=v.error if v is not None else "",
            assumption=v.assumption if v is not None else "",
            assumption_location=v.location if v is not None else "",
            target_region=(q.goto or "") if q is not None else "")


def _state(state: State | None) -> State:
    """The current or the pending state where the phase says there is one."""
    if state is None:
        raise AssertionError("no state where the phase implies one")
    return state


def message_problem(names: Sequence[str], values: Sequence[object], robot: str,
                    owner: str | None = None) -> str | None:
    """What is wrong with a Propositions message (`names`, `values`, its `robot` field) on
    the topic of robot `owner`, or None: names and values of different lengths, a name
    twice, or another robot named (an empty `robot` field names none)."""
    if len(names) != len(values):
        return f"{len(names)} names but {len(values)} values"
    if len(set(names)) != len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        return f"{shown(twice[0], 40)} named twice"
    if owner is not None and robot and robot != owner:
        return f"robot {shown(robot, 40)} on the topic of {owner}"
    return None
