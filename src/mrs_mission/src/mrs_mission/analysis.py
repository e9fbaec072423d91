"""What happened in a recorded mission: transitions, regions, events and reactions.

Reactions are followed along the two ways information reaches an executor:

- **Sensed**: a scenario event (an object appeared, walked into a region, disappeared:
  events no robot caused) changes a robot's sensor proposition. Each edge of a sensor on
  /R/sensors is laid to the latest scenario event, at or before it, of an object the
  sensor selects (by type and id), unless a robot's action changed such an object in
  between (a waste item R1 picked up makes Waste fall; that is not the environment).
- **Called**: an output (or the region) of robot A changes on /A/props and robot B reads
  it as the input `A.p`.

The robot *reacts* at its first transition (a new state on /R/status) at or after the edge
whose observed inputs carry the new value; the reaction latency is the simulated time from
the event (or the call) to that transition [s].
"""

from __future__ import annotations

import bisect
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from mrs_executor.automaton import Automaton
    from mrs_sim_bridge.scenario import Scenario, SensorSpec
    from mrs_synthesis.maps.regions import RegionMap

    from .records import Event, Pose, Props, Recording, Status

EPS = 1e-6


@dataclass(frozen=True)
class Transition:
    t: float
    robot: str
    from_state: int
    to_state: int
    trigger: str
    inputs: dict[str, bool]
    region: str


@dataclass(frozen=True)
class Edge:
    """A change of proposition `name` to `value` at time `t`, seen on `robot`'s topic."""
    t: float
    robot: str
    name: str
    value: bool


@dataclass(frozen=True)
class Reaction:
    robot: str
    input: str              # the input as the reacting robot names it (Waste, R3.InformR1_Thief)
    value: bool
    changed: float          # [s] when the input changed
    reacted: float | None   # [s] the reacting transition (None: no reaction recorded)
    latency: float | None   # [s] from the event or call to the reaction (None: none)
    state: int = -1


def transitions(statuses: Iterable[Status]) -> list[Transition]:
    """The transitions in a robot's status records (each once, in time order)."""
    out: list[Transition] = []
    last: tuple[int, int, str] | None = None
    for s in statuses:
        key = (s.from_state, s.to_state, s.trigger)
        if s.to_state >= 0 and key != last:
            out.append(Transition(s.t, s.robot, s.from_state, s.to_state, s.trigger,
                                  dict(s.inputs), s.region))
        last = key
    return out


def edges(records: Iterable[Props], names: Collection[str] | None = None) -> list[Edge]:
    """Value changes of each proposition over a robot's Props records (first value included)."""
    out: list[Edge] = []
    last: dict[str, bool] = {}
    for p in records:
        for name, value in p.values.items():
            if names is not None and name not in names:
                continue
            if last.get(name) is not value:
                out.append(Edge(p.t, p.robot, name, bool(value)))
                last[name] = bool(value)
    return out


def region_edges(records: Iterable[Props], regions: Iterable[str]) -> list[Edge]:
    """Edges of the location propositions (`Region`: the record's region is Region)."""
    out: list[Edge] = []
    last: str | None = None
    for p in records:
        if p.region == last or p.state < 0:
            continue
        for name in regions:
            was, now = last == name, p.region == name
            if last is None or was != now:
                out.append(Edge(p.t, p.robot, name, now))
        last = p.region
    return out


def first_reaction(trans: Sequence[Transition], t: float, name: str,
                   value: bool) -> Transition | None:
    """The first transition at or after `t` whose inputs show `name` = `value`."""
    times = [x.t for x in trans]
    for x in trans[bisect.bisect_left(times, t - EPS):]:
        if x.inputs.get(name) is value:
            return x
    return None


class Timeline:
    """Positions over time of one robot, for "where was it at t" (ground truth)."""

    def __init__(self, poses: Iterable[Pose]) -> None:
        self.poses = list(poses)
        self.times = [p.t for p in self.poses]

    def at(self, t: float) -> Pose | None:
        """The last pose at or before `t` (the first one before the recording starts)."""
        if not self.poses:
            return None
        i = bisect.bisect_right(self.times, t + EPS) - 1
        return self.poses[max(i, 0)]


def region_track(poses: Sequence[Pose], regions: RegionMap) -> list[tuple[float, float, str]]:
    """[(t_start, t_end, region or "")] of a robot's ground truth."""
    out: list[list[Any]] = []     # [t_start, t_end, region]
    names = regions.regions_at([(p.x, p.y) for p in poses]) if poses else []
    for p, name in zip(poses, names):
        name = name or ""
        if out and out[-1][2] == name:
            out[-1][1] = p.t
        else:
            out.append([p.t, p.t, name])
    return [(x[0], x[1], x[2]) for x in out]


def _selects(sensor: SensorSpec, event: Event) -> bool:
    sel = sensor.select
    if sel is None:
        return False
    if sel.types is not None and event.object_type not in sel.types:
        return False
    return sel.ids is None or event.object in sel.ids


def sensed_reactions(rec: Recording, scenario: Scenario,
                     trans_by_robot: Mapping[str, Sequence[Transition]]) -> dict[int, list[Reaction]]:
    """{index of a scenario event in rec.events: [Reaction]} (see the module docstring)."""
    out: dict[int, list[Reaction]] = {}
    for sensor in scenario.sensors:
        robot_edges = edges(rec.sensors.get(sensor.robot, []), {sensor.name})
        for edge in robot_edges[1:]:            # the first is the initial value
            k = _cause(rec.events, sensor, edge.t)
            if k is None:
                continue
            event = rec.events[k]
            x = first_reaction(trans_by_robot.get(sensor.robot, []), edge.t, sensor.name,
                               edge.value)
            out.setdefault(k, []).append(Reaction(
                sensor.robot, sensor.name, edge.value, edge.t,
                x.t if x else None, (x.t - event.t) if x else None, x.to_state if x else -1))
    return out


def _cause(events: Sequence[Event], sensor: SensorSpec, t: float) -> int | None:
    """Index of the latest scenario event selected by `sensor` at or before `t`, unless an
    effect on an object the sensor selects lies between them."""
    for k in range(bisect.bisect_right([e.t for e in events], t + EPS) - 1, -1, -1):
        e = events[k]
        if not _selects(sensor, e):
            continue
        if e.robot:             # a robot's action (or a carried object) came last
            return None
        return k
    return None


@dataclass(frozen=True)
class Call:
    caller: str
    prop: str               # as the caller names it (InformR1_mail, or a region)
    value: bool
    t: float
    reactions: tuple[Reaction, ...]   # Reaction per robot that reads it


Readers = dict[str, dict[str, list[str]]]   # caller -> {prop: [reading robot, ...]}


def calls(rec: Recording, readers: Readers,
          trans_by_robot: Mapping[str, Sequence[Transition]]) -> list[Call]:
    """Every change of a proposition other robots read, with their reactions.

    `readers`: caller -> {prop: [reading robot, ...]} (from the automata's inputs)."""
    out: list[Call] = []
    for caller, props in readers.items():
        records = rec.props.get(caller, [])
        regions = [p for p in props if not any(p in r.values for r in records[:1])]
        found = edges([r for r in records if r.state >= 0], set(props)) + \
            region_edges(records, regions)
        initial: dict[str, bool] = {}
        for edge in sorted(found, key=lambda e: e.t):
            if edge.name not in initial:          # a proposition's first value is no call
                initial[edge.name] = edge.value
                continue
            reactions: list[Reaction] = []
            for reader in props.get(edge.name, []):
                name = f"{caller}.{edge.name}"
                x = first_reaction(trans_by_robot.get(reader, []), edge.t, name, edge.value)
                reactions.append(Reaction(reader, name, edge.value, edge.t, x.t if x else None,
                                          (x.t - edge.t) if x else None,
                                          x.to_state if x else -1))
            out.append(Call(caller, edge.name, edge.value, edge.t, tuple(reactions)))
    return out


def readers_of(automata: Mapping[str, Automaton]) -> Readers:
    """caller -> {prop: [robots reading `caller.prop`]} from robot -> `Automaton`
    (`mrs_executor.automaton`)."""
    out: Readers = {}
    for robot, automaton in automata.items():
        for name in automaton.inputs:
            if "." in name:
                caller, prop = name.split(".", 1)
                out.setdefault(caller, {}).setdefault(prop, []).append(robot)
    return out


def distance(poses: Sequence[Pose]) -> float:
    """Path length [m] of a list of poses."""
    d = 0.0
    for a, b in zip(poses, poses[1:]):
        d += ((b.x - a.x) ** 2 + (b.y - a.y) ** 2) ** 0.5
    return d


def localization_errors(truth: Iterable[Pose], localized: Iterable[Pose]) -> list[float]:
    """[m] distance of each localized pose to the ground truth at its time."""
    line = Timeline(truth)
    out: list[float] = []
    for p in localized:
        q = line.at(p.t)
        if q is not None:
            out.append(((p.x - q.x) ** 2 + (p.y - q.y) ** 2) ** 0.5)
    return out
