"""The scenario's objects at run time: appearing, following paths, being carried, going.

An object is `hidden` until its `appear_at` time, then `present` at its position (for an
object that appears `near` a robot: `distance` from where that robot is then, in the first
free direction of east, north, west, south and the diagonals), and
`gone` after its `disappear_at` time or when an action removes it. A present object is
either lying somewhere (following its path, if it has one, at its speed; with `loop` it
goes round the path for ever) or held by a robot, and then it moves with that robot and
stops following its path. Every change is an `Event` (the `/sim/events` messages):
`appeared`, `moved` (into another region, or at the end of its path), `disappeared`, and
the kinds named by the action effects (`rules.py`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .scenario import ObjectSpec

HIDDEN, PRESENT, GONE = "hidden", "present", "gone"


@dataclass
class Event:
    time: float          # [s] simulated time
    kind: str
    object: str
    object_type: str
    robot: str           # the robot whose action caused it ("" for the scenario's own)
    region: str          # where it happened ("" when in no region)
    x: float
    y: float
    detail: str = ""


class SimObject:
    """The run-time state of one scenario object."""

    def __init__(self, spec: ObjectSpec) -> None:
        self.spec = spec
        self.id = spec.id
        self.type = spec.type
        self.tag = spec.tag
        self.state = HIDDEN
        self.x, self.y = spec.position
        self.holder = ""
        self.region = ""
        self._waypoints: list[tuple[float, float]] = [spec.position, *spec.path]
        self._next = 1                   # index of the waypoint it walks to
        self.path_done = len(spec.path) == 0

    @property
    def present(self) -> bool:
        return self.state == PRESENT

    def advance(self, dt: float) -> bool:
        """Walk along the path for dt [s]; True when the end of the path was reached now."""
        if self.path_done or self.holder:
            return False
        step = self.spec.speed * dt
        while step > 0:
            tx, ty = self._waypoints[self._next]
            d = math.hypot(tx - self.x, ty - self.y)
            if d > step:
                self.x += (tx - self.x) * step / d
                self.y += (ty - self.y) * step / d
                return False
            self.x, self.y = tx, ty
            step -= d
            self._next += 1
            if self._next == len(self._waypoints):
                if not self.spec.loop:
                    self.path_done = True
                    return True
                self._next = 0
        return False


class ObjectSet:
    """All objects of a scenario; `update` moves time on and returns the events."""

    def __init__(self, specs: Iterable[ObjectSpec], region_of: Callable[[float, float], str],
                 is_clear: Callable[[float, float], bool] | None = None) -> None:
        """`region_of(x, y)` gives the name of the region at a point, or ""; `is_clear(x,
        y)` whether an object may appear there (default: anywhere)."""
        self.objects = [SimObject(s) for s in specs]
        self.by_id = {o.id: o for o in self.objects}
        self.region_of = region_of
        self.is_clear = is_clear or (lambda x, y: True)

    def place_near(self, obj: SimObject, robot_xy: Mapping[str, tuple[float, float]]) -> None:
        """Put `obj` at its `distance` from its `near` robot, in the first clear direction."""
        if obj.spec.near is None:
            raise AssertionError(f"object {obj.id} does not appear near a robot")
        rx, ry = robot_xy[obj.spec.near]
        d = obj.spec.distance
        for k in (0, 2, 4, 6, 1, 3, 5, 7):
            a = k * math.pi / 4
            x, y = rx + d * math.cos(a), ry + d * math.sin(a)
            if self.is_clear(x, y):
                break
        else:
            x, y = rx, ry
        obj.x, obj.y = x, y
        obj._waypoints[0] = (x, y)

    def event(self, t: float, kind: str, obj: SimObject, robot: str = "",
              detail: str = "") -> Event:
        return Event(t, kind, obj.id, obj.type, robot, obj.region, obj.x, obj.y, detail)

    def update(self, t: float, dt: float,
               robot_xy: Mapping[str, tuple[float, float]]) -> list[Event]:
        """Advance to time t [s] (dt since the last update); `robot_xy` maps robot names to
        their (x, y). Returns the list of events, in object order."""
        events: list[Event] = []
        for obj in self.objects:
            if obj.state == HIDDEN and t >= obj.spec.appear_at:
                obj.state = PRESENT
                if obj.spec.near:
                    self.place_near(obj, robot_xy)
                obj.region = self.region_of(obj.x, obj.y)
                where = (f" in {obj.spec.region}" if obj.spec.region else
                         f" near {obj.spec.near}" if obj.spec.near else "")
                events.append(self.event(t, "appeared", obj, detail=f"appeared{where}"))
                continue
            if obj.state != PRESENT:
                continue
            if obj.spec.disappear_at is not None and t >= obj.spec.disappear_at:
                obj.state = GONE
                held = f" while held by {obj.holder}" if obj.holder else ""
                events.append(self.event(t, "disappeared", obj, obj.holder,
                                         f"scenario time {obj.spec.disappear_at:g} s{held}"))
                obj.holder = ""
                continue
            before = (obj.x, obj.y)
            if obj.holder:
                obj.x, obj.y = robot_xy[obj.holder]
                ended = False
            else:
                ended = obj.advance(dt)
            if before == (obj.x, obj.y):
                continue
            region = self.region_of(obj.x, obj.y)
            if region != obj.region or ended:
                obj.region = region
                detail = "end of its path" if ended else f"now in {region or 'no region'}"
                events.append(self.event(t, "moved", obj, obj.holder, detail))
        return events

    def present(self) -> list[SimObject]:
        return [o for o in self.objects if o.state == PRESENT]
