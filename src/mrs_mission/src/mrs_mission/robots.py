"""Robots that already exist (`run_mission --no-sim --robots FILE`): each robot's topics and
frames, and the nodes the runner starts for it (docs/missions.md "Robots without the simulator").

Without the simulator the runner starts no bridge; per robot it starts the executor and,
where the file asks, our localizer and navigator, in the robot's namespace `/R` as in a
simulated mission, with every name they share with the robot remapped onto the robot's
own (ROS remapping: `scan:=/hw/r1/laser`):

    # robots.yaml
    R1:
      topics: {scan: /r1/scan, odom: /r1/odom, cmd_vel: /r1/cmd_vel, sensors: /r1/sensors}
      frames: {map: map, odom: r1/odom, base: r1/base_link}
      localization: ours        # ours: our localizer (from scan, odom and tf odom -> base);
                                # own: the robot's (it publishes map -> odom and amcl_pose)
      initial_pose: [2.0, 2.0, 0.0]
      navigation: ours          # ours: our navigator (publishes cmd_vel);
                                # move_base: the robot's own server at topics.move_base
      radius: 0.2
      region: Yard              # where it starts ("" when unknown)
      actions: {Pick: {service: /r1/pick/set}}   # the executor's ~actions
      localizer_params: {laser_max_beams: 60}    # more ~params of our localizer

Every key but the robot's name is optional. A topic not given is the robot's default name
in `/R` (`/R1/scan`); frames default to `map`, `R/odom`, `R/base_link`. An action
server is remapped topic by topic (`move_base/goal:=/r1/move_base/goal`, and so on for
cancel, status, feedback and result), as ROS remapping does not carry prefixes.
Problems are one line naming the file, the key and its line (`yaml_marks`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, NoReturn

from mrs_executor.automaton import load_automaton
from mrs_sim_bridge import yaml_marks
from mrs_synthesis.errors import did_you_mean
from mrs_synthesis.files import shown
from mrs_synthesis.maps.regions import RegionMap

from . import plan

ROBOT_KEYS = ("topics", "frames", "localization", "initial_pose", "navigation", "radius",
              "region", "actions", "localizer_params")
TOPIC_KEYS = ("scan", "odom", "cmd_vel", "sensors", "amcl_pose", "move_base")
FRAME_KEYS = ("map", "odom", "base")
LOCALIZATION = ("ours", "own")
NAVIGATION = ("ours", "move_base")
ACTION_TOPICS = ("goal", "cancel", "status", "feedback", "result")
NAME_RE = re.compile(r"/?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*\Z")
KeyPath = tuple[Any, ...]    # a key path of the file, as yaml_marks takes it
DEFAULT_RADIUS = 0.105      # [m] a TurtleBot3 Burger, as the scenarios' default
Q = "'"                    # the quote mark of the did-you-mean hints


@dataclass(frozen=True)
class ExistingRobot:
    """One robot of a `--robots` file: the robot's own names for what our nodes use."""
    name: str
    topics: dict[str, str]       # our relative name -> the robot's topic (TOPIC_KEYS)
    frames: dict[str, str]       # map, odom, base -> tf frame
    localization: str = "ours"   # LOCALIZATION
    navigation: str = "ours"     # NAVIGATION
    initial_pose: tuple[float, float, float] | None = None   # for our localizer
    radius: float = DEFAULT_RADIUS
    region: str = ""
    actions: dict[str, Any] = field(default_factory=dict)
    localizer_params: dict[str, Any] = field(default_factory=dict)

    def remaps(self, names: Iterable[str]) -> list[str]:
        """`from:=to` arguments for the `names` (of TOPIC_KEYS) that the robot calls
        otherwise; an action name is remapped topic by topic."""
        out = []
        for name in names:
            target = self.topics[name]
            if target == self.default_topic(name):
                continue
            if name == "move_base":
                out += [f"{name}/{t}:={target}/{t}" for t in ACTION_TOPICS]
            else:
                out.append(f"{name}:={target}")
        return out

    def default_topic(self, name: str) -> str:
        return f"/{self.name}/{name}"


def load_robots(path: str, names: Iterable[str]) -> dict[str, ExistingRobot]:
    """{robot: ExistingRobot} for the robots `names` of the spec, from the robots file at
    `path`; `YamlFileError` (one line naming the file and the key) when it is missing or
    invalid, names a robot the spec does not have, or lacks one the spec has."""
    doc, marks = yaml_marks.load(path)
    return _Reader(marks).robots(doc, list(names))


class _Reader:
    def __init__(self, marks: yaml_marks.Marks) -> None:
        self.marks = marks

    def fail(self, keypath: KeyPath, problem: str, at_key: bool = False) -> NoReturn:
        raise self.marks.error(keypath, problem, at_key)

    def keys(self, value: Any, keypath: KeyPath, keys: Sequence[str], what: str) -> None:
        if not isinstance(value, dict):
            self.fail(keypath, f"must be a mapping ({what}: {', '.join(keys)})")
        for key in value:
            if key not in keys:
                self.fail(tuple(keypath) + (key,), f"unknown key{did_you_mean(key, keys, Q)}; "
                          f"{what}: {', '.join(keys)}", at_key=True)

    def robots(self, doc: Any, names: list[str]) -> dict[str, ExistingRobot]:
        if not isinstance(doc, dict) or not doc:
            self.fail((), "must map each robot of the specification to its topics and frames "
                      f"(robots: {', '.join(names)})")
        for robot in doc:
            if robot not in names:
                self.fail((robot,), f"no robot {shown(robot)} in the specification"
                          f"{did_you_mean(robot, names, Q)}; its robots: {', '.join(names)}",
                          at_key=True)
        missing = [n for n in names if n not in doc]
        if missing:
            self.fail((), f"no entry for robot{'s' * (len(missing) > 1)} {', '.join(missing)} "
                      "of the specification (a robot without the simulator must say where "
                      "its topics are)")
        return {n: self.robot(n, doc[n] if doc[n] is not None else {}) for n in names}

    def robot(self, name: str, item: Any) -> ExistingRobot:
        kp = (name,)
        self.keys(item, kp, ROBOT_KEYS, "the keys of a robot")
        topics = {k: f"/{name}/{k}" for k in TOPIC_KEYS}
        given = item.get("topics", {})
        self.keys(given, kp + ("topics",), TOPIC_KEYS, "its topics")
        for key, value in given.items():
            topics[key] = self.name(value, kp + ("topics", key), "a topic name")
        frames = {"map": "map", "odom": f"{name}/odom", "base": f"{name}/base_link"}
        given = item.get("frames", {})
        self.keys(given, kp + ("frames",), FRAME_KEYS, "its frames")
        for key, value in given.items():
            frames[key] = self.name(value, kp + ("frames", key), "a tf frame").lstrip("/")
        localization = self.choice(item, kp, "localization", LOCALIZATION)
        navigation = self.choice(item, kp, "navigation", NAVIGATION)
        pose = self.pose(item.get("initial_pose"), kp + ("initial_pose",))
        if localization == "ours" and pose is None:
            self.fail(kp, "our localizer (localization: ours, the default) needs "
                      "initial_pose: [x, y, yaw]; a robot that localizes itself says "
                      "localization: own")
        radius = item.get("radius", DEFAULT_RADIUS)
        if isinstance(radius, bool) or not isinstance(radius, (int, float)) \
                or not 0 < radius < 10:
            self.fail(kp + ("radius",), f"must be the robot's radius in metres, got {shown(radius)}")
        region = item.get("region", "")
        if not isinstance(region, str):
            self.fail(kp + ("region",), f"must be a region name, got {shown(region)}")
        actions = self.mapping_of(item, kp, "actions")
        params = self.mapping_of(item, kp, "localizer_params")
        return ExistingRobot(name, topics, frames, localization, navigation, pose,
                             float(radius), region, actions, params)

    def name(self, value: Any, kp: KeyPath, what: str) -> str:
        if not isinstance(value, str) or not NAME_RE.match(value):
            self.fail(kp, f"must be {what} (letters, digits, _ and /), got {shown(value)}")
        return value

    def choice(self, item: dict[str, Any], kp: KeyPath, key: str, choices: Sequence[str]) -> str:
        value = item.get(key, choices[0])
        if value not in choices:
            self.fail(kp + (key,), f"must be one of {', '.join(choices)}, got {shown(value)}"
                      f"{did_you_mean(value, choices, Q)}")
        return value

    def pose(self, value: Any, kp: KeyPath) -> tuple[float, float, float] | None:
        if value is None:
            return None
        ok = isinstance(value, list) and len(value) == 3 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in value)
        if not ok:
            self.fail(kp, f"must be [x, y, yaw] in metres and radians, got {shown(value)}")
        x, y, yaw = (float(v) for v in value)
        return x, y, yaw

    def mapping_of(self, item: dict[str, Any], kp: KeyPath, key: str) -> dict[str, Any]:
        value = item.get(key, {})
        if not isinstance(value, dict):
            self.fail(kp + (key,), f"must be a mapping, got {shown(value)}")
        return dict(value)


def yaml_value(value: Any) -> str:
    """A rosrun `_name:=` value for a mapping (JSON is YAML)."""
    return json.dumps(value, separators=(",", ":"))


# -- the nodes of a mission without the simulator ------------------------------------------

def robot_plans(games: Sequence[Any], existing: dict[str, ExistingRobot],
                automata: dict[str, str], regions: RegionMap | None) -> tuple[plan.RobotPlan, ...]:
    """A `plan.RobotPlan` per game, from the robots file (`existing`) instead of a scenario:
    the start region is the file's, else the region of the initial pose (when given)."""
    plans = []
    for game in games:
        r = existing[game.name]
        pose = r.initial_pose or (0.0, 0.0, 0.0)
        region = r.region
        if not region and r.initial_pose is not None and regions is not None:
            region = regions.region_at(pose[0], pose[1]) or ""
        own = tuple(plan.own_sensors(game))
        path = automata[game.name]
        mobile = load_automaton(path, robot=game.name).mobile     # checked: FileError
        plans.append(plan.RobotPlan(game.name, pose, region, r.radius, path, mobile, own))
    return tuple(plans)


def localizer(config: plan.MissionConfig, robot: plan.RobotPlan, r: ExistingRobot,
              index: int) -> plan.PlannedProcess:
    """`plan.localizer` (the pose is the file's initial pose) with the file's ~params,
    remapped onto the robot's topics and frames."""
    params = [(k, v) for k, v in sorted(r.localizer_params.items())]
    return _onto_robot(plan.localizer(config, robot, index, params), r,
                       ("scan", "odom", "amcl_pose"),
                       {"global_frame_id": r.frames["map"], "odom_frame_id": r.frames["odom"],
                        "base_frame_id": r.frames["base"]},
                       publishes=(r.topics["amcl_pose"],), subscribes=(r.topics["scan"],))


def navigator(config: plan.MissionConfig, robot: plan.RobotPlan,
              r: ExistingRobot) -> plan.PlannedProcess:
    """`plan.navigator` remapped onto the robot's topics and frames."""
    return _onto_robot(plan.navigator(config, robot), r, ("cmd_vel", "scan", "amcl_pose"),
                       {"global_frame_id": r.frames["map"], "odom_frame_id": r.frames["odom"],
                        "base_frame_id": r.frames["base"]})


def executor(config: plan.MissionConfig, robot: plan.RobotPlan,
             r: ExistingRobot) -> plan.PlannedProcess:
    """`plan.executor` remapped onto the robot's topics and frames, driving our navigator
    or the robot's move_base, with the file's action handlers."""
    move_base = r.navigation == "move_base"
    params: dict[str, Any] = {"global_frame": r.frames["map"], "odom_frame": r.frames["odom"],
                              "base_frame": r.frames["base"],
                              "navigation": "move_base" if move_base else "navigate"}
    if move_base:
        params["robot_radius"] = r.radius
    if r.actions:
        params["actions"] = r.actions
    return _onto_robot(plan.executor(config, robot), r,
                       ["sensors", "amcl_pose"] + (["move_base"] if move_base else []),
                       params, subscribes=(r.topics["sensors"],) if robot.sensors else ())


def _onto_robot(p: plan.PlannedProcess, r: ExistingRobot, names: Sequence[str],
                params: dict[str, Any], publishes: tuple[str, ...] | None = None,
                subscribes: tuple[str, ...] | None = None) -> plan.PlannedProcess:
    """`p` with `names` remapped onto the robot's topics (`ExistingRobot.remaps`), more
    ~params, and the topics its readiness is seen on (None: as `p`'s)."""
    argv = (*p.spec.argv, *r.remaps(names), *(_param(k, v) for k, v in params.items()))
    ready = p.ready or plan.ReadyCheck(p.spec.node)
    ready = plan.ReadyCheck(ready.node,
                            ready.publishes if publishes is None else publishes,
                            ready.subscribes if subscribes is None else subscribes)
    return plan.PlannedProcess(dataclasses.replace(p.spec, argv=argv), ready)


def plan_nodes(config: plan.MissionConfig,
               existing: dict[str, ExistingRobot]) -> list[plan.PlannedProcess]:
    """Per robot that moves, our localizer and navigator where the file asks for them, then
    the executors (the start order of `plan.plan_nodes`, without the bridge)."""
    out = [localizer(config, robot, existing[robot.name], i)
           for i, robot in enumerate(config.robots)
           if robot.mobile and existing[robot.name].localization == "ours"]
    out += [navigator(config, robot, existing[robot.name]) for robot in config.robots
            if robot.mobile and existing[robot.name].navigation == "ours"]
    out += [executor(config, robot, existing[robot.name]) for robot in config.robots]
    return out


def bag_topics(config: plan.MissionConfig, existing: dict[str, ExistingRobot]) -> list[str]:
    """What the recorder takes without the simulator: the mission's own topics and each
    robot's odometry, localization and sensors under the robot's names (no ground truth)."""
    topics = [plan.INFO_TOPIC, "/tf", "/tf_static"]
    for robot in config.robots:
        n, r = robot.name, existing[robot.name]
        topics += [f"/{n}/props", f"/{n}/status", r.topics["sensors"], r.topics["odom"],
                   r.topics["amcl_pose"], f"/{n}/plan", f"/{n}/navigate/goal",
                   f"/{n}/navigate/result"]
        if r.navigation == "move_base":
            topics += [f"{r.topics['move_base']}/goal", f"{r.topics['move_base']}/result"]
        if config.record_scans:
            topics.append(r.topics["scan"])
    return list(dict.fromkeys(topics))


def recorder(config: plan.MissionConfig,
             existing: dict[str, ExistingRobot]) -> plan.PlannedProcess:
    return plan.recorder_process(config.bag, bag_topics(config, existing),
                                 [f"/{r.name}/props" for r in config.robots])


def _param(name: str, value: Any) -> str:
    if isinstance(value, dict):
        return f"_{name}:={yaml_value(value)}"
    return plan.param(name, value)
