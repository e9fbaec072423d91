"""Node `navigator`: the `navigate` action server of one robot, the stand-in for move_base
(`rosrun mrs_executor navigator __ns:=R1 _regions:=maps/home.regions.yaml`).

Action server:
  navigate (mrs_msgs/NavigateAction)  goal: a region name, or a pose in the map frame;
      feedback: distance remaining along the plan and the current pose; result: success
      or the reason (NO_PATH, BLOCKED, LOCALIZATION_LOST, PREEMPTED, INVALID_GOAL). A cancel
      preempts the current goal and stops the robot; a new goal preempts it and takes
      over from the robot's current velocity (re-targeting without a stop).
Subscribes:
  amcl_pose (geometry_msgs/PoseWithCovarianceStamped)  the localization's covariance
  scan (sensor_msgs/LaserScan)       end points the map does not explain are obstacles
  /map (nav_msgs/OccupancyGrid, latched)  when neither ~map nor ~regions names a map
Publishes:
  cmd_vel (geometry_msgs/Twist)      only while a goal runs, then one stop; a stop is the
                                     last command at shutdown and in every exit path of a
                                     goal (`navigation.commands.CommandGate`)
  plan (nav_msgs/Path, latched)      every new plan, in the map frame
Pose: tf map -> <ns>/base_link (the localizer's map -> odom and the odometry tf).
Params:
  ~regions (str, "")  regions file; its map is the navigator's map unless ~map is set
  ~map (str, "")      map_server YAML file
  ~global_frame_id ("map"), ~base_frame_id ("<ns>/base_link")
  ~controller_frequency (10.0 Hz), ~robot_radius (0.105 m), ~footprint_padding (0.03 m),
  ~inflation_radius (0.55 m), ~cost_scaling_factor (5.0), ~cost_factor (3.0),
  ~search ("dijkstra"|"astar"), ~obstacle_range (2.5 m),
  ~obstacle_min_map_distance (0.2 m), ~obstacle_rate (5.0 Hz);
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

import math
import threading
from dataclasses import dataclass, fields

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Path
from sensor_msgs.msg import LaserScan

from mrs_msgs.msg import NavigateAction, NavigateFeedback, NavigateResult
from mrs_sim_bridge.param_names import parameter_warnings
from mrs_synthesis.errors import MrsError
from mrs_synthesis.maps.regions import load_regions

from .navigation import navigator as nav
from .navigation.commands import CommandGate
from .navigation.costmap import Costmap
from .navigation.follower import FollowerConfig
from .navigation.navigator import Goal, Navigator, NavigatorConfig
from .navigation.planner import SEARCHES
from .ros_nav_common import (
    ParamError,
    fill_pose,
    get_map,
    pose_of,
    pose_of_msg,
    read_config,
    robot_frames,
    route_logging,
)

for _name in ("SUCCEEDED", "NO_PATH", "BLOCKED", "LOCALIZATION_LOST", "PREEMPTED", "INVALID_GOAL"):
    if getattr(nav, _name) != getattr(NavigateResult, _name):
        raise AssertionError(f"navigator.{_name} differs from mrs_msgs/Navigate's")


@dataclass(frozen=True)
class NodeConfig:
    regions: str = ""
    map: str = ""
    global_frame_id: str = "map"
    base_frame_id: str = ""
    controller_frequency: float = 10.0
    robot_radius: float = 0.105
    footprint_padding: float = 0.03
    inflation_radius: float = 0.55
    cost_scaling_factor: float = 5.0
    cost_factor: float = 3.0
    search: str = "dijkstra"
    obstacle_range: float = 2.5
    obstacle_min_map_distance: float = 0.2
    obstacle_rate: float = 5.0


def known_parameters():
    """Every ~param the navigator reads."""
    return {f.name for cls in (NodeConfig, FollowerConfig, NavigatorConfig)
            for f in fields(cls)}


def read_configs():
    prefix = robot_frames()
    base = (prefix + "/" if prefix else "") + "base_link"
    node = read_config(NodeConfig, {"base_frame_id": base})
    if node.search not in SEARCHES:
        raise ParamError(f"~search must be one of {', '.join(SEARCHES)}, got {node.search!r}")
    if node.controller_frequency <= 0 or node.obstacle_rate <= 0:
        raise ParamError("~controller_frequency and ~obstacle_rate must be positive")
    return node, read_config(FollowerConfig), read_config(NavigatorConfig)


class NavigatorNode:
    def __init__(self, node, follower, machine, grid, regions):
        self.node = node
        inscribed = node.robot_radius + node.footprint_padding
        layers = [Costmap(grid, inscribed, max(node.inflation_radius, inscribed),
                          node.cost_scaling_factor) for _ in range(2)]
        self.navigator = Navigator(layers[0], layers[1], regions, machine, follower,
                                   search=node.search, cost_factor=node.cost_factor)
        self.lock = threading.Lock()
        self.handover = False     # the next goal takes over from a preempted one, no stop
        self.position_std = None
        self.last_observed = None
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.gate = CommandGate(self._publish_twist)
        self.rejected = 0
        self.plan_pub = rospy.Publisher("plan", Path, queue_size=1, latch=True)
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, self.on_amcl_pose)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=1, buff_size=2 ** 20)
        self.server = actionlib.SimpleActionServer("navigate", NavigateAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.start()
        rospy.on_shutdown(self.gate.close)      # client hooks run first, while topics are open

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

    def lookup(self, frame, stamp=None):
        """(x, y, yaw) of `frame` in the map frame (at `stamp`, else the latest), or None."""
        try:
            tf = self.tf_buffer.lookup_transform(self.node.global_frame_id, frame,
                                                 stamp or rospy.Time(0), rospy.Duration(0.05))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                tf2_ros.ExtrapolationException):
            if stamp is None:
                return None
            return self.lookup(frame)
        pose = pose_of(tf.transform)
        return pose if all(math.isfinite(v) for v in pose) else None     # as if no pose

    # -- the action ---------------------------------------------------------------------
    def execute(self, request):
        try:
            self._execute(request)
        finally:
            self.drive(0.0, 0.0)        # whatever ended the goal, the robot stops

    def _execute(self, request):
        goal = self.to_goal(request)
        now = rospy.Time.now().to_sec()
        handover, self.handover = self.handover, False
        with self.lock:
            problem = goal if isinstance(goal, nav.Outcome) else \
                self.navigator.start(goal, now, keep_velocity=handover)
        if problem is not None:
            self.finish(problem, self.lookup(self.node.base_frame_id))
            return
        rate = rospy.Rate(self.node.controller_frequency)
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                # a new goal takes over without stopping the robot (re-targeting while
                # it drives); a cancel stops it
                self.handover = self.server.is_new_goal_available()
                with self.lock:
                    self.finish(self.navigator.cancel(), self.lookup(self.node.base_frame_id),
                                stop=not self.handover)
                return
            pose = self.lookup(self.node.base_frame_id)
            std = 0.0 if self.position_std is None else self.position_std
            with self.lock:
                step = self.navigator.step(rospy.Time.now().to_sec(), pose, std)
                plan = self.navigator.plan.points.copy() if step.new_plan else None
            self.drive(step.v, step.w)
            if plan is not None:
                self.publish_plan(plan)
            if step.outcome is not None:
                self.finish(step.outcome, pose)
                return
            feedback = NavigateFeedback()
            feedback.distance_remaining = step.distance_remaining
            self.stamp_pose(feedback.current_pose, pose)
            self.server.publish_feedback(feedback)
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break

    def to_goal(self, request):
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

    def finish(self, outcome, pose, stop=True):
        if stop:
            self.drive(0.0, 0.0)
        result = NavigateResult()
        result.success = outcome.success
        result.reason = outcome.reason
        result.message = outcome.message
        self.stamp_pose(result.final_pose, pose)
        if outcome.success:
            self.server.set_succeeded(result, outcome.message)
        elif outcome.reason == nav.PREEMPTED:
            self.server.set_preempted(result, outcome.message)
        else:
            self.server.set_aborted(result, outcome.message)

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

    def publish_plan(self, points):
        path = Path()
        path.header.stamp = rospy.Time.now()
        path.header.frame_id = self.node.global_frame_id
        for i, (x, y) in enumerate(points):
            a, b = (points[i], points[i + 1]) if i + 1 < len(points) else (points[i - 1], points[i])
            heading = math.atan2(b[1] - a[1], b[0] - a[0])
            stamped = PoseStamped()
            stamped.header = path.header
            fill_pose(stamped.pose, (x, y, heading))
            path.poses.append(stamped)
        self.plan_pub.publish(path)


def main():
    rospy.init_node("navigator")
    route_logging()
    for line in parameter_warnings("navigator", rospy.get_param("~", {}), known_parameters()):
        rospy.logwarn(line)
    try:
        node, follower, machine = read_configs()
        regions = load_regions(node.regions) if node.regions else None
        grid = get_map(node.map or (regions.map_path if regions is not None else ""))
    except (MrsError, ParamError) as exc:
        rospy.logfatal("navigator: %s", exc)
        raise SystemExit(2) from None
    NavigatorNode(node, follower, machine, grid, regions)
    rospy.loginfo("navigator: %d x %d map, regions: %s", grid.width, grid.height,
                  ", ".join(regions.names) if regions is not None else "none")
    rospy.spin()
