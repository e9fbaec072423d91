"""Node `localizer`: Monte Carlo localization for one robot, the stand-in for amcl
(`rosrun mrs_executor localizer` in the robot's namespace, e.g. `__ns:=R1`).

Subscribes:
  odom (nav_msgs/Odometry, R/odom -> R/base_link)    the odometry pose at each scan's time
  scan (sensor_msgs/LaserScan, frame R/base_scan)    one filter step per scan
  initialpose (geometry_msgs/PoseWithCovarianceStamped, map frame)  resets the filter
  /map (nav_msgs/OccupancyGrid, latched)             unless ~map names a file
  /tf, /tf_static                                    only until the laser's pose in
                                                     R/base_link is known (static)
A message with a pose, covariance or scan geometry that is not finite (or a covariance
that is not symmetric positive semi-definite) is rejected with a warning on rosout that
counts the rejections; the filter keeps its last good estimate.
Publishes:
  amcl_pose (geometry_msgs/PoseWithCovarianceStamped)  after every filter update and reset
  particlecloud (geometry_msgs/PoseArray)              after every filter update
  tf map -> R/odom, on every scan, stamped scan time + ~transform_tolerance (REP 105);
     with ~robot_tf_topic:=tf also on R/tf, the robot's own tf topic
Services:
  global_localization (std_srvs/Empty)   spread the particles over the free space
Params (amcl's names and defaults, see mrs_executor.navigation.mcl.MclConfig):
  ~min_particles, ~max_particles, ~kld_err, ~kld_z, ~odom_alpha1..4, ~laser_z_hit,
  ~laser_z_rand, ~laser_sigma_hit, ~laser_likelihood_max_dist, ~laser_max_beams,
  ~laser_min_range, ~laser_max_range, ~update_min_d, ~update_min_a, ~resample_interval,
  ~selective_resampling, ~recovery_alpha_slow, ~recovery_alpha_fast, ~initial_pose_x,
  ~initial_pose_y, ~initial_pose_a, ~initial_cov_xx, ~initial_cov_yy, ~initial_cov_aa;
  ~map (str, "": use /map), ~global_frame_id ("map"), ~odom_frame_id ("<ns>/odom"),
  ~base_frame_id ("<ns>/base_link"), ~transform_tolerance (0.1 s), ~tf_broadcast (true),
  ~robot_tf_topic ("": only /tf),
  ~seed (int, -1: random). Each other ~param given is warned about once at start-up:
  unknown, naming the nearest known one, or amcl's but not implemented
  (mrs_executor.navigation.mcl.AMCL_UNIMPLEMENTED; docs/navigation.md, "Navigation").
Times are ROS time, so simulated time when /use_sim_time is set.
"""

from __future__ import annotations

import bisect
import math
import threading
import time
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty, EmptyResponse
from tf2_msgs.msg import TFMessage

from mrs_synthesis.node_edge import param_names, parameter_warnings, read_params, run_node

from .navigation.mcl import AMCL_UNIMPLEMENTED, MclConfig, MonteCarloLocalizer, Scan, pose_problem
from .navigation.pose2d import wrap
from .ros_nav_common import (
    PlanarPoseArray,
    fill_pose,
    get_map,
    pose_of,
    pose_of_msg,
    robot_frames,
    transform_msg,
)

NODE = "localizer"

ODOM_HISTORY = 4.0  # seconds of odometry kept to look poses up at scan times
ODOM_WAIT = 0.2     # wall seconds a scan waits for the odometry of its time


@dataclass(frozen=True)
class NodeConfig:
    map: str = ""
    global_frame_id: str = "map"
    odom_frame_id: str = ""                 # "<ns>/odom" (`read_node_config`)
    base_frame_id: str = ""                 # "<ns>/base_link"
    transform_tolerance: float = 0.1        # [s]
    tf_broadcast: bool = True
    robot_tf_topic: str = ""                # also there ("tf": the robot's own), "": not
    seed: int = -1                          # -1: random


def read_node_config(given: Mapping[str, Any], prefix: str) -> NodeConfig:
    """The node's own parameters from the private parameters `given`, for a robot whose
    frames begin with `prefix` (its namespace, `robot_frames`)."""
    frame = (prefix + "/") if prefix else ""
    return read_params(NodeConfig, given, NODE, defaults={
        "odom_frame_id": frame + "odom", "base_frame_id": frame + "base_link"})


def known_parameters() -> set[str]:
    """Every ~param the localizer reads."""
    return param_names(NodeConfig) | param_names(MclConfig)


def read_mcl_config(given: Mapping[str, Any]) -> MclConfig:
    """The filter's parameters (amcl's), checked together (`MclConfig.check`)."""
    return read_params(MclConfig, given, NODE)


class OdometryHistory:
    """Recent odometry poses, looked up at a time by linear interpolation."""

    def __init__(self, span=ODOM_HISTORY):
        self.span = span
        self.times = deque()
        self.poses = deque()

    def add(self, t, pose):
        if self.times and t < self.times[-1]:  # time jumped back (a restarted simulation)
            self.times.clear()
            self.poses.clear()
        self.times.append(t)
        self.poses.append(pose)
        while self.times and self.times[0] < t - self.span:
            self.times.popleft()
            self.poses.popleft()

    def reached(self, t):
        """Whether the history extends to time t."""
        return bool(self.times) and self.times[-1] >= t

    def at(self, t, tolerance=0.05):
        """The pose at time t, or None when t lies outside the history (by more than
        `tolerance` [s] past its end: then the last pose stands for it)."""
        if not self.times or t < self.times[0] or t > self.times[-1] + tolerance:
            return None
        times = list(self.times)
        i = bisect.bisect_left(times, t)
        if i >= len(times):
            return self.poses[-1]
        if i == 0 or times[i] == t:
            return self.poses[i]
        t0, t1 = times[i - 1], times[i]
        a, b = self.poses[i - 1], self.poses[i]
        u = (t - t0) / (t1 - t0)
        return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]),
                wrap(a[2] + u * wrap(b[2] - a[2])))


class LocalizerNode:
    def __init__(self, node, mcl, grid):
        self.node = node
        self.grid = grid
        seed = None if node.seed < 0 else node.seed
        self.filter = MonteCarloLocalizer(grid, mcl, np.random.default_rng(seed))
        self.lock = threading.Condition()  # guards the filter; notified on odometry
        self.odometry = OdometryHistory()
        self.laser_poses = {}
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.tf_broadcaster = tf2_ros.TransformBroadcaster()
        self.robot_tf_pub = (rospy.Publisher(node.robot_tf_topic, TFMessage, queue_size=100)
                             if node.robot_tf_topic else None)
        self.rejected = {"initialpose": 0, "odom": 0, "scan": 0}
        self.warned = {}        # topic -> time.monotonic() of its last warning
        self.pose_pub = rospy.Publisher("amcl_pose", PoseWithCovarianceStamped, queue_size=2,
                                        latch=True)
        self.cloud_pub = rospy.Publisher("particlecloud", PoseArray, queue_size=2)
        rospy.Subscriber("odom", Odometry, self.on_odom, queue_size=50)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=1, buff_size=2 ** 20)
        rospy.Subscriber("initialpose", PoseWithCovarianceStamped, self.on_initial_pose)
        rospy.Service("global_localization", Empty, self.on_global_localization)

    # -- callbacks: convert and forward -------------------------------------------------
    def reject(self, topic, why):
        """Count and warn about a message that was not used (the estimate stays as it is):
        each initial pose, the streams (odom, scan) at most every 2 s of wall time each
        (rospy's logwarn_throttle keys on the call site, so one stream's warnings hid the
        other's)."""
        self.rejected[topic] += 1
        now = time.monotonic()
        last = self.warned.get(topic)
        if topic != "initialpose" and last is not None and now - last < 2.0:
            return
        self.warned[topic] = now
        rospy.logwarn("localizer: %s rejected (%d so far): %s; the estimate is kept",
                      topic, self.rejected[topic], why)

    def on_odom(self, msg):
        pose = pose_of_msg(msg.pose.pose)
        if not all(math.isfinite(v) for v in pose):
            self.reject("odom", "the pose is not finite")
            return
        with self.lock:
            self.odometry.add(msg.header.stamp.to_sec(), pose)
            self.lock.notify_all()

    def on_initial_pose(self, msg):
        frame = msg.header.frame_id.lstrip("/")
        if frame and frame != self.node.global_frame_id:
            rospy.logwarn("initialpose in frame %s ignored: expected %s", frame,
                          self.node.global_frame_id)
            return
        c = np.asarray(msg.pose.covariance).reshape(6, 6)
        cov = np.array([[c[0, 0], c[0, 1], 0.0], [c[1, 0], c[1, 1], 0.0], [0.0, 0.0, c[5, 5]]])
        pose = pose_of_msg(msg.pose.pose)
        problem = pose_problem(pose, cov)
        if problem:
            self.reject("initialpose", problem)
            return
        with self.lock:
            self.filter.reset_gaussian(pose, cov)
            self.publish_reset()
        rospy.loginfo("initial pose (%.2f, %.2f, %.2f)", *pose)

    def on_global_localization(self, _request):
        with self.lock:
            self.filter.reset_uniform()
            self.publish_reset()
        rospy.loginfo("global localization: %d particles over the free space",
                      len(self.filter.particles))
        return EmptyResponse()

    def on_scan(self, msg):
        geometry = (msg.angle_min, msg.angle_increment, msg.range_min, msg.range_max)
        if not all(math.isfinite(v) for v in geometry):
            self.reject("scan", "its angles or range limits are not finite")
            return
        laser_pose = self.laser_pose(msg.header.frame_id)
        if laser_pose is None:
            return
        t = msg.header.stamp.to_sec()
        with self.lock:
            # odometry of the scan's time may still be on its way (amcl's tf message filter
            # waits likewise): up to ODOM_WAIT of wall time
            self.lock.wait_for(lambda: self.odometry.reached(t), timeout=ODOM_WAIT)
            odom = self.odometry.at(t)
            if odom is None:
                last = self.odometry.times[-1] if self.odometry.times else float("nan")
                rospy.logwarn_throttle(5.0, "scan at %.2f s skipped: odometry ends at %.2f s",
                                       t, last)
                return
            scan = Scan(np.asarray(msg.ranges, dtype=float), msg.angle_min,
                        msg.angle_increment, msg.range_min, msg.range_max, laser_pose)
            updated = self.filter.update(odom, scan)
            estimate = self.filter.estimate
            map_to_odom = self.filter.map_to_odom()
            cloud = self.filter.particles.copy() if updated else None
            if updated:
                # under the lock: a reset's pose is never followed by the pose of an older belief
                self.publish_estimate(msg.header.stamp, estimate.pose, estimate.covariance, cloud)
        if self.node.tf_broadcast and map_to_odom is not None:
            stamp = msg.header.stamp + rospy.Duration(self.node.transform_tolerance)
            tf = transform_msg(self.node.global_frame_id, self.node.odom_frame_id,
                               map_to_odom, stamp)
            self.tf_broadcaster.sendTransform(tf)
            if self.robot_tf_pub is not None:
                self.robot_tf_pub.publish(TFMessage([tf]))

    # -- helpers ------------------------------------------------------------------------
    def publish_reset(self):
        """Publish the belief right after a reset (amcl waits for the next scan update),
        so that listeners see the reset at once even while the robot stands still."""
        estimate = self.filter.estimate
        self.publish_estimate(rospy.Time.now(), estimate.pose, estimate.covariance,
                              self.filter.particles.copy())

    def laser_pose(self, frame):
        """The laser's (x, y, yaw) in the robot frame (static; looked up once per frame).

        Nothing else here reads tf, so the listener is dropped once the pose is known and
        made again only for a scan of a new frame: `/tf` carries every robot's odometry at
        the bridge's odometry rate and every localizer's map -> odom, about 0.2 ms of CPU
        per message in a rospy process (docs/missions.md, "Mission speed")."""
        if frame not in self.laser_poses:
            if self.tf_listener is None:
                self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
            try:
                tf = self.tf_buffer.lookup_transform(self.node.base_frame_id, frame,
                                                     rospy.Time(0), rospy.Duration(1.0))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                    tf2_ros.ExtrapolationException) as exc:
                rospy.logwarn_throttle(5.0, "no transform %s -> %s: %s",
                                       self.node.base_frame_id, frame, exc)
                return None
            self.laser_poses[frame] = pose_of(tf.transform)
            self.tf_listener.unregister()
            self.tf_listener = None
        return self.laser_poses[frame]

    def publish_estimate(self, stamp, pose, covariance, cloud):
        msg = PoseWithCovarianceStamped()
        msg.header.stamp = stamp
        msg.header.frame_id = self.node.global_frame_id
        fill_pose(msg.pose.pose, pose)
        cov = np.zeros((6, 6))
        cov[:2, :2] = covariance[:2, :2]
        cov[5, 5] = covariance[2, 2]
        msg.pose.covariance = cov.ravel().tolist()
        self.pose_pub.publish(msg)
        if self.cloud_pub.get_num_connections() == 0:
            return
        self.cloud_pub.publish(PlanarPoseArray(msg.header, cloud))


def build(given: dict[str, Any]) -> LocalizerNode:
    """The localizer of the private parameters `given` (rospy.get_param("~")), started;
    `MrsError` for a bad parameter or map. `main` and the one-process `robot` node call it."""
    for line in parameter_warnings(NODE, given, known_parameters(), AMCL_UNIMPLEMENTED):
        rospy.logwarn(line)     # unknown (the nearest known name) or amcl's, not implemented
    node = read_node_config(given, robot_frames())
    mcl = read_mcl_config(given)
    grid = get_map(node.map)
    localizer = LocalizerNode(node, mcl, grid)
    rospy.loginfo("localizer: %d x %d map, %d particles at (%.2f, %.2f, %.2f)",
                  grid.width, grid.height, mcl.max_particles, mcl.initial_pose_x,
                  mcl.initial_pose_y, mcl.initial_pose_a)
    return localizer


def main() -> None:
    run_node(rospy, NODE, "mrs_executor.navigation", build)
