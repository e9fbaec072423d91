"""The markers of a mission for rviz, without ROS: `Marker` mirrors
visualization_msgs/Marker (the node `mission_viz` converts it), and `MissionScene` keeps
what the markers show:

- the regions of the map (namespace `regions`): each polygon as a closed line strip, a
  translucent fill (a triangle list, by ear clipping) and its name as text;
- each robot's executor (`robots`): a text above the robot, in its frame `R/base_link`,
  with the automaton state, the phase and where it is going, the actions on, what it
  waits for and its error (from `/R/status` and `/R/props`);
- the scenario's events (`events`): per object, a sphere where its latest event happened
  and a line of text saying what it was, for `event_lifetime` seconds, then deleted.

Messages are checked before they change anything (`props_problem`, `status_problem`,
`event_problem`): a bad one is reported by the caller and ignored.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from . import colors

Point2 = tuple[float, float]
Point3 = tuple[float, float, float]
Triangle = tuple[int, int, int]

LINE_STRIP, SPHERE, TEXT, TRIANGLE_LIST = "line_strip", "sphere", "text", "triangle_list"
ADD, DELETE = "add", "delete"
PHASES = ("IDLE", "NAVIGATING", "ACTING", "WAITING", "HALTED")   # mrs_msgs/ExecutorStatus
MAP_FRAME = "map"
LINE_WIDTH = 0.06        # [m] region outlines
REGION_TEXT = 0.45       # [m] height of region names
ROBOT_TEXT = 0.3         # [m] height of a robot's state text
ROBOT_TEXT_Z = 0.9       # [m] above base_link
EVENT_TEXT = 0.3         # [m]
EVENT_SPHERE = 0.3       # [m] diameter
MAX_TEXT = 60            # characters of an error shown


@dataclass(frozen=True)
class Marker:
    """One marker (visualization_msgs/Marker): `kind` one of LINE_STRIP, SPHERE, TEXT,
    TRIANGLE_LIST; `action` ADD or DELETE; `position` and `points` in `frame` [m];
    `scale` as the message's (line width; text height in z; sphere diameters);
    `color` (r, g, b, a) in 0..1."""
    ns: str
    id: int
    kind: str
    frame: str = MAP_FRAME
    position: Point3 = (0.0, 0.0, 0.0)
    scale: Point3 = (1.0, 1.0, 1.0)
    color: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    points: tuple[Point3, ...] = ()
    text: str = ""
    action: str = ADD


# -- regions --------------------------------------------------------------------------------

def triangulate(polygon: Iterable[Sequence[float]]) -> list[Triangle]:
    """Triangles (index triples into `polygon`) covering a simple polygon, by ear
    clipping (either orientation). Raises ValueError for fewer than 3 vertices or when no
    ear is found (a self-intersecting polygon)."""
    pts = [(float(x), float(y)) for x, y in polygon]
    if len(pts) < 3:
        raise ValueError(f"a polygon needs 3 vertices, got {len(pts)}")
    area = _signed_area(pts)
    if area == 0:
        raise ValueError("the polygon has no area")
    sign = 1.0 if area > 0 else -1.0
    # vertices on a straight edge add no triangle
    idx = [i for i in range(len(pts)) if _cross(pts[i - 1], pts[i], pts[(i + 1) % len(pts)]) != 0]
    if len(idx) < 3:
        raise ValueError("the polygon has no area")
    out: list[Triangle] = []
    while len(idx) > 3:
        for k in range(len(idx)):
            a, b, c = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            if sign * _cross(pts[a], pts[b], pts[c]) <= 0:
                continue                           # reflex or flat: not an ear
            if any(_in_triangle(pts[j], pts[a], pts[b], pts[c])
                   for j in idx if j not in (a, b, c)):
                continue
            out.append((a, b, c))
            del idx[k]
            break
        else:
            raise ValueError("no ear found: the polygon is not simple")
    out.append((idx[0], idx[1], idx[2]))
    covered = sum(abs(_signed_area([pts[i] for i in t])) for t in out)
    if abs(covered - abs(area)) > 1e-9 * max(1.0, abs(area)):
        raise ValueError("the triangles do not cover the polygon: it is not simple")
    return out


def _signed_area(pts: list[Point2]) -> float:
    return sum(x1 * y2 - x2 * y1 for (x1, y1), (x2, y2) in zip(pts, pts[1:] + pts[:1])) / 2


def _cross(a: Point2, b: Point2, c: Point2) -> float:
    return (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])


def _in_triangle(p: Point2, a: Point2, b: Point2, c: Point2) -> bool:
    d1, d2, d3 = _cross(a, b, p), _cross(b, c, p), _cross(c, a, p)
    neg = d1 < 0 or d2 < 0 or d3 < 0
    pos = d1 > 0 or d2 > 0 or d3 > 0
    return not (neg and pos)


def label_point(polygon: list[Point2], triangles: Sequence[Triangle]) -> Point2:
    """Where a region's name goes: the polygon's centroid when it lies inside, else the
    centroid of its largest triangle."""
    area = _signed_area(polygon)
    cx = sum((x1 + x2) * (x1 * y2 - x2 * y1) for (x1, y1), (x2, y2)
             in zip(polygon, polygon[1:] + polygon[:1])) / (6 * area)
    cy = sum((y1 + y2) * (x1 * y2 - x2 * y1) for (x1, y1), (x2, y2)
             in zip(polygon, polygon[1:] + polygon[:1])) / (6 * area)
    if any(_in_triangle((cx, cy), *(polygon[i] for i in t)) for t in triangles):
        return cx, cy
    best = max(triangles, key=lambda t: abs(_signed_area([polygon[i] for i in t])))
    return (sum(polygon[i][0] for i in best) / 3, sum(polygon[i][1] for i in best) / 3)


def region_markers(regions: Iterable[tuple[str, Iterable[Sequence[float]]]]) -> list[Marker]:
    """Markers of `regions` ((name, polygon) pairs, in the regions file's order): per
    region `i` an outline (id 3i), a fill (3i+1) and its name (3i+2)."""
    out: list[Marker] = []
    for i, (name, polygon) in enumerate(regions):
        poly = [(float(x), float(y)) for x, y in polygon]
        tris = triangulate(poly)
        r, g, b = colors.region_rgb(i)
        outline = tuple((x, y, 0.02) for x, y in poly + poly[:1])
        out.append(Marker("regions", 3 * i, LINE_STRIP, scale=(LINE_WIDTH, 0.0, 0.0),
                          color=(r, g, b, 1.0), points=outline))
        fill = tuple((poly[k][0], poly[k][1], 0.01) for t in tris for k in t)
        out.append(Marker("regions", 3 * i + 1, TRIANGLE_LIST, scale=(1.0, 1.0, 1.0),
                          color=(r, g, b, colors.REGION_FILL_ALPHA), points=fill))
        x, y = label_point(poly, tris)
        out.append(Marker("regions", 3 * i + 2, TEXT, position=(x, y, 0.3),
                          scale=(0.0, 0.0, REGION_TEXT), color=(1.0, 1.0, 1.0, 1.0), text=name))
    return out


# -- robots ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class RobotStatus:
    """What the text of a robot shows from its `/R/status` (mrs_msgs/ExecutorStatus)."""
    phase: int
    state: int
    region: str = ""
    target_region: str = ""
    waiting_for: tuple[str, ...] = ()
    error: str = ""


def phase_name(phase: int) -> str:
    return PHASES[phase] if 0 <= phase < len(PHASES) else f"phase {phase}"


def robot_text(robot: str, status: RobotStatus | None, actions: Sequence[str] | None) -> str:
    """The lines shown above `robot`: `status` a RobotStatus or None (nothing heard yet),
    `actions` the names of its actions that are on (None: no `/R/props` yet)."""
    if status is None:
        head = f"{robot}: no status yet"
    else:
        state = "-" if status.state < 0 else str(status.state)
        head = f"{robot}: state {state}, {phase_name(status.phase)}"
        if status.region:
            head += f" in {status.region}"
        if status.target_region and status.target_region != status.region:
            head += f" -> {status.target_region}"
    lines = [head]
    if actions is not None:
        lines.append("on: " + (", ".join(actions) if actions else "-"))
    if status is not None and status.waiting_for:
        lines.append("waits for: " + ", ".join(status.waiting_for))
    if status is not None and status.error:
        error = status.error if len(status.error) <= MAX_TEXT else status.error[:MAX_TEXT] + "..."
        lines.append("error: " + error)
    return "\n".join(lines)


def props_problem(robot: str, msg_robot: str, names: Sequence[str], values: Sequence[object]) -> str:
    """Why a `/R/props` message is bad ("" when it is good)."""
    if msg_robot != robot:
        return f"robot {msg_robot!r} on the topic of {robot}"
    if len(names) != len(values):
        return f"{len(names)} names but {len(values)} values"
    return ""


def status_problem(robot: str, msg_robot: str) -> str:
    """Why a `/R/status` message is bad ("" when it is good)."""
    if msg_robot != robot:
        return f"robot {msg_robot!r} on the topic of {robot}"
    return ""


# -- events ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Event:
    """A scenario event (mrs_msgs/SimEvent) as the markers show it."""
    time: float              # [s] simulated
    kind: str
    object: str
    object_type: str
    robot: str
    region: str
    position: Point2         # (x, y) [m] map frame


def event_problem(position: Iterable[float]) -> str:
    """Why an event's position is bad ("" when it is good)."""
    if not all(math.isfinite(v) for v in position):
        return f"position {tuple(position)} is not finite"
    return ""


def event_text(event: Event) -> str:
    what = f"{event.object} ({event.object_type}) {event.kind}"
    if event.robot:
        what += f" by {event.robot}"
    if event.region:
        what += f" in {event.region}"
    return what


# -- the scene ------------------------------------------------------------------------------

class MissionScene:
    """The markers of one mission: `regions` ((name, polygon) pairs), `robots` (names, in
    the mission's order). Feed it with `set_status`, `set_props`, `add_event`; `markers(now)`
    gives every marker to publish (the regions, each robot's text, each object's latest
    event while it is younger than `event_lifetime` [s], and a DELETE for each one that
    expired since the last call)."""

    def __init__(self, regions: Iterable[tuple[str, Iterable[Sequence[float]]]],
                 robots: Iterable[str], event_lifetime: float = 20.0,
                 base_frame: str = "{robot}/base_link") -> None:
        self.regions = region_markers(regions)
        self.robots = list(robots)
        self.event_lifetime = float(event_lifetime)
        self.base_frame = base_frame
        self.status: dict[str, RobotStatus | None] = {r: None for r in self.robots}
        self.actions: dict[str, tuple[str, ...] | None] = {r: None for r in self.robots}
        self.object_ids: dict[str, int] = {}   # object -> its marker id (in the order first seen)
        self.latest: dict[str, Event] = {}     # object -> its latest Event, while shown
        self.expired: list[int] = []           # marker ids to delete at the next markers()

    def set_status(self, robot: str, status: RobotStatus) -> None:
        self.status[robot] = status

    def set_props(self, robot: str, names: Iterable[str], values: Iterable[object]) -> None:
        self.actions[robot] = tuple(n for n, v in zip(names, values) if v)

    def add_event(self, event: Event) -> None:
        self.object_ids.setdefault(event.object, len(self.object_ids))
        self.latest[event.object] = event

    def robot_markers(self) -> list[Marker]:
        out: list[Marker] = []
        for i, robot in enumerate(self.robots):
            text = robot_text(robot, self.status[robot], self.actions[robot])
            col = colors.robot_text_rgb(i) + (1.0,)
            out.append(Marker("robots", i, TEXT, frame=self.base_frame.format(robot=robot),
                              position=(0.0, 0.0, ROBOT_TEXT_Z), scale=(0.0, 0.0, ROBOT_TEXT),
                              color=col, text=text))
        return out

    def event_markers(self, now: float) -> list[Marker]:
        out: list[Marker] = []
        r, g, b = colors.event_rgb()
        for obj, ev in list(self.latest.items()):
            eid = self.object_ids[obj]
            if now - ev.time > self.event_lifetime:
                del self.latest[obj]
                self.expired.append(eid)
                continue
            x, y = ev.position
            out.append(Marker("events", 2 * eid, SPHERE, position=(x, y, 0.15),
                              scale=(EVENT_SPHERE,) * 3, color=(r, g, b, 0.9)))
            out.append(Marker("events", 2 * eid + 1, TEXT, position=(x, y, 0.6),
                              scale=(0.0, 0.0, EVENT_TEXT), color=colors.event_text_rgb() + (1.0,),
                              text=event_text(ev)))
        for eid in self.expired:
            out += [Marker("events", 2 * eid, SPHERE, action=DELETE),
                    Marker("events", 2 * eid + 1, TEXT, action=DELETE)]
        self.expired = []
        return out

    def markers(self, now: float) -> list[Marker]:
        """Every marker to publish at simulated time `now` [s]."""
        return self.regions + self.robot_markers() + self.event_markers(now)
