"""The continuous runtime check: each robot's formulas evaluated on ground truth at every
instant of a recorded mission, not only where its automaton changed state.

A robot's *trace* is the sequence of valuations of the propositions its formulas name,
one at each change of any of them: its sensors (/R/sensors), its actions (/R/props), the
region it is really in (/R/ground_truth, each pose: a region name is true exactly when
the robot's centre lies in that region), and what it reads of the others: their actions
and sensors as they publish them, their regions from their ground truth. Changes are
taken in the order and at the time the recorder received them (one clock for every
message; the nodes' own stamps come from /clock, which ticks every 10 ms and reaches
each node at its own moment). Changes less than `CLOCK_SLACK` apart are one *instant*:
their order is beyond what the stamps can tell. A formula is read over the trace as the
user wrote it (`spec.robots[i].guarantees`, before any rewrite or reading of the
fast/slow encoding), so what is checked is the promise of the specification on the
ground:

- ``G p`` (p without X): an *invariant*, evaluated at every instant (the valuation it
  ends in); each maximal time it is false is an interval (start, duration). An interval
  that starts when an input changes (a sensor, another robot's proposition) and ends
  within `window` by a change of the robot's own outputs is the robot's *reaction* (the
  discrete game answers in the same step; an executor takes a few milliseconds): listed,
  and kept apart from violations.
- ``G p`` with X: a *step* formula, evaluated on consecutive steps; a step is an instant
  together with the changes of the robot's outputs within `window` after it (its
  reaction). It holds on a step taken as one step of the game or as a sequence of steps
  through some order of the instant's changes, cut into steps in some way. A violation
  lasts until the next step where the formula holds again.
- ``G F p``: how many steps satisfy it; ``G(p -> F q)``: how many times p triggered it,
  how often q answered and the longest wait, how many are pending at the end.
- an initial condition: on the first valuation (when the robot's executor has entered
  its initial state). Other shapes are not checked here (the step check of `runcheck`
  still is).

`check_recording(rec, spec, regions)` -> {robot: [FormulaCheck]}; `reactions(rec, spec)`
gives, for every change of an input of a robot, how long its executor took to read it.
"""

from __future__ import annotations

import bisect
import itertools
from collections.abc import Callable, Collection, Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from mrs_synthesis.gr1 import shapes
from mrs_synthesis.logic.formula import (
    Finally,
    Formula,
    Globally,
    Implies,
    Var,
    evaluate,
    is_temporal,
    next_depth,
    walk,
)

from .analysis import EPS

if TYPE_CHECKING:
    from mrs_synthesis.maps.regions import RegionMap
    from mrs_synthesis.spec.model import MrsSpec, Robot

    from .records import Pose, Props, Recording

When = tuple[float, int]        # (time the recorder received it [s], its place in the bag)
Track = Callable[[str], "list[tuple[When, str | None]]"]   # robot -> its region changes
Valuation = dict[str, bool]

WINDOW = 0.1           # [s] an output change this soon after a change is the same step
CLOCK_SLACK = 0.02     # [s] nodes stamp with /clock, which ticks every 10 ms
INPUT, OUTPUT, REGION = "input", "output", "region"


@dataclass
class Interval:
    start: float
    end: float
    kind: str             # "violation" or "reaction"
    cause: str = ""       # what changed at `start`: input, output or region (and its name)

    @property
    def duration(self) -> float:
        return self.end - self.start


@dataclass
class FormulaCheck:
    """One formula of one robot on its continuous trace."""
    robot: str
    location: str
    text: str
    role: str                 # "guarantee" or "assumption"
    shape: str                # invariant, step, justice, response, initial, unchecked
    checked: int = 0          # instants or steps evaluated
    held: int = 0             # of them, where it held (justice: satisfying steps)
    intervals: list[Interval] = field(default_factory=list)
    triggered: int = 0        # response: times the trigger started a wait
    answered: int = 0
    pending: int = 0          # response: still waiting at the end
    longest_wait: float = 0.0

    @property
    def violations(self) -> list[Interval]:
        return [i for i in self.intervals if i.kind == "violation"]

    @property
    def violation_time(self) -> float:
        return sum(i.duration for i in self.violations)

    @property
    def verdict(self) -> str:
        if self.violations:
            return "violated"
        if self.shape == "justice" and self.checked and not self.held:
            return "never held"
        if self.shape == "unchecked" or not self.checked:
            return "not checked"
        return "held"


# -- the trace ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Point:
    t: float
    values: Valuation         # every named proposition -> bool (a shared dict per change)
    causes: tuple[tuple[str, str], ...]   # ((source, name), ...) of what changed at t


def names_of(robot: Robot) -> set[str]:
    """The proposition names a robot's formulas mention."""
    out: set[str] = set()
    for item in robot.assumptions + robot.guarantees:
        out |= {n.name for n in walk(item.formula) if isinstance(n, Var)}
    return out


def _source_edges(rec: Recording, robot: str, name: str, own_regions: Collection[str],
                  track: Track) -> tuple[str, list[tuple[When, bool]]]:
    """[(t, value)] of proposition `name` as `robot` reads it, and its source kind.

    `track(owner)` gives [(when, region or None)] of a robot's ground truth."""
    owner, dot, prop = name.partition(".")
    if not dot:
        owner, prop = robot, name
    if prop in own_regions:
        kind = REGION if owner == robot else INPUT
        return kind, _changes((t, region == prop) for t, region in track(owner))
    for table, source in ((rec.props, OUTPUT), (rec.sensors, INPUT)):
        records = [p for p in table.get(owner, []) if prop in p.values]
        if records:
            kind = source if owner == robot else INPUT
            return kind, _changes((_when(p), bool(p.values[prop])) for p in records)
    return INPUT, []


def region_tracks(rec: Recording, regions: RegionMap | None) -> Track:
    """A function owner -> [(when, region or None)] of its ground truth (computed once per
    robot, and only where its region changes)."""
    cache: dict[str, list[tuple[When, str | None]]] = {}

    def track(owner: str) -> list[tuple[When, str | None]]:
        if owner not in cache:
            out: list[tuple[When, str | None]] = []
            last: object = object()
            poses = rec.truth.get(owner, [])
            names = regions.regions_at([(p.x, p.y) for p in poses]) if regions is not None \
                and poses else [None] * len(poses)
            for p, region in zip(poses, names):
                if region != last:
                    out.append((_when(p), region))
                    last = region
            cache[owner] = out
        return cache[owner]

    return track


def _when(record: Props | Pose) -> When:
    """(time, order) of `record`: when the recorder received it and its place in the bag
    (its stamp when unknown)."""
    t = record.recv if record.recv is not None else record.t
    return (t, record.seq)


def _changes(samples: Iterable[tuple[Any, bool]]) -> list[tuple[Any, bool]]:
    out: list[tuple[Any, bool]] = []
    last: bool | None = None
    for t, v in samples:
        if v is not last:
            out.append((t, v))
            last = v
    return out


def trace(rec: Recording, robot: str, names: Collection[str], regions: RegionMap | None,
          track: Track | None = None) -> list[Point]:
    """The `Point`s of `robot` from the instant every name has a value and its executor
    has entered its initial state (`track`: `region_tracks` of the recording, if made)."""
    own = set(regions.names) if regions is not None else set()
    track = track or region_tracks(rec, regions)
    edges: list[tuple[When, str, bool, str]] = []
    for name in sorted(names):
        kind, changes = _source_edges(rec, robot, name, own, track)
        edges += [(t, name, v, kind) for t, v in changes]
    started = next((_when(p) for p in rec.props.get(robot, []) if p.state >= 0), None)
    if started is None:
        return []
    edges.sort(key=lambda e: e[0])       # by receipt; messages of one instant in bag order
    values: Valuation = {}
    points: list[Point] = []
    pending: list[tuple[str, str]] = []
    last: When | None = None
    for when, name, v, kind in edges:
        t = when[0]
        if not points and when > started and len(values) == len(names):
            points.append(Point(started[0], dict(values), tuple(pending)))    # the start
            pending = []
        values[name] = v
        pending.append((kind, name))
        if when < started or len(values) < len(names):
            continue
        if points and last == when:         # several propositions of one message
            points[-1] = Point(points[-1].t, dict(values), points[-1].causes + tuple(pending))
        else:
            points.append(Point(max(t, started[0]), dict(values), tuple(pending)))
        pending, last = [], when
    if not points and len(values) == len(names):
        points.append(Point(started[0], dict(values), tuple(pending)))
    return points


def instants(points: Iterable[Point]) -> list[Step]:
    """The points grouped into instants: changes less than `CLOCK_SLACK` apart (their order
    is beyond what the stamps can tell). Each is a `Step` from the valuation before it."""
    out: list[Step] = []
    before: Valuation | None = None
    for p in points:
        if out and p.t - out[-1].last <= CLOCK_SLACK + EPS:
            out[-1].points.append(p)
            out[-1].last = p.t
        else:
            out.append(Step(p.t, p.t, before if before is not None else p.values, [p]))
        before = p.values
    return out


class Step:
    """Changes of one instant (or a step: an instant and the robot's answer, the output
    changes within `window` after it): from `before`, through `points`, in the bag's order."""

    def __init__(self, t: float, last: float, before: Valuation, points: list[Point]) -> None:
        self.t, self.last, self.before, self.points = t, last, before, points

    @property
    def after(self) -> Valuation:
        return self.points[-1].values

    @property
    def causes(self) -> tuple[tuple[str, str], ...]:
        return tuple(c for p in self.points for c in p.causes)

    def orders(self, limit: int = 5) -> list[list[Valuation]]:
        """The sequences of valuations the instant may have passed through, one valuation
        per step of the game: its changes in the bag's order and, for a few changes, in
        every other order, each cut into consecutive steps in every way (a change and the
        answer to it may be one step); `after` is always last."""
        diffs: list[Valuation] = []
        prev = self.before
        for p in self.points:
            diffs.append({k: v for k, v in p.values.items() if prev.get(k) != v})
            prev = p.values
        if len(diffs) > limit:
            return [[p.values for p in self.points]]
        out: list[list[Valuation]] = []
        for perm in itertools.permutations(diffs):
            for cuts in itertools.product((False, True), repeat=len(perm) - 1):
                v = dict(self.before)
                seq: list[Valuation] = []
                for d, cut in zip(perm, cuts + (True,)):
                    v = dict(v)
                    v.update(d)
                    if cut:
                        seq.append(v)
                seq[-1] = self.after
                out.append(seq)
        return out


def steps(points: Iterable[Point], window: float = WINDOW) -> list[Step]:
    """The instants grouped into steps: an instant and the robot's own output changes
    within `window` after it (its answer, the same step of the discrete game)."""
    out: list[Step] = []
    for step in instants(points):
        # an instant with the robot's answer joins the step, also when an input changes in
        # it too (an answer that ends another robot's pulse): the step's check then tries
        # the orders of its changes
        if out and step.t - out[-1].t <= window + EPS and \
                any(k == OUTPUT for k, _ in step.causes):
            out[-1].points += step.points
            out[-1].last = step.last
        else:
            out.append(step)
    return out


# -- the checks -----------------------------------------------------------------------------

def classify(formula: Formula) -> tuple[str, Any]:
    """(shape, parts) of a user formula: see the module docstring."""
    f = shapes.normalize(formula)
    if not is_temporal(f):
        return ("initial", f) if next_depth(f) == 0 else ("unchecked", f)
    if isinstance(f, Globally):
        body = f.arg
        if not is_temporal(body):
            return ("invariant" if next_depth(body) == 0 else "step"), body
        if isinstance(body, Finally) and not is_temporal(body.arg):
            return "justice", body.arg
        if isinstance(body, Implies) and isinstance(body.right, Finally) and \
                not is_temporal(body.left) and not is_temporal(body.right.arg) and \
                next_depth(body.left) == next_depth(body.right.arg) == 0:
            return "response", (body.left, body.right.arg)
    return "unchecked", f


def check_formula(fc: FormulaCheck, shape: str, parts: Any, points: Sequence[Point], end: float,
                  window: float = WINDOW) -> FormulaCheck:
    """Fill the `FormulaCheck` `fc` from the trace `points` (up to time `end`)."""
    if not points:
        return fc
    if shape == "initial":
        fc.checked = 1
        fc.held = int(evaluate(parts, points[0].values))
        if not fc.held:
            fc.intervals.append(Interval(points[0].t, points[0].t, "violation", "start"))
    elif shape == "invariant":
        _invariant(fc, parts, instants(points), end, window)
    elif shape == "step":
        _steps(fc, parts, steps(points, window), end)
    elif shape == "justice":
        nxt = next_depth(parts) > 0
        for step in steps(points, window):
            fc.checked += 1
            fc.held += evaluate(parts, step.before, step.after) if nxt else \
                evaluate(parts, step.after)
    elif shape == "response":
        _response(fc, parts, points)
    return fc


def _invariant(fc: FormulaCheck, body: Formula, run: Sequence[Step], end: float,
               window: float) -> None:
    """At every instant (the valuation it ends in: what lasts)."""
    start = None
    for k, step in enumerate(run):
        fc.checked += 1
        ok = evaluate(body, step.after)
        fc.held += ok
        if not ok and start is None:
            start = k
        elif ok and start is not None:
            fc.intervals.append(_interval(run[start], step, window))
            start = None
    if start is not None:
        fc.intervals.append(Interval(run[start].t, end, "violation", _cause(run[start])))


def _interval(first: Step, until: Step, window: float) -> Interval:
    # A reaction: it starts at an input change and the robot's own output change ends it
    # within the window. Inputs may change in that same instant too: the answer's effect
    # (a Pick that takes the waste: the sensor falls 10 ms after) lands with it.
    reaction = (any(k == INPUT for k, _ in first.causes)
                and any(k == OUTPUT for k, _ in until.causes)
                and until.t - first.t <= window + EPS)
    return Interval(first.t, until.t, "reaction" if reaction else "violation", _cause(first))


def _cause(step: Step) -> str:
    return ", ".join(dict.fromkeys(f"{k} {n}" for k, n in step.causes))


def _step_holds(body: Formula, step: Step) -> bool:
    """Whether the step satisfies `body`: as one step of the game, or as a sequence of
    steps through some order of its changes (`Step.orders`)."""
    if evaluate(body, step.before, step.after):
        return True
    for seq in step.orders():
        prev, ok = step.before, True
        for v in seq:
            if not evaluate(body, prev, v):
                ok = False
                break
            prev = v
        if ok:
            return True
    return False


def _steps(fc: FormulaCheck, body: Formula, run: Sequence[Step], end: float) -> None:
    open_at: tuple[float, str] | None = None
    for step in run[1:]:
        fc.checked += 1
        ok = _step_holds(body, step)
        fc.held += ok
        if not ok and open_at is None:
            open_at = (step.t, _cause(step))
        elif ok and open_at is not None:
            fc.intervals.append(Interval(open_at[0], step.t, "violation", open_at[1]))
            open_at = None
    if open_at is not None:
        fc.intervals.append(Interval(open_at[0], end, "violation", open_at[1]))


def _response(fc: FormulaCheck, parts: tuple[Formula, Formula], points: Iterable[Point]) -> None:
    trigger, goal = parts
    waiting = None
    for p in points:
        fc.checked += 1
        if waiting is None and evaluate(trigger, p.values):
            waiting = p.t
            fc.triggered += 1
        if waiting is not None and evaluate(goal, p.values):
            fc.answered += 1
            fc.longest_wait = max(fc.longest_wait, p.t - waiting)
            waiting = None
    fc.pending = int(waiting is not None)
    fc.held = fc.answered


def check_robot(rec: Recording, robot: Robot, regions: RegionMap | None, window: float = WINDOW,
                track: Track | None = None) -> list[FormulaCheck]:
    """[FormulaCheck] of every assumption and guarantee of `robot` (a spec `Robot`)."""
    names = names_of(robot)
    points = trace(rec, robot.name, names, regions, track)
    end = rec.end_time
    out: list[FormulaCheck] = []
    for role, items in (("guarantee", robot.guarantees), ("assumption", robot.assumptions)):
        for item in items:
            for part in shapes.split(item.formula):
                shape, parts = classify(part)
                text = item.text if part is item.formula else str(part)
                fc = FormulaCheck(robot.name, str(part.span or item.span), text, role, shape)
                out.append(check_formula(fc, shape, parts, points, end, window))
    return out


def check_recording(rec: Recording, spec: MrsSpec, regions: RegionMap | None,
                    window: float = WINDOW) -> dict[str, list[FormulaCheck]]:
    """{robot name: [FormulaCheck]} for every robot of `spec` (an `MrsSpec`)."""
    track = region_tracks(rec, regions)
    return {r.name: check_robot(rec, r, regions, window, track) for r in spec.robots}


# -- reactions ------------------------------------------------------------------------------

@dataclass(frozen=True)
class InputReaction:
    robot: str
    input: str
    value: bool
    t: float                  # [s] when the input changed
    latency: float | None     # [s] until a step of the executor read it (None: never)
    moving: bool              # whether the robot was navigating when it changed


def reactions(rec: Recording, spec: MrsSpec) -> list[InputReaction]:
    """[InputReaction] for each change of a sensor or another robot's action that a robot
    reads, after its executor started: the time until its status shows the new value
    among the inputs of a step."""
    out: list[InputReaction] = []
    regions = set(spec.regions.names) if spec.regions is not None else set()
    for robot in spec.robots:
        statuses = [s for s in rec.status.get(robot.name, []) if s.state >= 0]
        if not statuses:
            continue
        times = [s.t for s in statuses]
        started = statuses[0].t
        for name in _input_names(robot, regions):
            owner, dot, prop = name.partition(".")
            if not dot:
                owner, prop = robot.name, name
            table = rec.props if dot else rec.sensors
            records = [p for p in table.get(owner, []) if prop in p.values]
            for t, v in _changes((p.t, bool(p.values[prop])) for p in records)[1:]:
                if t < started:
                    continue
                k = bisect.bisect_left(times, t - CLOCK_SLACK)
                seen = next((s for s in statuses[k:] if s.inputs.get(name) is v), None)
                before = statuses[max(bisect.bisect_left(times, t - EPS) - 1, 0)]
                out.append(InputReaction(robot.name, name, v, t,
                                         None if seen is None else max(seen.t - t, 0.0),
                                         before.phase_name == "NAVIGATING"))
    return sorted(out, key=lambda r: r.t)


def _input_names(robot: Robot, regions: Collection[str]) -> list[str]:
    """A robot's sensors and the other robots' actions and sensors it reads."""
    out = list(robot.sensors)
    out += [q for q in robot.remote_inputs if q not in out and q.split(".", 1)[1] not in regions]
    return out
