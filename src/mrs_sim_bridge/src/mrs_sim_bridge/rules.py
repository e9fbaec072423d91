"""The scenario's rules: sensors (world state -> a robot's sensor propositions) and action
effects (a robot's actions on /R/props -> changes of the world).

A sensor is true while its robot is in its `robot_in` region (when given) and some present
object matches its `object` selector (when given). A selector matches an object that meets
every condition it lists: `type`, `id`, `tag`, `within` metres of the robot, lying in
`region`, and `held` (false: lying free; true: held by any robot; self: by this robot;
other: by another robot).

An effect belongs to one action of one robot. With `fires: while` (the default) it is
tried at every scenario tick while the action is true (and once for an action that was
true only between two ticks); with `fires: rising` once when the action turns true. When
tried, and the robot is in its `robot_in` region (if given), it applies its operation to
the matching object nearest the robot (to every match with `all: true`):

    pick    the robot holds the object; it moves with the robot
    drop    the robot puts a held object down where it is (only objects it holds)
    remove  the object is gone (disposed of, caught, ...)
    place   the object is put at `to` (a point, or a point of a region), free
    tag     nothing moves

and then sets the object's tag to `set_tag` when given. Each application is an `Event` of
kind `event` (default: picked, dropped, removed, placed, tagged).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

from .objects import GONE, Event

if TYPE_CHECKING:
    from .geometry import RegionIndex
    from .objects import ObjectSet, SimObject
    from .scenario import EffectSpec, Scenario, Selector, SensorSpec


def matches(sel: Selector, obj: SimObject, robot: str, rx: float, ry: float,
            regions: RegionIndex) -> bool:
    """Whether present object `obj` meets selector `sel` for robot `robot` at (rx, ry)."""
    if sel.types is not None and obj.type not in sel.types:
        return False
    if sel.ids is not None and obj.id not in sel.ids:
        return False
    if sel.tag is not None and obj.tag != sel.tag:
        return False
    if sel.held is not None:
        held = obj.holder
        if sel.held is True and not held:
            return False
        if sel.held is False and held:
            return False
        if sel.held == "self" and held != robot:
            return False
        if sel.held == "other" and held in ("", robot):
            return False
    if sel.within is not None and math.hypot(obj.x - rx, obj.y - ry) > sel.within:
        return False
    return sel.region is None or regions.contains(sel.region, obj.x, obj.y)


class Rules:
    """Sensors and effects of one scenario over its `ObjectSet`.

    `robot_xy` (a dict kept up to date by the simulation) maps robot names to (x, y).
    """

    def __init__(self, scenario: Scenario, objects: ObjectSet, regions: RegionIndex,
                 robot_xy: Mapping[str, tuple[float, float]]) -> None:
        self.objects = objects
        self.regions = regions
        self.robot_xy = robot_xy
        self.sensors: dict[str, list[SensorSpec]] = {
            name: scenario.sensors_of(name) for name in scenario.robot_names()}
        self.effects: list[EffectSpec] = list(scenario.effects)
        self.actions: dict[str, dict[str, bool]] = {
            name: {} for name in scenario.robot_names()}   # name -> value
        self.rose: dict[str, set[str]] = {
            name: set() for name in scenario.robot_names()}    # since the last tick

    # -- sensors -----------------------------------------------------------------------

    def sensor_values(self, robot: str) -> dict[str, bool]:
        """{sensor name: bool} for every sensor of `robot`, in scenario order."""
        rx, ry = self.robot_xy[robot]
        present = self.objects.present()
        out: dict[str, bool] = {}
        for s in self.sensors[robot]:
            value = s.robot_in is None or self.regions.contains(s.robot_in, rx, ry)
            if value and s.select is not None:
                value = any(matches(s.select, o, robot, rx, ry, self.regions) for o in present)
            out[s.name] = value
        return out

    # -- effects -----------------------------------------------------------------------

    def set_actions(self, robot: str, values: Mapping[str, object]) -> None:
        """Take the action values of `robot` (a dict name -> bool, e.g. from /R/props)."""
        current = self.actions[robot]
        for name, value in values.items():
            if value and not current.get(name, False):
                self.rose[robot].add(name)
            current[name] = bool(value)

    def apply(self, t: float) -> list[Event]:
        """Apply the effects due at time t [s]; returns the events."""
        events: list[Event] = []
        for e in self.effects:
            on = self.actions[e.robot].get(e.action, False)
            rose = e.action in self.rose[e.robot]
            if (e.fires == "rising" and rose) or (e.fires == "while" and (on or rose)):
                events.extend(self.apply_one(e, t))
        for names in self.rose.values():
            names.clear()
        return events

    def apply_one(self, e: EffectSpec, t: float) -> list[Event]:
        rx, ry = self.robot_xy[e.robot]
        if e.robot_in is not None and not self.regions.contains(e.robot_in, rx, ry):
            return []
        found = [o for o in self.objects.present()
                 if matches(e.select, o, e.robot, rx, ry, self.regions)
                 and (e.do != "drop" or o.holder == e.robot)
                 and (e.do != "pick" or o.holder != e.robot)]
        found.sort(key=lambda o: math.hypot(o.x - rx, o.y - ry))
        events: list[Event] = []
        for obj in found if e.all else found[:1]:
            detail = self.operate(e, obj, rx, ry)
            events.append(Event(t, e.event, obj.id, obj.type, e.robot, obj.region, obj.x, obj.y,
                                f"{e.robot}.{e.action} ({e.key}): {detail}"))
        return events

    def operate(self, e: EffectSpec, obj: SimObject, rx: float, ry: float) -> str:
        """Change `obj` as effect `e` says; returns a short description."""
        was = obj.holder
        if e.do in ("pick", "drop", "place"):
            obj.path_done = True         # an object a robot has handled follows no path
        if e.do == "pick":
            obj.holder, obj.x, obj.y = e.robot, rx, ry
            text = f"{e.robot} holds it" + (f" (taken from {was})" if was else "")
        elif e.do == "drop":
            obj.holder = ""
            text = "put down"
        elif e.do == "remove":
            obj.state, obj.holder = GONE, ""
            text = "gone" + (f" (was held by {was})" if was else "")
        elif e.do == "place":
            if e.to is None:
                raise AssertionError(f"effect {e.key}: 'place' without 'to'")
            obj.holder = ""
            obj.x, obj.y = e.to
            text = f"placed at ({e.to[0]:.2f}, {e.to[1]:.2f})"
        else:
            text = "tagged"
        obj.region = self.regions.region_at(obj.x, obj.y)
        if e.set_tag is not None:
            obj.tag = e.set_tag
            text += f", tag {e.set_tag!r}"
        return text
