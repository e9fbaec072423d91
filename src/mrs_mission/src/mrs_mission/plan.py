"""Which processes a mission runs, with which `rosrun` arguments, and when each is ready.

A mission is the simulator bridge, and per robot a localizer, a navigator and an executor,
each started with rosrun, then the recorder (`mrs_mission record`). Simulated time
starts only once the recorder listens: the bridge holds its clock at 0 until the recorder
(`~wait_for_node`) is connected to every `/R/ground_truth`, `/tf` and `/tf_static`
(`~wait_for`); ground truth is last in its topic list. So the bag holds the mission, the
bridge's tf included, from its first simulated instant. Until every executor has chosen
its initial state, time runs at most at real time (`~startup_status`), so that no robot
whose nodes are still connecting misses the mission's first seconds.

Readiness is read from the master (`master.SystemState`): a node is ready when it is
registered with the publications and subscriptions listed in its `ReadyCheck`.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import yaml

from mrs_executor.automaton import load_automaton
from mrs_synthesis.errors import FileError

from .procs import ProcessSpec

if TYPE_CHECKING:
    from mrs_sim_bridge.scenario import Scenario
    from mrs_synthesis.game import Game

    from .master import SystemState

# amcl-named localizer settings for the bridge's default noise (docs/navigation.md, "Navigation"),
# with a known start pose.
LOCALIZER_PARAMS = (
    ("laser_max_beams", 60), ("laser_sigma_hit", 0.1), ("update_min_d", 0.1),
    ("update_min_a", 0.2), ("odom_alpha1", 0.05), ("odom_alpha2", 0.05),
    ("odom_alpha3", 0.05), ("odom_alpha4", 0.05), ("initial_cov_xx", 0.01),
    ("initial_cov_yy", 0.01), ("initial_cov_aa", 0.01),
)

INFO_TOPIC = "/mission/info"
# Each robot's own tf topic (/R1/tf) in a simulated mission: the bridge publishes R1's
# odometry transform there too, and R1's localizer its map -> odom, so R1's navigator and
# executor listen to R1's transforms only instead of the whole team's /tf (a rospy node
# pays about 0.2 ms per /tf message: docs/missions.md, "Mission speed"). /tf keeps them all.
ROBOT_TF = "tf"
# ... and the navigator and executor take their simulated time from the robot's odometry
# transform there (`~time_source:=tf`) instead of /clock, whose 100 messages a simulated
# second cost a rospy process more than its transforms (docs/missions.md, "Mission speed")
ROBOT_TIME = "tf"
# [m] the navigators' arrival depth: deeper than an executor needs to sense a robot inside
# a region (mrs_executor.location: 0.05 m + 2 standard deviations of the localization,
# 4-7 cm on the missions), so a navigation ends after the sensed region has changed
ARRIVAL_MARGIN = 0.35


@dataclass(frozen=True)
class RobotPlan:
    """One robot of the mission: where it starts and what runs it."""
    name: str
    pose: tuple[float, float, float]   # (x, y, yaw) [m, m, rad]
    region: str                  # its start region ("" when in none)
    radius: float                # [m]
    automaton: str               # path of R.automaton.json
    mobile: bool                 # whether its automaton has regions
    sensors: tuple[str, ...] = ()      # its own sensor propositions


@dataclass(frozen=True)
class MissionConfig:
    """Everything the processes of a mission are planned from."""
    scenario: str                # path of the scenario file
    regions: str                 # path of the regions file (the navigators' ~regions)
    robots: tuple[RobotPlan, ...]      # in the spec's order
    bag: str                     # where rosbag writes
    real_time_factor: float = 3.0
    seed: int = 1
    policy: str = "halt"         # the executors' ~policy
    max_vel_x: float = 0.4       # [m/s] the navigators' speed limit
    record_particles: bool = False
    record_scans: bool = False
    executor_rate: float = 2.0   # [Hz] the executors' ~rate
    bridge_params: tuple[tuple[str, object], ...] = ()   # ((name, value), ...) more ~params of the bridge
    localizer: str = "cpp"       # the localizers' implementation, a key of LOCALIZERS


@dataclass(frozen=True)
class ReadyCheck:
    node: str
    publishes: tuple[str, ...] = ()
    subscribes: tuple[str, ...] = ()

    def missing(self, state: SystemState) -> list[str]:
        """What the master does not show yet (a list of short phrases)."""
        if self.node not in state.nodes():
            return [f"{self.node} is not registered"]
        out = [f"{self.node} does not publish {t}" for t in self.publishes
               if not state.publishes(self.node, t)]
        out += [f"{self.node} does not subscribe to {t}" for t in self.subscribes
                if not state.subscribes(self.node, t)]
        return out


@dataclass(frozen=True)
class PlannedProcess:
    spec: ProcessSpec
    ready: ReadyCheck | None = field(default=None)


def own_sensors(game: Game) -> list[str]:
    """The inputs of `game` that its robot's own sensors give: not another robot's
    (`R2.p`), not its location bits (`loc@k`)."""
    inputs = game.visible_inputs if game.visible_inputs is not None else game.inputs
    return [n for n in inputs if "." not in n and "@" not in n]


def robot_plans(games: Sequence[Game], scenario: Scenario,
                automata: Mapping[str, str]) -> tuple[RobotPlan, ...]:
    """A `RobotPlan` per game (robot of the spec), from the scenario's robots and the
    automata (robot -> path). Raises `FileError` naming the scenario when a robot of the
    spec has no start pose there, or a sensor of the spec is not a sensor of the scenario."""
    poses = {r.name: r for r in scenario.robots}
    problems: list[str] = []
    plans: list[RobotPlan] = []
    for game in games:
        robot = poses.get(game.name)
        if robot is None:
            problems.append(f"robot {game.name} of the specification has no entry under "
                            f"robots (robots: {', '.join(poses) or 'none'})")
            continue
        own = own_sensors(game)
        provided = {s.name for s in scenario.sensors_of(game.name)}
        missing = [n for n in own if n not in provided]
        if missing:
            problems.append(f"no sensor {', '.join(missing)} of robot {game.name} under "
                            f"sensors (its sensors: {', '.join(sorted(provided)) or 'none'})")
        x, y, yaw = robot.pose
        region = ""
        if scenario.regions is not None:
            region = scenario.regions.region_at(x, y) or ""
        path = automata[game.name]
        mobile = load_automaton(path, robot=game.name).mobile     # checked: FileError
        plans.append(RobotPlan(game.name, (x, y, yaw), region, robot.radius, path, mobile,
                               tuple(own)))
    if problems:
        raise FileError(scenario.path, "; ".join(problems))
    return tuple(plans)


def param(name: str, value: object) -> str:
    """A rosrun private parameter argument, `_name:=value` (YAML for lists and bools)."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(str(v) for v in value) + "]"
    elif isinstance(value, float):
        text = repr(value)
    else:
        text = str(value)
    return f"_{name}:={text}"


def bag_topics(robots: Sequence[RobotPlan], particles: bool = False,
               scans: bool = False) -> list[str]:
    """The topics the recorder records; ground truth last (its subscription starts the
    clock). Not /clock: `rosbag play --clock` publishes the clock from the record times,
    and a recorded /clock would be a second, interleaved one (time jumping back and
    forth). Laser scans (`scans`) and particle clouds (`particles`) only when asked for."""
    topics = [INFO_TOPIC, "/tf", "/tf_static", "/sim/events", "/map"]
    for r in robots:
        n = r.name
        topics += [f"/{n}/props", f"/{n}/status", f"/{n}/sensors", f"/{n}/odom",
                   f"/{n}/amcl_pose", f"/{n}/plan", f"/{n}/navigate/goal",
                   f"/{n}/navigate/result"]
        if scans:
            topics.append(f"/{n}/scan")
        if particles:
            topics.append(f"/{n}/particlecloud")
    topics += [f"/{r.name}/ground_truth" for r in robots]
    return topics


RECORDER_NODE = "/recorder"


def bridge(config: MissionConfig) -> PlannedProcess:
    gates = [f"/{r.name}/ground_truth" for r in config.robots]
    # time starts once the recorder is connected to each of these: ground truth, and the
    # bridge's tf, which the recorder can otherwise connect to seconds later
    recorded = ["/tf", "/tf_static", *gates]
    argv = ["rosrun", "mrs_sim_bridge", "sim_bridge", "__name:=sim_bridge",
            param("scenario", os.path.abspath(config.scenario)),
            param("real_time_factor", float(config.real_time_factor)),
            param("seed", config.seed), param("wait_for", recorded),
            param("wait_for_node", RECORDER_NODE), param("robot_tf_topic", ROBOT_TF),
            param("startup_status", [f"/{r.name}/status" for r in config.robots])]
    argv += [param(k, v) for k, v in config.bridge_params]
    spec = ProcessSpec("sim_bridge", tuple(argv), "bridge", node="/sim_bridge")
    return PlannedProcess(spec, ReadyCheck("/sim_bridge", publishes=("/clock", *gates)))


def localizer(config: MissionConfig, robot: RobotPlan, index: int,
              params: Sequence[tuple[str, Any]] = LOCALIZER_PARAMS,
              robot_tf: bool = False) -> PlannedProcess:
    """The localizer of `robot`, starting at its pose; `params`: its other ~params (by
    default the settings for the bridge's noise); `robot_tf`: it also publishes its
    map -> odom on the robot's own tf topic (`ROBOT_TF`)."""
    x, y, yaw = robot.pose
    node = f"/{robot.name}/localizer"
    argv = ["rosrun", "mrs_executor", LOCALIZERS[config.localizer], f"__ns:=/{robot.name}",
            "__name:=localizer",
            param("initial_pose_x", float(x)), param("initial_pose_y", float(y)),
            param("initial_pose_a", float(yaw)), param("seed", config.seed + index)]
    argv += [param(k, v) for k, v in params]
    if robot_tf:
        argv.append(param("robot_tf_topic", ROBOT_TF))
    spec = ProcessSpec(f"{robot.name}_localizer", tuple(argv), "localizer", robot.name, node)
    return PlannedProcess(spec, ReadyCheck(node, publishes=(f"/{robot.name}/amcl_pose",),
                                           subscribes=(f"/{robot.name}/scan",)))


def navigator(config: MissionConfig, robot: RobotPlan, robot_tf: bool = False) -> PlannedProcess:
    """The navigator of `robot`; `robot_tf`: it reads tf from the robot's own topic, and
    its time from the odometry there (`ROBOT_TIME`)."""
    node = f"/{robot.name}/navigator"
    argv = ["rosrun", "mrs_executor", "navigator", f"__ns:=/{robot.name}", "__name:=navigator",
            param("regions", os.path.abspath(config.regions)),
            param("robot_radius", float(robot.radius)),
            param("max_vel_x", float(config.max_vel_x)),
            param("arrival_margin", ARRIVAL_MARGIN)]
    if robot_tf:
        argv += [param("tf_topic", ROBOT_TF), param("time_source", ROBOT_TIME)]
    spec = ProcessSpec(f"{robot.name}_navigator", tuple(argv), "navigator", robot.name, node)
    return PlannedProcess(spec, ReadyCheck(node, subscribes=(f"/{robot.name}/navigate/goal",)))


def executor(config: MissionConfig, robot: RobotPlan, robot_tf: bool = False) -> PlannedProcess:
    """The executor of `robot`; `robot_tf`: it reads tf from the robot's own topic, and
    its time from the odometry there (`ROBOT_TIME`)."""
    node = f"/{robot.name}/executor"
    argv = ["rosrun", "mrs_executor", "executor", f"__ns:=/{robot.name}", "__name:=executor",
            param("robot", robot.name), param("automaton", os.path.abspath(robot.automaton)),
            param("policy", config.policy), param("rate", float(config.executor_rate)),
            param("robots", [r.name for r in config.robots])]
    if config.regions:
        argv.append(param("regions", os.path.abspath(config.regions)))
    if robot.sensors:
        argv.append(param("sensors", list(robot.sensors)))
    if robot.mobile and robot.region:
        argv.append(param("region", robot.region))
    if robot_tf:
        argv += [param("tf_topic", ROBOT_TF), param("time_source", ROBOT_TIME)]
    spec = ProcessSpec(f"{robot.name}_executor", tuple(argv), "executor", robot.name, node)
    sensors = (f"/{robot.name}/sensors",) if robot.sensors else ()
    return PlannedProcess(spec, ReadyCheck(node, publishes=(f"/{robot.name}/props",
                                                            f"/{robot.name}/status"),
                                           subscribes=sensors))


def recorder_process(bag: str, topics: Sequence[str], gates: Sequence[str]) -> PlannedProcess:
    """The recorder, `mrs_mission record` (rosbag record's bag, on one thread; docs/
    missions.md, "The recorder"), writing `topics` to `bag`; ready once it subscribes to
    each of `gates`."""
    argv = ["rosrun", "mrs_mission", "record", f"__name:={RECORDER_NODE[1:]}", "-O",
            os.path.abspath(bag), *topics]
    spec = ProcessSpec("recorder", tuple(argv), "recorder", node=RECORDER_NODE,
                       stop_timeout=20.0)
    return PlannedProcess(spec, ReadyCheck(RECORDER_NODE, subscribes=tuple(gates)))


def recorder(config: MissionConfig) -> PlannedProcess:
    topics = bag_topics(config.robots, config.record_particles, config.record_scans)
    return recorder_process(config.bag, topics, [f"/{r.name}/ground_truth" for r in config.robots])


def plan_nodes(config: MissionConfig) -> list[PlannedProcess]:
    """The bridge, then per robot a localizer, a navigator and an executor (start order),
    each robot's on its own tf topic (`ROBOT_TF`)."""
    out = [bridge(config)]
    for i, robot in enumerate(config.robots):
        out.append(localizer(config, robot, i, robot_tf=True))
    out += [navigator(config, r, robot_tf=True) for r in config.robots]
    out += [executor(config, r, robot_tf=True) for r in config.robots]
    return out


# run_mission --localizer: the mrs_executor node of each implementation (the same topics,
# parameters and answers to bad data; docs/navigation.md, "The C++ localizer")
LOCALIZERS = {"python": "localizer", "cpp": "localizer_cpp"}


def default_localizer(processes_per_robot: int) -> str:
    """run_mission's localizer without --localizer: the C++ one, but the Python one in a
    robot's one process (`--processes-per-robot 1` runs all three parts in Python)."""
    return "python" if processes_per_robot == 1 else "cpp"


ROBOT_PARTS = ("localizer", "navigator", "executor")
# run_mission --processes-per-robot N: the parts that share one process
MERGED_PARTS = {3: (), 2: ("navigator", "executor"), 1: ROBOT_PARTS}


def processes_per_robot(planned: list[PlannedProcess], n: int) -> list[PlannedProcess]:
    """`planned` with each robot's nodes in `n` processes (`run_mission
    --processes-per-robot N`): 3, a process per node, as planned; 2, the navigator and
    the executor in one and the localizer on its own; 1, all three in one."""
    if n not in MERGED_PARTS:
        raise ValueError(f"processes per robot: {n}; choose from 1, 2, 3")
    if not MERGED_PARTS[n]:
        return list(planned)
    return one_process_per_robot(planned, MERGED_PARTS[n])


def one_process_per_robot(planned: list[PlannedProcess],
                          merged: tuple[str, ...] = ROBOT_PARTS) -> list[PlannedProcess]:
    """`planned` with the `merged` nodes of each robot (its localizer, navigator and
    executor by default) in one `mrs_executor robot` process: the same parameters, as a
    sub-dictionary per part, and the same remappings, which are the process's (so the
    parts of one robot must not remap one name two ways); the other processes unchanged.
    The robot's process takes the place of the first of its parts."""
    parts: dict[str, dict[str, PlannedProcess]] = {}
    for p in planned:
        if p.spec.stage in merged:
            parts.setdefault(p.spec.robot, {})[p.spec.stage] = p
    out = []
    for p in planned:
        if p.spec.stage not in merged:
            out.append(p)
        elif p is next(iter(parts[p.spec.robot].values())):
            out.append(_robot_process(p.spec.robot, parts[p.spec.robot]))
    return out


def _robot_process(robot: str, parts: dict[str, PlannedProcess]) -> PlannedProcess:
    params: dict[str, dict[str, Any]] = {}
    remaps: dict[str, str] = {}
    publishes: list[str] = []
    subscribes: list[str] = []
    for stage, p in parts.items():
        if p.spec.argv[2] != stage:      # e.g. localizer_cpp: not a part of the robot node
            raise ValueError(f"{robot}: {p.spec.argv[2]} cannot run in the robot's one "
                             f"process, only mrs_executor's {stage}")
        params[stage] = {}
        for arg in p.spec.argv[3:]:            # after rosrun PKG NODE
            name, _, value = arg.partition(":=")
            if name.startswith("__"):
                continue
            if name.startswith("_"):
                params[stage][name[1:]] = yaml.safe_load(value)
            elif remaps.setdefault(name, value) != value:
                raise ValueError(f"{robot}: {name} is remapped to {remaps[name]} and to {value}")
        if p.ready is not None:
            publishes += p.ready.publishes
            subscribes += p.ready.subscribes
    node = f"/{robot}/robot"
    argv = ["rosrun", "mrs_executor", "robot", f"__ns:=/{robot}", "__name:=robot",
            *(f"{k}:={v}" for k, v in remaps.items()),
            *(f"_{stage}:={json.dumps(values, separators=(',', ':'))}"
              for stage, values in params.items())]
    spec = ProcessSpec(f"{robot}_robot", tuple(argv), "navigator", robot, node)
    return PlannedProcess(spec, ReadyCheck(node, tuple(dict.fromkeys(publishes)),
                                           tuple(dict.fromkeys(subscribes))))
