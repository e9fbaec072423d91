"""Node `navigator`: the `navigate` and `move_base` action servers of one robot, the
stand-in for move_base (`rosrun mrs_executor navigator __ns:=R1 _regions:=maps/home.regions.yaml`).
Every name is relative (resolved in the node's namespace), so `__ns:=` and remapping work.

Action servers (one goal at a time between them: a goal on one preempts a goal on the
other, and takes over from the robot's current velocity):
  navigate (mrs_msgs/NavigateAction)  goal: a region name, or a pose in the map frame;
      feedback: distance remaining along the plan and the current pose; result: success
      or the reason (NO_PATH, BLOCKED, LOCALIZATION_LOST, PREEMPTED, INVALID_GOAL). A cancel
      preempts the current goal and stops the robot; a new goal preempts it and takes
      over from the robot's current velocity (re-targeting without a stop).
  move_base (move_base_msgs/MoveBaseAction)  goal: target_pose (a PoseStamped, in the map
      frame or any frame tf relates to it); feedback: base_position; the same navigation
      as a pose goal of `navigate`, its outcome as actionlib states: SUCCEEDED, PREEMPTED
      (a cancel or a new goal), ABORTED with the reason as the status text ("no path:
      ...", "invalid goal: ...").
Subscribes:
  amcl_pose (geometry_msgs/PoseWithCovarianceStamped)  the localization's covariance
  scan (sensor_msgs/LaserScan)       end points the map does not explain are obstacles
  move_base_simple/goal (geometry_msgs/PoseStamped)  rviz's "2D Nav Goal": re-sent as a
                                     goal on move_base/goal, as move_base does it
  /map (nav_msgs/OccupancyGrid, latched)  when neither ~map nor ~regions names a map
Publishes:
  cmd_vel (geometry_msgs/Twist)      only while a goal runs, then one stop; a stop is the
                                     last command at shutdown and in every exit path of a
                                     goal (`navigation.commands.CommandGate`)
  plan (nav_msgs/Path, latched)      every new plan, in the map frame
  move_base/global_costmap/costmap (nav_msgs/OccupancyGrid, latched)  the costmap (static
                                     map inflated, marked obstacles; not restricted to
                                     regions) in costmap_2d's values, at start and when it
                                     changed, at most ~costmap_publish_frequency
Services:
  move_base/make_plan, make_plan (nav_msgs/GetPlan)  (the first is move_base's name)
                                     a plan on that costmap from start (the robot's pose
                                     when start has no frame) to goal, within tolerance
                                     [m] of a goal in collision; empty when there is none
Pose: tf map -> <ns>/base_link (the localizer's map -> odom and the odometry tf), read
from /tf, or from ~tf_topic (run_mission gives `tf`: the robot's own, /R1/tf) and /tf_static;
the latest odometry under the latest map -> odom, however late the localizer's last scan
(`ros_nav_common.robot_transform`).
Params:
  ~regions (str, "")  regions file; its map is the navigator's map unless ~map is set
  ~map (str, "")      map_server YAML file
  ~global_frame_id ("map"), ~base_frame_id ("<ns>/base_link"), ~odom_frame_id ("<ns>/odom")
  ~controller_frequency (10.0 Hz), ~robot_radius (0.105 m), ~footprint_padding (0.03 m),
  ~inflation_radius (0.55 m), ~cost_scaling_factor (5.0), ~cost_factor (3.0),
  ~search ("dijkstra"|"astar"), ~obstacle_range (2.5 m),
  ~obstacle_min_map_distance (0.2 m), ~obstacle_rate (5.0 Hz),
  ~costmap_publish_frequency (1.0 Hz; 0: the costmap topic only at start),
  ~tf_topic ("/tf"), ~time_source ("clock"|"tf": under /use_sim_time, time from the
  stamps of the robot's odometry transform, ~base_frame_id's, on ~tf_topic instead of
  /clock, for the whole process: mrs_executor.ros_clock.follow_tf);
  the follower's ~max_vel_x, ~max_vel_theta, ~acc_lim_x, ~acc_lim_theta, ~lookahead,
  ~rotate_in_place_angle, ~turn_gain, ~xy_goal_tolerance, ~yaw_goal_tolerance
  (mrs_executor.navigation.follower.FollowerConfig) and the state machine's
  ~region_margin, ~arrival_margin, ~planner_frequency, ~off_path_distance,
  ~blocked_check_distance, ~retry_period, ~blocked_timeout, ~progress_distance,
  ~progress_timeout, ~localization_max_std, ~localization_timeout, ~keep_to_regions
  (true: a region goal's path keeps to the start and goal regions and cells of no region)
  (mrs_executor.navigation.navigator.NavigatorConfig). Each other ~param given is
  warned about once at start-up, naming the nearest known one.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import actionlib
import numpy as np
import rospy
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseActionGoal, MoveBaseFeedback, MoveBaseResult
from nav_msgs.msg import OccupancyGrid, Path
from nav_msgs.srv import GetPlan, GetPlanResponse
from sensor_msgs.msg import LaserScan

from mrs_msgs.msg import NavigateAction, NavigateFeedback, NavigateResult
from mrs_synthesis.maps.regions import load_regions
from mrs_synthesis.node_edge import (
    param,
    param_names,
    parameter_warnings,
    read_params,
    run_node,
)

from . import ros_clock
from .navigation import NoPathError
from .navigation import navigator as nav
from .navigation.commands import CommandGate
from .navigation.costmap import Costmap, occupancy_values
from .navigation.follower import FollowerConfig
from .navigation.navigator import Goal, Navigator, NavigatorConfig
from .navigation.planner import SEARCHES, GridPlanner
from .navigation.pose2d import compose
from .ros_nav_common import (
    TF_ERRORS,
    TIME_SOURCES,
    fill_pose,
    get_map,
    pose_of,
    pose_of_msg,
    robot_frames,
    robot_transform,
    shared_tf_buffer,
    time_from,
)

NODE = "navigator"

for _name in ("SUCCEEDED", "NO_PATH", "BLOCKED", "LOCALIZATION_LOST", "PREEMPTED", "INVALID_GOAL"):
    if getattr(nav, _name) != getattr(NavigateResult, _name):
        raise AssertionError(f"navigator.{_name} differs from mrs_msgs/Navigate's")


@dataclass(frozen=True)
class NodeConfig:
    regions: str = ""
    map: str = ""
    global_frame_id: str = "map"
    base_frame_id: str = ""                       # "<ns>/base_link" (`read_configs`)
    odom_frame_id: str = ""                       # "<ns>/odom" (`read_configs`)
    controller_frequency: float = param(10.0, above=0)     # [Hz]
    robot_radius: float = param(0.105, at_least=0)         # [m]
    footprint_padding: float = param(0.03, at_least=0)     # [m]
    inflation_radius: float = param(0.55, at_least=0)      # [m]
    cost_scaling_factor: float = 5.0
    cost_factor: float = 3.0
    search: str = param("dijkstra", choices=SEARCHES)
    obstacle_range: float = 2.5                   # [m]
    obstacle_min_map_distance: float = 0.2        # [m]
    obstacle_rate: float = param(5.0, above=0)    # [Hz]
    costmap_publish_frequency: float = param(1.0, at_least=0)   # [Hz]; 0: at start only
    tf_topic: str = "/tf"                         # where the robot's transforms come from
    time_source: str = param("clock", choices=TIME_SOURCES)   # /clock, or the odometry on tf_topic


def known_parameters() -> set[str]:
    """Every ~param the navigator reads."""
    return param_names(NodeConfig) | param_names(FollowerConfig) | param_names(NavigatorConfig)


def read_configs(given: Mapping[str, Any], prefix: str
                 ) -> tuple[NodeConfig, FollowerConfig, NavigatorConfig]:
    """The node's, the follower's and the navigator's configs from the private parameters
    `given`, for a robot whose frames begin with `prefix` (its namespace, `robot_frames`)."""
    frames = prefix + "/" if prefix else ""
    node = read_params(NodeConfig, given, NODE, defaults={"base_frame_id": frames + "base_link",
                                                          "odom_frame_id": frames + "odom"})
    return (node, read_params(FollowerConfig, given, NODE),
            read_params(NavigatorConfig, given, NODE))


class Channel:
    """One goal interface of the navigator (`navigate` or `move_base`): its action
    server and the conversions between its messages and the core's goals and outcomes."""

    def __init__(self, name, server, to_goal, feedback, result):
        self.name = name
        self.server = server
        self.to_goal = to_goal        # request -> Goal, or Outcome (INVALID_GOAL)
        self.feedback = feedback      # (Step, pose) -> feedback message
        self.result = result          # (Outcome, pose) -> result message


class NavigatorNode:
    def __init__(self, node, follower, machine, grid, regions):
        self.node = node
        inscribed = node.robot_radius + node.footprint_padding
        layers = [Costmap(grid, inscribed, max(node.inflation_radius, inscribed),
                          node.cost_scaling_factor) for _ in range(3)]
        self.navigator = Navigator(layers[0], layers[1], regions, machine, follower,
                                   search=node.search, cost_factor=node.cost_factor)
        # the third layer: the static map and the marked obstacles (marked when asked
        # for), never restricted to regions; `make_plan` plans on it and the costmap
        # topic shows it
        self.global_costmap = layers[2]
        self.service_planner = GridPlanner(layers[2], cost_factor=node.cost_factor,
                                           search=node.search)
        self.lock = threading.Lock()
        self.owner = None         # the token of the goal that drives the robot, if any
        self.handover = False     # the next goal takes over from a preempted one, no stop
        self.position_std = None
        self.last_observed = None
        self.tf_buffer = shared_tf_buffer(node.tf_topic)
        time_from(node.time_source, node.tf_topic, node.base_frame_id, NODE)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.gate = CommandGate(self._publish_twist)
        self.rejected = 0
        self.plan_pub = rospy.Publisher("plan", Path, queue_size=1, latch=True)
        self.costmap_pub = rospy.Publisher("move_base/global_costmap/costmap", OccupancyGrid,
                                           queue_size=1, latch=True)
        self.costmap_version = None
        self.unexplained = np.zeros((0, 2))     # the last marked points (map frame)
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, self.on_amcl_pose)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=1, buff_size=2 ** 20)
        self.channels = [
            self._channel("navigate", NavigateAction, self.navigate_goal,
                          self.navigate_feedback, self.navigate_result),
            self._channel("move_base", MoveBaseAction, self.move_base_goal,
                          self.move_base_feedback, lambda outcome, pose: MoveBaseResult()),
        ]
        # rviz's "2D Nav Goal": wrapped into a move_base goal, as move_base does it
        self.simple_goal_pub = rospy.Publisher("move_base/goal", MoveBaseActionGoal,
                                               queue_size=5)
        rospy.Subscriber("move_base_simple/goal", PoseStamped, self.on_simple_goal, queue_size=5)
        # move_base serves ~make_plan, which is move_base/make_plan for a node named
        # move_base; both names here
        for name in ("move_base/make_plan", "make_plan"):
            rospy.Service(name, GetPlan, self.on_make_plan)
        self.publish_costmap(force=True)
        if node.costmap_publish_frequency > 0:
            ros_clock.timer(1.0 / node.costmap_publish_frequency,
                            lambda _event: self.publish_costmap())
        for channel in self.channels:
            channel.server.start()
            ros_clock.status_on_clock(channel.server)
        rospy.on_shutdown(self.gate.close)      # client hooks run first, while topics are open

    def _channel(self, name, action, to_goal, feedback, result):
        channel = Channel(name, None, to_goal, feedback, result)
        channel.server = actionlib.SimpleActionServer(
            name, action, execute_cb=lambda request: self.execute(channel, request),
            auto_start=False)
        return channel

    # -- inputs -------------------------------------------------------------------------
    def on_amcl_pose(self, msg):
        c = np.asarray(msg.pose.covariance).reshape(6, 6)[:2, :2]
        if not np.isfinite(c).all():
            self.rejected += 1
            rospy.logwarn_throttle(2.0, "navigator: amcl_pose rejected (%d so far): its covariance "
                                   "is not finite; the last localization quality is kept",
                                   self.rejected)
            return
        self.position_std = math.sqrt(max(float(np.linalg.eigvalsh(c).max()), 0.0))

    def on_scan(self, msg):
        now = msg.header.stamp.to_sec()
        if self.navigator.state == nav.IDLE or (
                self.last_observed is not None and
                0 <= now - self.last_observed < 1.0 / self.node.obstacle_rate):
            return
        self.last_observed = now
        laser = self.lookup(msg.header.frame_id, msg.header.stamp)
        if laser is None:
            return
        ranges = np.asarray(msg.ranges, dtype=float)
        angles = msg.angle_min + msg.angle_increment * np.arange(len(ranges))
        near = np.isfinite(ranges) & (ranges >= msg.range_min) & \
            (ranges < min(msg.range_max, self.node.obstacle_range))
        x, y, yaw = laser
        points = np.stack([x + ranges[near] * np.cos(yaw + angles[near]),
                           y + ranges[near] * np.sin(yaw + angles[near])], axis=1)
        with self.lock:
            costmap = self.navigator.costmap
            rows, cols = costmap.world_to_cells(points)
            inside = (rows >= 0) & (rows < costmap.shape[0]) & (cols >= 0) & (cols < costmap.shape[1])
            unexplained = np.zeros(len(points), dtype=bool)
            unexplained[inside] = costmap.static_distance[rows[inside], cols[inside]] > \
                self.node.obstacle_min_map_distance
            self.navigator.observe(points[unexplained])
            self.unexplained = points[unexplained]  # for the global costmap, when asked

    def on_simple_goal(self, msg):
        action_goal = MoveBaseActionGoal()
        action_goal.header.stamp = rospy.Time.now()
        action_goal.goal.target_pose = msg
        self.simple_goal_pub.publish(action_goal)

    def on_make_plan(self, request):
        """nav_msgs/GetPlan as move_base serves it: from `start` (the robot's pose when its
        frame is empty) to `goal` within `tolerance` [m]; an empty plan when there is none
        (the reason is logged)."""
        response = GetPlanResponse()
        response.plan.header.stamp = rospy.Time.now()
        response.plan.header.frame_id = self.node.global_frame_id
        if request.start.header.frame_id:
            start = self.to_global(request.start)
        else:
            start = self.lookup(self.node.base_frame_id)
            start = start if start is not None else \
                nav.Outcome(nav.INVALID_GOAL, "no robot pose for a start with no frame")
        goal = self.to_global(request.goal)
        for problem in (start, goal):
            if isinstance(problem, nav.Outcome):
                rospy.logwarn("navigator: make_plan: %s", problem.message)
                return response
        tolerance = request.tolerance if math.isfinite(request.tolerance) else 0.0
        try:
            with self.lock:
                self.global_costmap.mark(self.unexplained)
                plan = self.service_planner.plan_near(start[:2], goal[:2], tolerance)
        except NoPathError as exc:
            rospy.logwarn("navigator: make_plan: %s", exc)
            return response
        self.fill_path(response.plan, plan.points)
        return response

    def lookup(self, frame, stamp=None):
        """(x, y, yaw) of `frame` in the map frame (at `stamp`, else the latest: for the
        robot's base, its latest odometry under the latest correction, `robot_transform`),
        or None."""
        n = self.node
        try:
            if stamp is None and frame == n.base_frame_id:
                tf = robot_transform(self.tf_buffer, n.global_frame_id, frame, n.odom_frame_id,
                                     rospy.Duration(0.05))
            else:
                tf = self.tf_buffer.lookup_transform(n.global_frame_id, frame,
                                                     stamp or rospy.Time(0), rospy.Duration(0.05))
        except TF_ERRORS:
            if stamp is None:
                return None
            return self.lookup(frame)
        pose = pose_of(tf.transform)
        return pose if all(math.isfinite(v) for v in pose) else None     # as if no pose

    def to_global(self, stamped):
        """A geometry_msgs/PoseStamped as (x, y, yaw) in the map frame (through tf when it
        is in another frame), or an Outcome (INVALID_GOAL) saying why not."""
        q = stamped.pose.orientation
        norm = math.sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w)
        pose = pose_of_msg(stamped.pose)
        if not (all(math.isfinite(v) for v in pose) and math.isfinite(norm)):
            return nav.Outcome(nav.INVALID_GOAL, "the goal pose is not finite")
        if norm < 1e-6:
            return nav.Outcome(nav.INVALID_GOAL, "the goal's orientation is a zero quaternion")
        frame = stamped.header.frame_id.lstrip("/")
        if frame and frame != self.node.global_frame_id:
            parent = self.lookup(frame)
            if parent is None:
                return nav.Outcome(nav.INVALID_GOAL, f"no transform from the goal's frame "
                                   f"'{frame}' to '{self.node.global_frame_id}'")
            pose = compose(parent, pose)
        return pose

    # -- the actions --------------------------------------------------------------------
    def execute(self, channel, request):
        token = object()
        try:
            self._execute(channel, request, token)
        finally:
            with self.lock:
                if self.owner is token:        # unless a goal on the other interface
                    self.owner = None          # took over, the robot stops, whatever
                    self.drive(0.0, 0.0)       # ended the goal

    def _execute(self, channel, request, token):
        goal = channel.to_goal(request)
        now = rospy.Time.now().to_sec()
        with self.lock:
            # a goal that comes while another runs (on either interface) takes over from
            # the robot's current velocity
            handover = self.handover or self.owner is not None
            self.handover = False
            self.owner = token
            problem = goal if isinstance(goal, nav.Outcome) else \
                self.navigator.start(goal, now, keep_velocity=handover)
        if problem is not None:
            self.finish(channel, token, problem, self.lookup(self.node.base_frame_id))
            return
        rate = ros_clock.Rate(self.node.controller_frequency)
        while not rospy.is_shutdown():
            if channel.server.is_preempt_requested():
                # a new goal takes over without stopping the robot (re-targeting while
                # it drives); a cancel stops it
                with self.lock:
                    self.handover = channel.server.is_new_goal_available()
                    outcome = self.navigator.cancel() if self.owner is token else \
                        nav.Outcome(nav.PREEMPTED, "cancelled")
                self.finish(channel, token, outcome, self.lookup(self.node.base_frame_id),
                            stop=not self.handover)
                return
            pose = self.lookup(self.node.base_frame_id)
            std = 0.0 if self.position_std is None else self.position_std
            with self.lock:
                taken = self.owner is not token
                if not taken:
                    step = self.navigator.step(rospy.Time.now().to_sec(), pose, std)
                    plan = self.navigator.plan.points.copy() if step.new_plan else None
                    self.drive(step.v, step.w)
            if taken:
                self.finish(channel, token, nav.Outcome(
                    nav.PREEMPTED, "preempted by a goal on another interface"), pose, stop=False)
                return
            if plan is not None:
                self.publish_plan(plan)
            if step.outcome is not None:
                self.finish(channel, token, step.outcome, pose)
                return
            channel.server.publish_feedback(channel.feedback(step, pose))
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break

    def navigate_goal(self, request):
        if request.region:
            return Goal(region=request.region)
        frame = request.pose.header.frame_id.lstrip("/")
        if frame and frame != self.node.global_frame_id:
            return nav.Outcome(nav.INVALID_GOAL, f"a pose goal must be in frame "
                               f"'{self.node.global_frame_id}', got '{frame}'")
        pose = pose_of_msg(request.pose.pose)
        if not all(math.isfinite(v) for v in pose):
            return nav.Outcome(nav.INVALID_GOAL, "the goal pose is not finite")
        return Goal(pose=pose)

    def move_base_goal(self, request):
        pose = self.to_global(request.target_pose)
        return pose if isinstance(pose, nav.Outcome) else Goal(pose=pose)

    def navigate_feedback(self, step, pose):
        feedback = NavigateFeedback()
        feedback.distance_remaining = step.distance_remaining
        self.stamp_pose(feedback.current_pose, pose)
        return feedback

    def move_base_feedback(self, step, pose):
        feedback = MoveBaseFeedback()
        self.stamp_pose(feedback.base_position, pose)
        return feedback

    def navigate_result(self, outcome, pose):
        result = NavigateResult()
        result.success = outcome.success
        result.reason = outcome.reason
        result.message = outcome.message
        self.stamp_pose(result.final_pose, pose)
        return result

    def finish(self, channel, token, outcome, pose, stop=True):
        """End the channel's goal with `outcome`: SUCCEEDED, PREEMPTED or ABORTED (with
        the reason as the status text); the robot stops unless another goal drives it."""
        if stop:
            with self.lock:
                if self.owner is token:
                    self.drive(0.0, 0.0)
        result = channel.result(outcome, pose)
        reason = nav.REASONS[outcome.reason]
        text = outcome.message if outcome.success or outcome.message.startswith(reason) \
            else f"{reason}: {outcome.message}"
        if outcome.success:
            channel.server.set_succeeded(result, text)
        elif outcome.reason == nav.PREEMPTED:
            channel.server.set_preempted(result, text)
        else:
            channel.server.set_aborted(result, text)

    # -- outputs ------------------------------------------------------------------------
    def drive(self, v, w):
        self.gate.send(v, w)

    def _publish_twist(self, v, w):
        twist = Twist()
        twist.linear.x, twist.angular.z = v, w
        self.cmd_pub.publish(twist)

    def stamp_pose(self, msg, pose):
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = self.node.global_frame_id
        if pose is not None:
            fill_pose(msg.pose, pose)

    def fill_path(self, path, points):
        """Fill nav_msgs/Path `path` with `points` (N x 2), each heading to the next."""
        path.header.stamp = rospy.Time.now()
        path.header.frame_id = self.node.global_frame_id
        for i, (x, y) in enumerate(points):
            a, b = (points[i], points[i + 1]) if i + 1 < len(points) else (points[i - 1], points[i])
            heading = math.atan2(b[1] - a[1], b[0] - a[0]) if len(points) > 1 else 0.0
            stamped = PoseStamped()
            stamped.header = path.header
            fill_pose(stamped.pose, (x, y, heading))
            path.poses.append(stamped)
        return path

    def publish_plan(self, points):
        self.plan_pub.publish(self.fill_path(Path(), points))

    def publish_costmap(self, force=False):
        """The unrestricted costmap (static map and marked obstacles) as an OccupancyGrid,
        costmap_2d's values (`costmap.occupancy_values`), when it changed and someone
        listens (or `force`: the first, latched one)."""
        if not force and self.costmap_pub.get_num_connections() == 0:
            return          # marking and converting cost CPU; nobody would see it
        with self.lock:
            cm = self.global_costmap
            cm.mark(self.unexplained)
            if cm.version == self.costmap_version:
                return
            self.costmap_version = cm.version
            data = occupancy_values(cm.cost)
        msg = OccupancyGrid()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = self.node.global_frame_id
        msg.info.map_load_time = msg.header.stamp
        msg.info.resolution = cm.resolution
        msg.info.height, msg.info.width = cm.shape
        fill_pose(msg.info.origin, cm.origin)
        msg.data = data.ravel().tolist()
        self.costmap_pub.publish(msg)


def build(given: dict[str, Any]) -> NavigatorNode:
    """The navigator of the private parameters `given` (rospy.get_param("~")), started;
    `MrsError` for a bad parameter, map or regions file. `main` and the one-process
    `robot` node call it."""
    for line in parameter_warnings(NODE, given, known_parameters()):
        rospy.logwarn(line)
    node, follower, machine = read_configs(given, robot_frames())
    regions = load_regions(node.regions) if node.regions else None
    grid = get_map(node.map or (regions.map_path if regions is not None else ""))
    navigator = NavigatorNode(node, follower, machine, grid, regions)
    rospy.loginfo("navigator: %d x %d map, regions: %s", grid.width, grid.height,
                  ", ".join(regions.names) if regions is not None else "none")
    return navigator


def main() -> None:
    run_node(rospy, NODE, "mrs_executor.navigation", build)
