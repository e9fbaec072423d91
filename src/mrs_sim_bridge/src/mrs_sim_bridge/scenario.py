"""Scenario files (`specs/NAME.scenario.yaml`): the robots, objects, sensors and action
effects of a simulated mission. The format is documented in the docs/simulation.md ("Scenarios").

`load_scenario(path, map_path=None)` reads and validates a file, loads the map (and the
regions file) it names, and returns a `Scenario`. Every problem is one `YamlFileError`
line naming the file, the line and column, and the key: `s.yaml:12:16: error:
objects[1].appear_at: must be a number >= 0, got 'soon'`. Every problem of a file is
reported in one run (a `TextFileErrors`, one line each, in file order): each robot,
object, sensor and effect is checked on its own, so a mistake in one hides none in
another (only a map or regions file that cannot be read stops the checks). A misspelt
robot, region, object type or id gets the closest valid name ("did you mean").
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, NoReturn, TypeVar

import numpy as np

from mrs_synthesis.errors import MrsError, did_you_mean, internal_error, report
from mrs_synthesis.files import TextFileError, raise_all, shown
from mrs_synthesis.limits import MAX_COORDINATE
from mrs_synthesis.maps.occupancy import OccupancyMap, load_map
from mrs_synthesis.maps.regions import RegionMap, load_regions

from . import yaml_marks
from .drive import DriveLimits

T = TypeVar("T")
KeyPath = tuple[Any, ...]       # keys and list indices from the document's root
Point = tuple[float, float]

NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
OPS = {"pick": "picked", "drop": "dropped", "remove": "removed", "place": "placed",
       "tag": "tagged"}
FIRES = ("while", "rising")
PLACE_CLEARANCE = 0.25     # [m] from walls, for points drawn in a region
HELD = {True: True, False: False, "self": "self", "other": "other"}

TOP_KEYS = ("description", "map", "regions", "seed", "robots", "objects", "sensors", "effects")
ROBOT_KEYS = ("pose", "radius", "height", "max_linear", "max_angular", "max_linear_accel",
              "max_angular_accel")
OBJECT_KEYS = ("id", "type", "appear_at", "position", "region", "near", "distance", "path",
               "speed", "loop", "disappear_at", "tag")
PLACES = ("position", "region", "near")
SELECT_KEYS = ("type", "id", "tag", "within", "region", "held")
SENSOR_KEYS = ("robot", "name", "object", "robot_in")
EFFECT_KEYS = ("robot", "action", "do", "object", "robot_in", "to", "set_tag", "event",
               "fires", "all")


@dataclass(frozen=True)
class RobotSpec:
    name: str
    pose: tuple[float, float, float]   # (x, y, yaw) [m, m, rad], map frame
    radius: float = 0.2         # [m]
    height: float = 0.3         # [m]
    limits: DriveLimits = DriveLimits()


@dataclass(frozen=True)
class Selector:
    """Which objects: all present objects that meet every condition given (None = any)."""
    types: tuple[str, ...] | None = None
    ids: tuple[str, ...] | None = None
    tag: str | None = None
    within: float | None = None        # [m] from the robot
    region: str | None = None          # the object lies in this region
    held: bool | str | None = None     # True, False, "self" (by this robot), "other"


@dataclass(frozen=True)
class ObjectSpec:
    id: str
    type: str
    position: Point             # (x, y) where it appears (drawn from `region` when given)
    appear_at: float = 0.0      # [s]
    region: str | None = None
    path: tuple[Point, ...] = ()  # ((x, y), ...) followed after appearing
    speed: float = 0.5          # [m/s] along the path
    loop: bool = False
    disappear_at: float | None = None  # [s]
    tag: str = ""
    near: str | None = None     # appears `distance` from this robot (position set then)
    distance: float = 0.5       # [m]


@dataclass(frozen=True)
class SensorSpec:
    robot: str
    name: str
    select: Selector | None = None  # true while some object matches (None: no object condition)
    robot_in: str | None = None     # and while the robot is in this region
    key: str = ""               # where it is written, e.g. "sensors[0]"


@dataclass(frozen=True)
class EffectSpec:
    robot: str
    action: str
    do: str
    select: Selector = Selector()
    robot_in: str | None = None
    to: Point | None = None     # (x, y) for `place`
    set_tag: str | None = None
    event: str = ""
    fires: str = "while"
    all: bool = False
    key: str = ""


@dataclass(frozen=True)
class Scenario:
    path: str
    map_path: str
    regions_path: str | None
    seed: int
    robots: tuple[RobotSpec, ...]
    objects: tuple[ObjectSpec, ...]
    sensors: tuple[SensorSpec, ...]
    effects: tuple[EffectSpec, ...]
    description: str = ""
    occupancy: OccupancyMap | None = field(default=None, compare=False, repr=False)
    regions: RegionMap | None = field(default=None, compare=False, repr=False)

    def robot_names(self) -> list[str]:
        return [r.name for r in self.robots]

    def sensors_of(self, robot: str) -> list[SensorSpec]:
        return [s for s in self.sensors if s.robot == robot]


def load_scenario(path: str | os.PathLike[str], map_path: str | os.PathLike[str] | None = None) -> Scenario:
    """Read, validate and resolve the scenario at `path`; `map_path` overrides its map."""
    doc, marks = yaml_marks.load(path)
    return _Reader(str(path), doc, marks, map_path).scenario()


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _in_range(value: float) -> bool:
    """Within +-MAX_COORDINATE (metres, seconds, m/s: no scenario needs more)."""
    return abs(value) <= MAX_COORDINATE


class _Reader:
    """Validation of one document; `fail` raises at a key path."""

    def __init__(self, path: str, doc: Any, marks: yaml_marks.Marks,
                 map_override: str | os.PathLike[str] | None) -> None:
        self.path = path
        self.doc = doc
        self.marks = marks
        self.map_override = map_override
        self.base = os.path.dirname(path)
        self.region_map: RegionMap | None = None
        self.occupancy: OccupancyMap | None = None
        self.problems: list[TextFileError] = []  # every TextFileError found so far
        self.object_ids: list[str] = []     # the ids the objects give (selectors may name them)

    def fail(self, keypath: KeyPath, problem: str, at_key: bool = False) -> NoReturn:
        raise self.marks.error(keypath, problem, at_key)

    def note(self, keypath: KeyPath, problem: str, at_key: bool = False) -> None:
        """Record a problem and go on (the value is still usable)."""
        self.problems.append(self.marks.error(keypath, problem, at_key))

    def each(self, items: Iterable[tuple[Any, Any]], check: Callable[[Any, Any], T]) -> list[T]:
        """`check(i, item)` for every item; a problem ends the check of that item only.
        The results of the items that passed, in order."""
        out: list[T] = []
        for i, item in items:
            try:
                out.append(check(i, item))
            except TextFileError as exc:
                self.problems.append(exc)
        return out

    # -- generic checks ----------------------------------------------------------------

    def mapping(self, value: Any, keypath: KeyPath, keys: Sequence[str],
                required: Sequence[str] = ()) -> dict[Any, Any]:
        if not isinstance(value, dict):
            self.fail(keypath, f"must be a mapping with the keys {', '.join(keys)}")
        for key in value:
            if key not in keys:
                self.note(tuple(keypath) + (key,), f"unknown key{did_you_mean(key, keys, quote=chr(39))}; "
                          f"valid keys: {', '.join(keys)}", at_key=True)
        for key in required:
            if key not in value:
                self.fail(keypath, f"missing key '{key}'")
        return value

    def number(self, value: Any, keypath: KeyPath, minimum: float | None = None,
               positive: bool = False) -> float:
        if not _is_number(value):
            self.fail(keypath, f"must be a number, got {shown(value)}")
        if not _in_range(value):
            self.fail(keypath, f"must lie within +-{MAX_COORDINATE:g}, got {shown(value)}")
        if positive and value <= 0:
            self.fail(keypath, f"must be positive, got {shown(value)}")
        if minimum is not None and value < minimum:
            self.fail(keypath, f"must be >= {minimum}, got {shown(value)}")
        return float(value)

    def name(self, value: Any, keypath: KeyPath, what: str = "a name") -> str:
        if not isinstance(value, str) or not NAME_RE.match(value):
            self.fail(keypath, f"must be {what} (a letter, then letters, digits or _), "
                      f"got {shown(value)}")
        return value

    def point(self, value: Any, keypath: KeyPath, n: int = 2) -> tuple[float, ...]:
        shape = "[x, y]" if n == 2 else "[x, y, yaw]"
        if not (isinstance(value, list) and len(value) == n and all(map(_is_number, value))
                and all(map(_in_range, value))):
            self.fail(keypath, f"must be {shape} (numbers, metres{', radians' * (n == 3)}), "
                      f"got {shown(value)}")
        return tuple(float(v) for v in value)

    def in_map(self, xy: Sequence[float], keypath: KeyPath) -> None:
        occupancy = self._grid()
        row, col = occupancy.world_to_cell(*xy)
        if not occupancy.contains(row, col):
            w, h = occupancy.size
            ox, oy, _ = occupancy.origin
            self.fail(keypath, f"({xy[0]:g}, {xy[1]:g}) is outside the map "
                      f"(x {ox:g}..{ox + w:g}, y {oy:g}..{oy + h:g})")

    def _grid(self) -> OccupancyMap:
        """The map (loaded by `load_world` before any point is checked)."""
        if self.occupancy is None:
            raise AssertionError("the map is read before any point is checked")
        return self.occupancy

    def region_name(self, value: Any, keypath: KeyPath) -> str:
        if self.region_map is None:
            self.fail(keypath, "names a region, but the scenario has no 'regions' file")
        if not isinstance(value, str) or value not in self.region_map:
            names = self.region_map.names
            self.fail(keypath, f"unknown region {shown(value)}"
                      f"{did_you_mean(value, names, quote=chr(39))}; regions: {', '.join(names)}")
        return value

    # -- the document ------------------------------------------------------------------

    def scenario(self) -> Scenario:
        """The `Scenario`; raises every problem found (`files.raise_all`)."""
        try:
            scenario = self._scenario()
        except TextFileError as exc:         # a problem that stops the checks
            self.problems.append(exc)
            scenario = None
        raise_all(self.problems)
        if scenario is None:
            raise AssertionError("a scenario check stopped without a problem")
        return scenario

    def _scenario(self) -> Scenario:
        doc = self.mapping(self.doc, (), TOP_KEYS, required=("robots",))
        description = doc.get("description", "")
        if not isinstance(description, str):
            self.note(("description",), "must be text")
        seed = doc.get("seed", 0)
        if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
            self.note(("seed",), f"must be an integer >= 0, got {shown(seed)}")
            seed = 0
        regions_path, map_path = self.load_world(doc)
        robots = self.robots(doc["robots"])
        # the robots named, also those whose entry has a problem (not reported again)
        names = [n for n in doc["robots"] if isinstance(n, str) and NAME_RE.match(n)]
        objects = self.objects(doc.get("objects", []), seed, names)
        raw = doc.get("objects", [])
        raw = raw if isinstance(raw, list) else []
        types = sorted({o.type for o in objects} | {
            o["type"] for o in raw if isinstance(o, dict) and isinstance(o.get("type"), str)})
        self.object_ids = [o["id"] for o in raw if isinstance(o, dict) and isinstance(o.get("id"), str)]
        sensors = self.sensors(doc.get("sensors", []), names, types)
        effects = self.effects(doc.get("effects", []), names, types, seed)
        return Scenario(self.path, map_path, regions_path, seed, tuple(robots), tuple(objects),
                        tuple(sensors), tuple(effects), description, self.occupancy,
                        self.region_map)

    def resolve(self, name: str) -> str:
        return name if os.path.isabs(name) else os.path.join(self.base, name)

    def load_world(self, doc: dict[Any, Any]) -> tuple[str | None, str]:
        regions_path = None
        if "regions" in doc:
            if not isinstance(doc["regions"], str) or not doc["regions"]:
                self.fail(("regions",), "must name a regions file (*.regions.yaml)")
            regions_path = self.resolve(doc["regions"])
            self.region_map = load_regions(regions_path)
        if self.map_override:
            map_path = str(self.map_override)
        elif "map" in doc:
            if not isinstance(doc["map"], str) or not doc["map"]:
                self.fail(("map",), "must name a map_server YAML file")
            map_path = self.resolve(doc["map"])
        elif self.region_map is not None:
            map_path = self.region_map.map_path
        else:
            self.fail((), "missing key 'map' (or 'regions', whose file names the map)")
        self.occupancy = load_map(map_path)
        return regions_path, map_path

    def robots(self, value: Any) -> list[RobotSpec]:
        if not isinstance(value, dict) or not value:
            self.fail(("robots",), "must map robot names to {pose: [x, y, yaw], ...}")
        robots: list[RobotSpec] = []

        def check(name: Any, item: Any) -> RobotSpec:
            kp = ("robots", name)
            if not isinstance(name, str) or not NAME_RE.match(name):
                self.fail(kp, "must be a robot name (a letter, then letters, digits or _), "
                          f"got {shown(name)}", at_key=True)
            item = self.mapping(item, kp, ROBOT_KEYS, required=("pose",))
            x, y, yaw = self.point(item["pose"], kp + ("pose",), 3)
            pose = (x, y, yaw)
            radius = self.number(item.get("radius", 0.2), kp + ("radius",), positive=True)
            height = self.number(item.get("height", 0.3), kp + ("height",), positive=True)
            lim = {k: self.number(item[k], kp + (k,), positive=True)
                   for k in ROBOT_KEYS[3:] if k in item}
            spec = RobotSpec(name, pose, radius, height, DriveLimits(**lim))
            self.place_robot(spec, robots, kp + ("pose",))
            robots.append(spec)
            return spec

        self.each(value.items(), check)
        return robots

    def place_robot(self, spec: RobotSpec, others: Sequence[RobotSpec], keypath: KeyPath) -> None:
        x, y, _ = spec.pose
        self.in_map((x, y), keypath)
        clearance = wall_clearance(self._grid(), x, y, spec.radius)
        if clearance is not None:
            self.fail(keypath, f"robot {spec.name} of radius {spec.radius:g} m overlaps a wall "
                      f"at ({x:g}, {y:g}) (wall {clearance:.3f} m from its centre)")
        for other in others:
            d = math.hypot(x - other.pose[0], y - other.pose[1])
            if d < spec.radius + other.radius:
                self.fail(keypath, f"robot {spec.name} overlaps robot {other.name} "
                          f"({d:.3f} m apart, radii {spec.radius:g} and {other.radius:g})")

    def objects(self, value: Any, seed: int, names: Sequence[str]) -> list[ObjectSpec]:
        if not isinstance(value, list):
            self.fail(("objects",), "must be a list of objects")
        seen: set[str] = set()

        def check(i: int, item: Any) -> ObjectSpec:
            kp = ("objects", i)
            item = self.mapping(item, kp, OBJECT_KEYS, required=("id", "type"))
            oid = item["id"]
            if not isinstance(oid, str) or not oid:
                self.fail(kp + ("id",), f"must be a non-empty string, got {shown(oid)}")
            if oid in seen:
                self.fail(kp + ("id",), f"object id {shown(oid)} is used twice")
            seen.add(oid)
            otype = self.name(item["type"], kp + ("type",), "an object type")
            return self.one_object(item, kp, oid, otype, seed, i, names)

        return self.each(enumerate(value), check)

    def one_object(self, item: dict[Any, Any], kp: KeyPath, oid: str, otype: str, seed: int,
                   index: int, names: Sequence[str]) -> ObjectSpec:
        appear = self.number(item.get("appear_at", 0.0), kp + ("appear_at",), minimum=0)
        if sum(key in item for key in PLACES) != 1:
            self.fail(kp, "give exactly one of 'position', 'region' and 'near' (where it appears)")
        region = near = None
        if "distance" in item and "near" not in item:
            self.fail(kp + ("distance",), "only an object that appears 'near' a robot takes 'distance'")
        distance = self.number(item.get("distance", 0.5), kp + ("distance",), minimum=0)
        position: Point
        if "position" in item:
            px, py = self.point(item["position"], kp + ("position",))
            position = (px, py)
            self.in_map(position, kp + ("position",))
        elif "region" in item:
            region = self.region_name(item["region"], kp + ("region",))
            position = self.free_point(region, kp + ("region",), seed, index)
        else:
            near = item["near"]
            if not isinstance(near, str) or near not in names:
                self.fail(kp + ("near",), f"unknown robot {shown(near)}"
                          f"{did_you_mean(near, names, quote=chr(39))}; robots: {', '.join(names)}")
            position = (0.0, 0.0)                  # set when it appears
        raw_path = item.get("path", [])
        if not isinstance(raw_path, list):
            self.fail(kp + ("path",), "must be a list of [x, y] points")
        path = tuple(self._point2(p, kp + ("path", j)) for j, p in enumerate(raw_path))
        for j, p in enumerate(path):
            self.in_map(p, kp + ("path", j))
        speed = self.number(item.get("speed", 0.5), kp + ("speed",), positive=True)
        loop = item.get("loop", False)
        if not isinstance(loop, bool):
            self.fail(kp + ("loop",), f"must be true or false, got {shown(loop)}")
        gone = item.get("disappear_at")
        if gone is not None:
            gone = self.number(gone, kp + ("disappear_at",))
            if gone <= appear:
                self.fail(kp + ("disappear_at",), f"must be later than appear_at ({appear:g}), "
                          f"got {gone:g}")
        tag = item.get("tag", "")
        if not isinstance(tag, str):
            self.fail(kp + ("tag",), f"must be a string, got {shown(tag)}")
        return ObjectSpec(oid, otype, position, appear, region, path, speed, loop, gone, tag,
                          near, distance)

    def _point2(self, value: Any, keypath: KeyPath) -> Point:
        x, y = self.point(value, keypath)
        return x, y

    def free_point(self, region: str, keypath: KeyPath, seed: int, index: int) -> Point:
        """A point of `region` at least PLACE_CLEARANCE from any wall, drawn reproducibly
        from (seed, index)."""
        if self.region_map is None:
            raise AssertionError("region_name checked that there is a regions file")
        occupancy = self._grid()
        poly = self.region_map[region]
        xmin, ymin, xmax, ymax = poly.bounds
        rng = np.random.default_rng([seed, index, 7])
        for _ in range(2000):
            x, y = rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)
            if (poly.contains(x, y) and occupancy.is_free_point(x, y)
                    and wall_clearance(occupancy, x, y, PLACE_CLEARANCE) is None):
                return (float(x), float(y))
        self.fail(keypath, f"region {shown(region)} has no free point {PLACE_CLEARANCE:g} m from "
                  "the walls to place it at")

    def selector(self, value: Any, keypath: KeyPath, types: Sequence[str]) -> Selector:
        sel = self.mapping(value, keypath, SELECT_KEYS)
        out: dict[str, Any] = {}
        for key in ("type", "id"):
            if key in sel:
                v = sel[key]
                vals = v if isinstance(v, list) else [v]
                if not vals or not all(isinstance(x, str) and x for x in vals):
                    self.fail(keypath + (key,), f"must be a string or a list of strings, got {shown(v)}")
                known = types if key == "type" else self.object_ids
                for x in vals:
                    if x not in known:
                        self.fail(keypath + (key,), f"no object has {key} {shown(x)}"
                                  f"{did_you_mean(x, known, quote=chr(39))}; {key}s: "
                                  f"{', '.join(known) or '(no objects)'}")
                out["types" if key == "type" else "ids"] = tuple(vals)
        if "tag" in sel:
            if not isinstance(sel["tag"], str):
                self.fail(keypath + ("tag",), f"must be a string, got {shown(sel['tag'])}")
            out["tag"] = sel["tag"]
        if "within" in sel:
            out["within"] = self.number(sel["within"], keypath + ("within",), positive=True)
        if "region" in sel:
            out["region"] = self.region_name(sel["region"], keypath + ("region",))
        if "held" in sel:
            held = sel["held"]
            if isinstance(held, bool) or isinstance(held, str) and held in ("self", "other"):
                out["held"] = HELD[held]
            else:
                self.fail(keypath + ("held",), f"must be true, false, self or other, got {shown(held)}")
        return Selector(**out)

    def robot_ref(self, item: dict[Any, Any], keypath: KeyPath, names: Sequence[str]) -> str:
        name = item["robot"]
        if not isinstance(name, str) or name not in names:
            self.fail(keypath + ("robot",), f"unknown robot {shown(name)}"
                      f"{did_you_mean(name, names, quote=chr(39))}; robots: {', '.join(names)}")
        return name

    def sensors(self, value: Any, names: Sequence[str], types: Sequence[str]) -> list[SensorSpec]:
        if not isinstance(value, list):
            self.fail(("sensors",), "must be a list of sensors")
        seen: set[tuple[str, str]] = set()

        def check(i: int, item: Any) -> SensorSpec:
            kp = ("sensors", i)
            item = self.mapping(item, kp, SENSOR_KEYS, required=("robot", "name"))
            robot = self.robot_ref(item, kp, names)
            name = self.name(item["name"], kp + ("name",), "a proposition name")
            if (robot, name) in seen:
                self.fail(kp + ("name",), f"robot {robot} has sensor {shown(name)} twice")
            seen.add((robot, name))
            if "object" not in item and "robot_in" not in item:
                self.fail(kp, "give 'object' (what it senses), 'robot_in' (a region), or both")
            select = self.selector(item["object"], kp + ("object",), types) if "object" in item else None
            robot_in = self.region_name(item["robot_in"], kp + ("robot_in",)) if "robot_in" in item else None
            return SensorSpec(robot, name, select, robot_in, yaml_marks.key_text(kp))

        return self.each(enumerate(value), check)

    def effects(self, value: Any, names: Sequence[str], types: Sequence[str],
                seed: int) -> list[EffectSpec]:
        if not isinstance(value, list):
            self.fail(("effects",), "must be a list of effects")
        def check(i: int, item: Any) -> EffectSpec:
            kp = ("effects", i)
            item = self.mapping(item, kp, EFFECT_KEYS, required=("robot", "action", "do"))
            robot = self.robot_ref(item, kp, names)
            action = self.name(item["action"], kp + ("action",), "a proposition name")
            do = item["do"]
            if not isinstance(do, str) or do not in OPS:
                self.fail(kp + ("do",), f"unknown operation {shown(do)}; valid: {', '.join(OPS)}")
            select = self.selector(item.get("object", {}), kp + ("object",), types)
            robot_in = self.region_name(item["robot_in"], kp + ("robot_in",)) if "robot_in" in item else None
            to = self.target(item, kp, do, seed, i)
            set_tag = item.get("set_tag")
            if set_tag is not None and not isinstance(set_tag, str):
                self.fail(kp + ("set_tag",), f"must be a string, got {shown(set_tag)}")
            if do == "tag" and set_tag is None:
                self.fail(kp, "operation 'tag' needs 'set_tag'")
            event = self.name(item.get("event", OPS[do]), kp + ("event",), "an event kind")
            fires = item.get("fires", "while")
            if not isinstance(fires, str) or fires not in FIRES:
                self.fail(kp + ("fires",), f"must be one of {', '.join(FIRES)}, got {shown(fires)}")
            every = item.get("all", False)
            if not isinstance(every, bool):
                self.fail(kp + ("all",), f"must be true or false, got {shown(every)}")
            return EffectSpec(robot, action, do, select, robot_in, to, set_tag, event, fires,
                              every, yaml_marks.key_text(kp))

        return self.each(enumerate(value), check)

    def target(self, item: dict[Any, Any], kp: KeyPath, do: str, seed: int,
               index: int) -> Point | None:
        if do != "place":
            if "to" in item:
                self.fail(kp + ("to",), f"only operation 'place' takes 'to', not {shown(do)}")
            return None
        if "to" not in item:
            self.fail(kp, "operation 'place' needs 'to' (a region name or [x, y])")
        to = item["to"]
        if isinstance(to, str):
            self.region_name(to, kp + ("to",))
            return self.free_point(to, kp + ("to",), seed, 1000 + index)
        point = self._point2(to, kp + ("to",))
        self.in_map(point, kp + ("to",))
        return point


def wall_clearance(occupancy: OccupancyMap, x: float, y: float, radius: float) -> float | None:
    """The distance [m] from (x, y) to the nearest occupied cell when it is below `radius`,
    else None (the disc of `radius` around the point touches no wall)."""
    res = occupancy.resolution
    row, col = occupancy.world_to_cell(x, y)
    k = int(math.ceil(radius / res)) + 1
    r0, r1 = max(row - k, 0), min(row + k + 1, occupancy.height)
    c0, c1 = max(col - k, 0), min(col + k + 1, occupancy.width)
    if r0 >= r1 or c0 >= c1:
        return None
    rows, cols = np.nonzero(occupancy.occupied[r0:r1, c0:c1])
    if len(rows) == 0:
        return None
    ox, oy, yaw = occupancy.origin
    dx, dy = x - ox, y - oy
    c, s = math.cos(-yaw), math.sin(-yaw)
    lx, ly = c * dx - s * dy, s * dx + c * dy          # the point in grid coordinates [m]
    lo_x, lo_y = (cols + c0) * res, (rows + r0) * res
    ex = np.maximum(np.maximum(lo_x - lx, lx - (lo_x + res)), 0.0)
    ey = np.maximum(np.maximum(lo_y - ly, ly - (lo_y + res)), 0.0)
    d = float(np.min(np.hypot(ex, ey)))
    return d if d < radius else None


def check_main(argv: Sequence[str] | None = None) -> int:
    """`check_scenario FILE...`: validate scenario files; prints `FILE: ok` or the error,
    exits 0 when all are valid, 2 otherwise."""
    import sys
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        print("usage: check_scenario FILE.scenario.yaml...", file=sys.stderr)
        return 2
    status = 0
    for path in argv:
        try:
            s = load_scenario(path)
        except MrsError as exc:
            print(report(exc), file=sys.stderr)
            status = 2
        except Exception as exc:        # a bug; still one line and exit 2
            print(internal_error(exc, f"reading {path}"), file=sys.stderr)
            status = 2
        else:
            print(f"{path}: ok ({len(s.robots)} robots, {len(s.objects)} objects, "
                  f"{len(s.sensors)} sensors, {len(s.effects)} effects)")
    return status
