"""What a mission records, as plain values: the ROS-free form of the bag's messages.

The thin ROS parts (`ros_mission`, `ros_report`) convert each message into one of these,
stamped with simulated time [s]; the monitor, the report and the runtime check read only
these, so unit tests build them by hand.
"""

from dataclasses import dataclass, field

PHASES = ("IDLE", "NAVIGATING", "ACTING", "WAITING", "HALTED")   # mrs_msgs/ExecutorStatus
HALTED = 4


@dataclass(frozen=True)
class Props:
    """/R/props (the executor's outputs) or /R/sensors (the robot's sensors)."""
    t: float
    robot: str
    values: dict                 # name -> bool
    region: str = ""
    state: int = -1
    recv: float = None           # [s] when the recorder received it (None: unknown)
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
    inputs: dict = field(default_factory=dict)
    waiting_for: tuple = ()
    error: str = ""
    assumption: str = ""
    assumption_location: str = ""

    @property
    def phase_name(self):
        return PHASES[self.phase] if 0 <= self.phase < len(PHASES) else str(self.phase)

    @property
    def halted(self):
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
    recv: float = None           # [s] when the recorder received it (None: unknown)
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
    info: dict = field(default_factory=dict)
    props: dict = field(default_factory=dict)        # robot -> [Props]
    sensors: dict = field(default_factory=dict)      # robot -> [Props]
    status: dict = field(default_factory=dict)       # robot -> [Status]
    truth: dict = field(default_factory=dict)        # robot -> [Pose]
    localized: dict = field(default_factory=dict)    # robot -> [Pose]
    navigation: dict = field(default_factory=dict)   # robot -> [NavGoal]
    events: list = field(default_factory=list)       # [Event]
    topics: dict = field(default_factory=dict)       # topic -> message count
    end_time: float = 0.0                            # [s] the last simulated time seen

    def add(self, kind, record):
        """Append `record` to the list of `kind` ("events" or a per-robot kind)."""
        if kind == "events":
            self.events.append(record)
        else:
            getattr(self, kind).setdefault(record.robot, []).append(record)
        self.end_time = max(self.end_time, record.t)

    def robots(self):
        names = list(self.info.get("robots", []))
        for table in (self.props, self.status, self.truth):
            names += [r for r in table if r not in names]
        return names

    def sort(self):
        """Put every list in time order (a bag is ordered by receipt, stamps may differ);
        an event recorded twice (the same time, kind, object, robot, region and place) is
        kept once."""
        self.events = unique_in_order(sorted(self.events, key=lambda r: r.t))
        for table in (self.props, self.sensors, self.status, self.truth, self.localized,
                      self.navigation):
            for records in table.values():
                records.sort(key=lambda r: r.t)


def unique_in_order(records):
    """`records` (hashable, in time order) without the repeats of a record already kept."""
    seen, out = set(), []
    for r in records:
        if r not in seen:
            seen.add(r)
            out.append(r)
    return out
