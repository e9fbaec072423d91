"""What a mission records, as plain values: the ROS-free form of the bag's messages.

The thin ROS parts (`ros_mission`, `ros_report`) convert each message into one of these,
stamped with simulated time [s]; the monitor, the report and the runtime check read only
these, so unit tests build them by hand.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from dataclasses import dataclass, field
from typing import Any, TypeVar, cast

H = TypeVar("H", bound=Hashable)

PHASES = ("IDLE", "NAVIGATING", "ACTING", "WAITING", "HALTED")   # mrs_msgs/ExecutorStatus
HALTED = 4


@dataclass(frozen=True)
class Props:
    """/R/props (the executor's outputs) or /R/sensors (the robot's sensors)."""
    t: float
    robot: str
    values: dict[str, bool]      # name -> bool
    region: str = ""
    state: int = -1
    recv: float | None = None    # [s] when the recorder received it (None: unknown)
    seq: int = -1                # its place among the bag's messages (-1: unknown)


@dataclass(frozen=True)
class Status:
    """/R/status."""
    t: float
    robot: str
    phase: int
    state: int
    goal: int = -1
    region: str = ""
    from_state: int = -1
    to_state: int = -1
    trigger: str = ""
    inputs: dict[str, bool] = field(default_factory=dict)
    waiting_for: tuple[str, ...] = ()
    error: str = ""
    assumption: str = ""
    assumption_location: str = ""

    @property
    def phase_name(self) -> str:
        return PHASES[self.phase] if 0 <= self.phase < len(PHASES) else str(self.phase)

    @property
    def halted(self) -> bool:
        return self.phase == HALTED


@dataclass(frozen=True)
class Event:
    """/sim/events."""
    t: float
    kind: str
    object: str
    object_type: str
    robot: str = ""
    region: str = ""
    x: float = 0.0
    y: float = 0.0
    detail: str = ""


@dataclass(frozen=True)
class Pose:
    """A planar pose: /R/ground_truth, /R/amcl_pose."""
    t: float
    robot: str
    x: float
    y: float
    yaw: float = 0.0
    recv: float | None = None    # [s] when the recorder received it (None: unknown)
    seq: int = -1                # its place among the bag's messages (-1: unknown)


@dataclass(frozen=True)
class NavGoal:
    """/R/navigate/goal (a region) or /R/navigate/result (`outcome` set)."""
    t: float
    robot: str
    region: str = ""
    outcome: str = ""            # "" for a goal; SUCCEEDED, BLOCKED, ... for a result
    message: str = ""


@dataclass
class Recording:
    """Everything of one mission, per kind and robot, in time order."""
    info: dict[str, Any] = field(default_factory=dict)         # the bag's mission info (JSON)
    props: dict[str, list[Props]] = field(default_factory=dict)
    sensors: dict[str, list[Props]] = field(default_factory=dict)
    status: dict[str, list[Status]] = field(default_factory=dict)
    truth: dict[str, list[Pose]] = field(default_factory=dict)
    localized: dict[str, list[Pose]] = field(default_factory=dict)
    navigation: dict[str, list[NavGoal]] = field(default_factory=dict)
    events: list[Event] = field(default_factory=list)
    topics: dict[str, int] = field(default_factory=dict)       # topic -> message count
    end_time: float = 0.0                            # [s] the last simulated time seen

    def add(self, kind: str, record: Record) -> None:
        """Append `record` to the list of `kind` ("events" or a per-robot kind)."""
        if kind == "events":
            self.events.append(cast(Event, record))    # the "events" kind holds Events
        else:
            getattr(self, kind).setdefault(record.robot, []).append(record)
        self.end_time = max(self.end_time, record.t)

    def robots(self) -> list[str]:
        names = list(self.info.get("robots", []))
        for table in (self.props, self.status, self.truth):
            names += [r for r in table if r not in names]
        return names

    def sort(self) -> None:
        """Put every list in time order (a bag is ordered by receipt, stamps may differ);
        an event recorded twice (the same time, kind, object, robot, region and place) is
        kept once."""
        self.events = unique_in_order(sorted(self.events, key=lambda r: r.t))
        tables: tuple[dict[str, list[Any]], ...] = (
            self.props, self.sensors, self.status, self.truth, self.localized, self.navigation)
        for table in tables:
            for records in table.values():
                records.sort(key=lambda r: r.t)


Record = Props | Status | Event | Pose | NavGoal     # one record of a Recording


def unique_in_order(records: Iterable[H]) -> list[H]:
    """`records` (hashable, in time order) without the repeats of a record already kept."""
    seen: set[H] = set()
    out: list[H] = []
    for r in records:
        if r not in seen:
            seen.add(r)
            out.append(r)
    return out
