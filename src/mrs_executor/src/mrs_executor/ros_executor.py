"""Node `executor`: runs one robot's automaton (the paper's Algorithms 1 and 2).

    rosrun mrs_executor executor __ns:=R1 _automaton:=out/R1.automaton.json

The core is `mrs_executor.runtime`; this binding feeds it the inputs and carries out its
commands. Its own names are relative, resolved in the node's namespace (/R1 above), so
`__ns:=` and remapping (`props:=/x`) work; another robot Rk's props are its sibling's,
`<parent namespace>/Rk/props` (/Rk/props for an executor in /R), remappable by that name.

Subscribes:
  sensors      mrs_msgs/Propositions  R's own sensors (inputs without a dot)
  ../Rk/props  mrs_msgs/Propositions  for inputs `Rk.p`: p's value, or when p is not among
                                      the names (an executor lists all its actions) and
                                      the message has a region, whether that region is p
                                      (for a mobile R: only when p is one of R's regions);
                                      under fast/slow semantics `Rk.p` is whether Rk may be
                                      in p (its region or its target_region is p) and
                                      `Rk.p@in` whether it certainly is (both are p)
  amcl_pose    geometry_msgs/PoseWithCovarianceStamped  fast/slow: the position's standard
                                      deviation, for the sensed region
tf: fast/slow robots read map -> R/base_link at ~location_rate: the sensed region and
  whether R is inside it (`mrs_executor.location`, the regions of ~regions), inputs of
  the automaton; with ~navigation:=move_base, the robot's pose when a goal is chosen.
  From /tf, or from ~tf_topic (run_mission gives `tf`: the robot's own) and /tf_static.
Publishes:
  props        mrs_msgs/Propositions  latched: R's actions (not the auxiliary outputs),
                                      region and state id; all actions false and state -1
                                      before the initial state (nothing runs yet)
  status       mrs_msgs/ExecutorStatus latched, on every change and at ~rate
  (no cmd_vel: the robot is stopped by cancelling its navigation goal, and the navigation
  server stops it; one publisher per velocity topic, the server's)
Action client (~navigation):
  navigate     mrs_msgs/NavigateAction  goal.region = the next state's region (the default)
  move_base    move_base_msgs/MoveBaseAction  with ~navigation:=move_base: a pose in the
               region, the point our navigator would drive to for it (`navigation.goals.
               pose_goal` on the map of ~regions, from the robot's pose on tf), facing
               away from the robot; SUCCEEDED is arrival, any other end a failure
Params:
  ~robot (str, the namespace's last name; required in the root namespace)
  ~automaton (str, required): path of R.automaton.json
  ~policy (str, "halt")       halt | wait | resync, on invalid input
  ~lookup (str, "indexed")    indexed | scan (the paper's scan, for comparison)
  ~rate (float, 2.0) [Hz]     steady stepping and re-publishing rate
  ~stale_timeout (float, 0) [s]  an input older than this counts as missing; 0: never
  ~region (str, "")           R's region at start; "" when unknown (then it navigates to
                              the initial state's region first)
  ~nav_retries (int, 1)       failed navigations retried before halting
  ~actions (dict, {})         action bindings, see `mrs_executor.handlers`
  ~wait_for_subscribers (int, 0)  start once /R/props has this many subscribers (other
                              robots, a recorder), so that a run is recorded from its start
  ~robots (list, [])          the team, to check `Rk.p` inputs; [] for no check
  ~sensors (list, [])         R's sensor names, to check inputs; [] for no check
  ~regions (str, "")          fast/slow: the regions file (`NAME.regions.yaml`); required
                              for a fast/slow automaton of a robot that moves
  ~location_rate (float, 20.0) [Hz]  fast/slow: how often the sensed region is updated
  ~enter_margin (float, 0.05), ~exit_margin (float, 0.02) [m], ~sigmas (float, 2.0):
                              fast/slow: inside a region means deeper than the margin plus
                              sigmas x the position std (`mrs_executor.location`)
  ~global_frame (str, "map"), ~base_frame (str, "R/base_link"), ~odom_frame (str,
                              "R/odom"): the pose is the latest odometry under the
                              latest map -> odom (`ros_nav_common.robot_transform`)
  ~tf_topic (str, "/tf")
  ~time_source (str, "clock")  clock | tf: under /use_sim_time, the process's time from
                              the stamps of ~base_frame's odometry transform on ~tf_topic
                              instead of /clock (mrs_executor.ros_clock.follow_tf)
  ~navigation (str, "navigate")  navigate | move_base: the action the robot is driven by
  ~robot_radius (0.105 m), ~footprint_padding (0.03 m), ~region_margin (0.4 m),
  ~keep_to_regions (true): move_base only, as the navigator's parameters of the same
                              names; they choose the pose goal of a region (~regions
                              is then required: its polygons and its map)
  Each other ~param given is warned about once at start-up, naming the nearest known one.
A bad parameter is one line on rosout (`executor: ~rate: must be > 0, got 0`) and exit
status 2 at start-up. Bad data never crashes the node: a malformed automaton leaves it
HALTED with the error on /R/status; a malformed message (names and values of different
lengths, a name twice, another robot's name in its `robot` field) or a non-finite
covariance is rejected and counted, the count and the problem on /R/status until a good one
comes, and the robot goes on with the last good data (which goes stale after
~stale_timeout, if set). Any other exception is a bug: it is logged with its traceback
(logfatal), the robot is stopped as on a halt (its navigation goal cancelled) and the node
stays HALTED with `internal error: Type: message` on /R/status.
"""

from __future__ import annotations

import collections
import functools
import threading
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import actionlib
import numpy as np
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal

from mrs_msgs.msg import ExecutorStatus, NavigateAction, NavigateGoal, NavigateResult, Propositions
from mrs_synthesis.errors import MrsError
from mrs_synthesis.maps.occupancy import load_map
from mrs_synthesis.maps.regions import load_regions
from mrs_synthesis.node_edge import (
    ParamError,
    bug_text,
    mentioned,
    param,
    param_names,
    parameter_warnings,
    read_params,
    run_node,
)

from . import ros_clock
from .automaton import CERTAIN, Automaton, load_automaton
from .handlers import BindingError, Dispatcher, parse_bindings
from .location import RegionSensor, SensorConfig
from .names import robot_of_namespace, sibling_topic
from .navigation import NavigationError
from .navigation.costmap import Costmap
from .navigation.goals import pose_goal
from .navigation.pose2d import quaternion_from_yaw, yaw_from_quaternion
from .ros_handlers import make_bindings
from .ros_nav_common import TF_ERRORS, TIME_SOURCES, robot_transform, shared_tf_buffer, time_from
from .runtime import LOOKUPS, POLICIES, Execute, Navigate, Phase, Runtime, Stop, message_problem

REASONS = {getattr(NavigateResult, k): k for k in
           ("SUCCEEDED", "NO_PATH", "BLOCKED", "LOCALIZATION_LOST", "PREEMPTED", "INVALID_GOAL")}
GOAL_STATES = {getattr(GoalStatus, k): k for k in
               ("PENDING", "ACTIVE", "PREEMPTED", "SUCCEEDED", "ABORTED", "REJECTED",
                "PREEMPTING", "RECALLING", "RECALLED", "LOST")}
NAVIGATIONS = ("navigate", "move_base")


NODE = "executor"


@dataclass(frozen=True)
class Config:
    robot: str = ""                   # default: the namespace's last name (`read_config`)
    automaton: str = param("", required="the path of the robot's automaton file")
    policy: str = param("halt", choices=POLICIES)
    lookup: str = param("indexed", choices=LOOKUPS)
    rate: float = param(2.0, above=0)                       # [Hz]
    stale_timeout: float = param(0.0, at_least=0)           # [s]; 0: never
    region: str = ""
    nav_retries: int = param(1, at_least=0)
    actions: Any = None               # checked by `handlers.parse_bindings`
    robots: tuple[str, ...] = ()
    sensors: tuple[str, ...] = ()
    wait_for_subscribers: int = param(0, at_least=0)
    regions: str = ""
    location_rate: float = param(20.0, above=0)             # [Hz]
    enter_margin: float = param(0.05, at_least=0)           # [m]
    exit_margin: float = param(0.02, at_least=0)            # [m]
    sigmas: float = param(2.0, at_least=0)
    global_frame: str = "map"
    base_frame: str = ""              # default: "<robot>/base_link"
    odom_frame: str = ""              # default: "<robot>/odom"
    tf_topic: str = "/tf"             # where the robot's transforms come from
    time_source: str = param("clock", choices=TIME_SOURCES)   # /clock, or the odometry on tf_topic
    navigation: str = param("navigate", choices=NAVIGATIONS)
    robot_radius: float = param(0.105, at_least=0)          # [m]
    footprint_padding: float = param(0.03, at_least=0)      # [m]
    region_margin: float = param(0.4, at_least=0)           # [m]
    keep_to_regions: bool = True


def default_robot() -> str:
    """~robot's default: the last name of the node's namespace (R1 in /R1), "" in /."""
    return robot_of_namespace(rospy.get_namespace())


def peer_topic(owner: str) -> str:
    """Robot `owner`'s props topic: its namespace is a sibling of this node's
    (/R2/props for an executor in /R1; /team/R2/props for one in /team/R1)."""
    return sibling_topic(rospy.get_namespace(), owner, "props")


def read_config(given: Mapping[str, Any], robot: str) -> Config:
    """Every ~param (`given`: the node's private parameters), read once and checked;
    `robot` is ~robot's default. ParamError naming the first bad one."""
    config = read_params(Config, given, NODE, defaults={"robot": robot})
    if not config.robot:
        raise ParamError("robot", "required in the root namespace (the robot's name, e.g. R1; "
                         "or start it in the robot's namespace, __ns:=R1)", NODE)
    if not config.base_frame:
        config = replace(config, base_frame=f"{config.robot}/base_link")
    if not config.odom_frame:
        config = replace(config, odom_frame=f"{config.robot}/odom")
    return config


def as_param_error(exc: ValueError, names: Iterable[str]) -> ParamError:
    """A core's ValueError about parameters (`names`) as the ParamError naming the one its
    message mentions first."""
    return ParamError(mentioned(str(exc), {n: n for n in names}), str(exc), NODE)


def boundary(method: Callable[..., None]) -> Callable[..., None]:
    """A callback's error boundary: an exception that is not the project's is a bug
    (`ExecutorNode.bug`), logged with its traceback; the robot is stopped."""
    @functools.wraps(method)
    def guarded(self: ExecutorNode, *args: Any) -> None:
        try:
            method(self, *args)
        except MrsError as exc:
            self.fail("error", str(exc))
        except Exception as exc:   # noqa: BLE001 (the boundary: a bug, logged and reported)
            self.bug(exc)
    return guarded


class ExecutorNode:
    """Wires one Runtime to ROS. Every call into the runtime holds `lock`."""

    def __init__(self, config: Config, automaton: Automaton) -> None:
        self.config = config
        self.automaton = automaton
        self.lock = threading.RLock()
        try:
            self.runtime = Runtime(automaton, config.policy, config.lookup,
                                   config.stale_timeout or None, config.region or None,
                                   config.nav_retries)
        except ValueError as exc:      # a start region that is not one of the automaton's
            raise as_param_error(exc, ("region", "policy", "lookup")) from None
        self.dispatcher = Dispatcher(make_bindings(parse_bindings(config.actions, automaton.actions)))
        self.props_pub = rospy.Publisher("props", Propositions, queue_size=20, latch=True)
        self.status_pub = rospy.Publisher("status", ExecutorStatus, queue_size=20, latch=True)
        self.nav = None
        move_base = config.navigation == "move_base"
        if automaton.mobile:
            action = MoveBaseAction if move_base else NavigateAction
            self.nav = actionlib.SimpleActionClient(config.navigation, action)
        self.sensor = None
        self.region_map = None
        self.costmap = None        # move_base: where a region's pose goal is chosen
        if automaton.sensed or (move_base and automaton.mobile):
            if not config.regions:
                why = "a fast/slow automaton of a robot that moves" if automaton.sensed else \
                    "~navigation:=move_base (a region's pose goal is chosen on its map)"
                raise ParamError("regions", f"required for {why} (the regions file, "
                                 f"NAME.regions.yaml)", NODE)
            self.region_map = load_regions(config.regions)
            if self.region_map.names != list(automaton.regions):
                raise ParamError("regions", f"{config.regions} has the regions "
                                 f"{', '.join(self.region_map.names)}, the automaton "
                                 f"{', '.join(automaton.regions)}", NODE)
            self.tf_buffer = shared_tf_buffer(config.tf_topic)
        time_from(config.time_source, config.tf_topic, config.base_frame, NODE)
        if automaton.sensed:
            try:
                margins = SensorConfig(config.enter_margin, config.exit_margin, config.sigmas)
            except ValueError as exc:  # exit_margin above enter_margin
                raise as_param_error(exc, ("enter_margin", "exit_margin", "sigmas")) from None
            self.sensor = RegionSensor(self.region_map.regions, margins)
            self._std = 0.0
        if move_base and automaton.mobile:
            inscribed = config.robot_radius + config.footprint_padding
            self.costmap = Costmap(load_map(self.region_map.map_path), inscribed, inscribed)
        self._nav_seq = 0
        self._started = False      # steps begin once start() has waited for what it must
        self._data_errors = {}     # topic -> problem with its last message
        self._rejected = collections.Counter()   # topic -> messages rejected so far
        self._last_props = None
        self._last_status = None
        self._sensor_inputs = [n for n in automaton.inputs if "." not in n]
        self._peer_inputs = {}     # robot -> [(input name, proposition)]
        for name in automaton.inputs:
            if "." in name:
                owner, prop = name.split(".", 1)
                self._peer_inputs.setdefault(owner, []).append((name, prop))

    def start(self):
        """Wait for the navigation server (mobile robots), then subscribe and run."""
        self.publish(force=True)
        if self._sensor_inputs:
            rospy.Subscriber("sensors", Propositions, self._on_sensors, queue_size=50)
        for owner in self._peer_inputs:
            rospy.Subscriber(peer_topic(owner), Propositions, self._on_peer,
                             callback_args=owner, queue_size=50)
        if self.sensor is not None:
            rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, self._on_amcl_pose,
                             queue_size=5)
            ros_clock.timer(1.0 / self.config.location_rate, self._on_location)
        if self.nav is not None:
            self._wait_for_navigation()
        while not rospy.is_shutdown() and \
                self.props_pub.get_num_connections() < self.config.wait_for_subscribers:
            rospy.sleep(0.05)
        ros_clock.timer(1.0 / self.config.rate, self._on_tick)
        with self.lock:
            self._started = True     # inputs were recorded meanwhile; now they are stepped on
            self._guarded(lambda: self.runtime.step(rospy.get_time(), "start"))

    def _wait_for_navigation(self):
        name = rospy.resolve_name(self.config.navigation)
        while not rospy.is_shutdown() and not self.nav.wait_for_server(rospy.Duration(1.0)):
            with self.lock:
                self._data_errors["navigate"] = f"waiting for the navigation action server {name}"
                self.publish(force=True)
        with self.lock:
            self._data_errors.pop("navigate", None)

    # -- callbacks: convert and forward ---------------------------------------------------

    @boundary
    def _on_sensors(self, msg):
        values = self._message_values(msg, rospy.resolve_name("sensors"), self._sensor_inputs,
                                      self.config.robot)
        if values is not None:
            self._observe({n: values[n] for n in self._sensor_inputs if n in values})

    @boundary
    def _on_peer(self, msg, owner):
        pairs = self._peer_inputs[owner]
        values = self._message_values(msg, rospy.resolve_name(peer_topic(owner)),
                                      [n for n, _ in pairs], owner)
        if values is None:
            return
        seen = {}
        target = msg.target_region or msg.region
        for name, prop in pairs:
            if prop in values:
                seen[name] = values[prop]
            elif prop.endswith(CERTAIN):           # fast/slow: Rk is certainly in the region
                region = prop[:-len(CERTAIN)]
                seen[name] = msg.region == region and target == region
            elif self.automaton.sensed and msg.region:   # fast/slow: Rk may be in the region
                seen[name] = prop in (msg.region, target)
            elif msg.region and (not self.automaton.mobile or prop in self.automaton.regions):
                seen[name] = msg.region == prop    # a location proposition Rk.Region
        self._observe(seen)

    def _message_values(self, msg, topic, names, owner=None):
        """{name: value} of a Propositions message, or None when it is malformed or claims
        another robot than the topic's: then it is rejected and counted, the problem is on
        the status until a good message comes, and the inputs keep their last good values
        (a source that stops sending good ones goes stale, `~stale_timeout`)."""
        problem = message_problem(msg.names, msg.values, msg.robot, owner)
        with self.lock:
            if problem is None:
                self._data_errors.pop(topic, None)
                return dict(zip(msg.names, msg.values))
            self._rejected[topic] += 1
            self._data_errors[topic] = (f"rejected {self._rejected[topic]} message(s) on {topic}, "
                                        f"the last: {problem}")
            rospy.logwarn("%s", self._data_errors[topic])
            self.publish(force=True)
        return None

    def _observe(self, values):
        with self.lock:
            now = rospy.get_time()
            changed = [f"{n}={'true' if v else 'false'}" for n, v in values.items()
                       if self.runtime.observe(n, v, now)]
            if changed and self._started:
                self._guarded(lambda: self.runtime.step(now, "input " + ", ".join(changed)))

    @boundary
    def _on_amcl_pose(self, msg):
        topic = rospy.resolve_name("amcl_pose")
        cov = np.asarray(msg.pose.covariance, dtype=float)
        c = cov.reshape(6, 6)[:2, :2] if cov.size == 36 else np.full((2, 2), np.nan)
        std = float(np.sqrt(max(np.trace(c) / 2.0, 0.0))) if np.all(np.isfinite(c)) else np.nan
        with self.lock:
            if np.isfinite(std):
                self._std = std
                self._data_errors.pop(topic, None)
                return
            self._rejected[topic] += 1      # the region is sensed with the last good uncertainty
            self._data_errors[topic] = (f"rejected {self._rejected[topic]} message(s) on {topic}, "
                                        "the last: a non-finite covariance")
            self.publish(force=True)

    @boundary
    def _on_location(self, _event):
        c = self.config
        try:
            tf = robot_transform(self.tf_buffer, c.global_frame, c.base_frame, c.odom_frame)
        except TF_ERRORS:
            return      # no pose yet: the region stays missing (WAITING) or as it was
        t = tf.transform.translation
        region, inside = self.sensor.update(t.x, t.y, self._std)
        if region is None:
            return
        with self.lock:
            now = rospy.get_time()
            if self.runtime.observe_location(region, inside, now) and self._started:
                what = f"region {region}" + ("" if inside else " (leaving)")
                self._guarded(lambda: self.runtime.step(now, "sensed " + what))

    @boundary
    def _on_tick(self, _event):
        with self.lock:
            self._guarded(lambda: self.runtime.tick(rospy.get_time()))
            self.publish(force=True)

    def _on_nav_done(self, seq, state, result):
        # actionlib calls this holding its goal-list lock, which send_goal takes too: hand
        # over to another thread, or a goal sent under our lock meanwhile would deadlock.
        text = self.nav.get_goal_status_text()
        threading.Thread(target=self._nav_done, args=(seq, state, result, text),
                         daemon=True).start()

    @boundary
    def _nav_done(self, seq, state, result, text=""):
        # SimpleActionClient marks its goal DONE only after done_cb has returned; a goal
        # sent before that (here, for the next state) would be marked DONE with it and never
        # report its own end, leaving the robot NAVIGATING for good. Let actionlib finish.
        deadline = time.monotonic() + 0.5
        while self.nav.simple_state != actionlib.SimpleGoalState.DONE and \
                time.monotonic() < deadline:
            time.sleep(0.001)
        with self.lock:
            if seq != self._nav_seq:
                return   # a goal we cancelled or replaced
            if self.config.navigation == "move_base":     # its result carries nothing
                ok = state == GoalStatus.SUCCEEDED
                why = f"move_base goal {GOAL_STATES.get(state, state)}" + \
                    (f": {text}" if text else "")
            elif result is not None:
                ok = state == GoalStatus.SUCCEEDED and result.success
                why = f"{REASONS.get(result.reason, result.reason)}: {result.message}"
            else:
                ok = False
                why = f"goal {GOAL_STATES.get(state, state)} without a result"
            self._guarded(lambda: self.runtime.navigation_done(ok, why, rospy.get_time()))

    @boundary
    def _on_actions_done(self, ok, message):
        with self.lock:
            self._guarded(lambda: self.runtime.actions_done(ok, message, rospy.get_time()))

    # -- commands -------------------------------------------------------------------------

    def _guarded(self, call: Callable[[], list]) -> None:
        """Run a runtime call and its commands: the runtime's error boundary. A project
        error halts the robot with the message; anything else is a bug (`bug`)."""
        try:
            self._run(call())
        except MrsError as exc:
            self.fail("error", str(exc))
        except Exception as exc:   # a bug: logged with its traceback, the robot stopped
            self.bug(exc)
        self.publish()

    def fail(self, key: str, error: str) -> None:
        """A project error met while running: log it, then `halt`."""
        rospy.logerr("executor %s: %s", self.config.robot, error)
        self.halt(key, error)

    def bug(self, exc: Exception) -> None:
        """An exception that is not the project's: log it with its traceback (logfatal),
        then `halt` with `internal error: Type: message`."""
        rospy.logfatal(bug_text(f"executor {self.config.robot}", exc))
        self.halt("internal", f"internal error: {type(exc).__name__}: {exc}")

    def halt(self, key: str, error: str) -> None:
        """HALTED for good with `error` on the status (under `key` of the node's errors),
        the robot stopped as a halt of the runtime stops it (its navigation cancelled)."""
        with self.lock:
            self.runtime.phase = Phase.HALTED
            self._data_errors[key] = error
            self._stop()
            self.publish(force=True)

    def _run(self, commands):
        for cmd in commands:
            if isinstance(cmd, Navigate):
                self._navigate(cmd.region)
            elif isinstance(cmd, Stop):
                rospy.loginfo("executor %s: stop: %s", self.config.robot, cmd.reason)
                self._stop()
            elif isinstance(cmd, Execute):
                # the new state's actions go out before any bound handler is called; the
                # status says ACTING only while a bound action has still to answer (else
                # the transition ends at once, and the status after it is the next one)
                self.publish(status=self.dispatcher.waits_for(cmd.changed))
                self.dispatcher.execute(cmd.changed, self._on_actions_done)
            else:
                raise TypeError(f"unknown command {cmd!r}")

    def _navigate(self, region):
        self._nav_seq += 1
        seq = self._nav_seq
        if self.costmap is None:
            goal = NavigateGoal(region=region)
        else:
            try:
                goal = self._move_base_goal(region)
            except NavigationError as exc:       # no pose yet, region unreachable
                threading.Thread(target=self._nav_done, daemon=True, args=(
                    seq, GoalStatus.REJECTED, None, f"no goal in {region}: {exc}")).start()
                return
        self.nav.send_goal(goal, done_cb=lambda state, result: self._on_nav_done(seq, state, result))

    def _move_base_goal(self, region):
        """A MoveBaseGoal in `region`: the navigator's point for it (`goals.pose_goal`)."""
        c = self.config
        try:
            tf = robot_transform(self.tf_buffer, c.global_frame, c.base_frame, c.odom_frame)
        except TF_ERRORS as exc:
            raise NavigationError(f"no pose of the robot ({c.global_frame} -> {c.base_frame}: "
                                  f"{exc})") from None
        t, q = tf.transform.translation, tf.transform.rotation
        here = (t.x, t.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        x, y, yaw = pose_goal(self.costmap, self.region_map, region, here, c.region_margin,
                              c.keep_to_regions)
        goal = MoveBaseGoal()
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.header.frame_id = c.global_frame
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
        o = goal.target_pose.pose.orientation
        o.x, o.y, o.z, o.w = quaternion_from_yaw(yaw)
        rospy.loginfo("executor %s: %s -> move_base goal (%.2f, %.2f, %.2f)", c.robot, region,
                      x, y, yaw)
        return goal

    def _stop(self):
        """Stop the robot through its navigation: cancel the goal, the server stops it."""
        self._nav_seq += 1
        if self.nav is not None:
            self.nav.cancel_all_goals()

    # -- output -------------------------------------------------------------------------

    def publish(self, force=False, status=True):
        """Publish /R/props and, with `status`, /R/status when they changed (or `force`)."""
        p = self.runtime.props()
        props = (tuple(p.actions.items()), p.region, p.state, p.inside, p.goto)
        if force or props != self._last_props:
            msg = Propositions(robot=self.config.robot, names=list(p.actions),
                               values=list(p.actions.values()), region=p.region, state=p.state,
                               inside=p.inside, target_region=p.goto)
            msg.header.stamp = rospy.Time.now()
            self.props_pub.publish(msg)
            self._last_props = props
        if not status:
            return
        current = self.runtime.status()
        key = (current, tuple(sorted(self._data_errors.items())))
        if force or key != self._last_status:
            self.status_pub.publish(status_msg(self.config.robot, current, self._data_errors))
            self._last_status = key


def status_msg(robot, status, data_errors=None):
    """mrs_msgs/ExecutorStatus of a runtime Status (plus the node's data errors)."""
    msg = ExecutorStatus(robot=robot, phase=int(status.phase), state=status.state,
                         goal=status.goal, region=status.region, from_state=status.from_state,
                         to_state=status.to_state, trigger=status.trigger,
                         input_names=[n for n, _ in status.inputs],
                         input_values=[v for _, v in status.inputs],
                         waiting_for=list(status.waiting_for),
                         target_region=status.target_region,
                         assumption=status.assumption,
                         assumption_location=status.assumption_location)
    errors = [status.error] if status.error else []
    errors += [e for _, e in sorted((data_errors or {}).items())]
    msg.error = "; ".join(errors)
    msg.header.stamp = rospy.Time.now()
    return msg


def halted_forever(robot, error):
    """Publish a HALTED status with `error`, then spin (bad set-up: no goal was sent, so
    there is nothing to cancel)."""
    rospy.logerr("executor %s: %s", robot, error)
    status_pub = rospy.Publisher("status", ExecutorStatus, queue_size=1, latch=True)
    msg = ExecutorStatus(robot=robot, phase=ExecutorStatus.HALTED, state=-1, goal=-1,
                         from_state=-1, to_state=-1, error=error)
    while not rospy.is_shutdown():
        msg.header.stamp = rospy.Time.now()
        status_pub.publish(msg)
        try:
            rospy.sleep(1.0)
        except rospy.ROSInterruptException:
            return


def build(given: dict[str, Any]) -> ExecutorNode | None:
    """The executor of the private parameters `given` (rospy.get_param("~")), started;
    `ParamError` or `BindingError` for a bad parameter (fatal at start-up). A bad file
    (the automaton, the regions) or a bug leaves it HALTED with the reason on its status
    (published from a thread of its own) and gives None. `main` and the one-process
    `robot` node call it."""
    for line in parameter_warnings(NODE, given, param_names(Config)):
        rospy.logwarn(line)
    config = read_config(given, default_robot())
    robot = config.robot
    if rospy.get_namespace() == "/":
        rospy.logwarn("executor %s: running in the root namespace, so its topics are /props, "
                      "/status, ...; start it in the robot's namespace (__ns:=%s)", robot, robot)
    try:
        automaton = load_automaton(config.automaton, robot=robot,
                                   robots=config.robots or None, sensors=config.sensors or None)
        node = ExecutorNode(config, automaton)
    except (ParamError, BindingError):   # ~actions, ~regions, ~region
        raise
    except MrsError as exc:         # bad data (the automaton, the regions file): on the status
        start_halted(robot, str(exc))
        return None
    except Exception as exc:        # a bug: logged with its traceback, and on the status
        rospy.logfatal(bug_text(f"executor {robot}", exc))
        start_halted(robot, f"internal error: {type(exc).__name__}: {exc}")
        return None
    rospy.loginfo("executor %s: %d states, inputs %s, policy %s", robot, len(automaton.states),
                  ", ".join(automaton.inputs) or "none", config.policy)
    node.start()
    return node


def start_halted(robot: str, error: str) -> None:
    """`halted_forever` in a thread of its own (the node goes on spinning)."""
    threading.Thread(target=halted_forever, args=(robot, error), daemon=True).start()


def main() -> None:
    run_node(rospy, NODE, "mrs_executor", build, fatal=(ParamError, BindingError))
