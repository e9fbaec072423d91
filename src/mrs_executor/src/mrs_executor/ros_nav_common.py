"""What the localizer and navigator nodes share: maps from nav_msgs/OccupancyGrid,
poses from and to tf messages, and a tf listener on a robot's own tf topic (their
`~params`, `ParamError` and logging to rosout are every node's: `mrs_synthesis.node_edge`)."""

from __future__ import annotations

import struct
import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseArray, TransformStamped
from nav_msgs.msg import OccupancyGrid
from tf2_msgs.msg import TFMessage

from mrs_synthesis.maps.occupancy import OccupancyMap, load_map
from mrs_synthesis.node_edge import ParamError

from . import ros_clock
from .navigation.pose2d import quaternion_from_yaw, yaw_from_quaternion

# ~time_source of the navigator and the executor: "clock", rospy's /clock; "tf", the
# stamps of the robot's odometry transform on ~tf_topic (`time_from`)
TIME_SOURCES = ("clock", "tf")


def occupancy_from_msg(msg):
    """An OccupancyMap from a nav_msgs/OccupancyGrid."""
    info = msg.info
    data = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
    q = info.origin.orientation
    origin = (info.origin.position.x, info.origin.position.y,
              yaw_from_quaternion(q.x, q.y, q.z, q.w))
    return OccupancyMap(data, info.resolution, origin)


_SHARED_BUFFERS: dict[str, tuple[tf2_ros.Buffer, tf2_ros.TransformListener]] = {}
_SHARED_LOCK = threading.Lock()


def shared_tf_buffer(topic="/tf"):
    """The process's tf buffer for `topic` (resolved in the node's namespace) and
    `/tf_static`, filled by one listener (`listen_tf`) made at the first call: a robot's
    navigator and executor in one process (`mrs_executor robot`) share it, so each
    transform is converted and stored once, not once per part."""
    name = rospy.resolve_name(topic)
    with _SHARED_LOCK:
        if name not in _SHARED_BUFFERS:
            buffer = tf2_ros.Buffer()
            _SHARED_BUFFERS[name] = (buffer, listen_tf(buffer, topic))
        return _SHARED_BUFFERS[name][0]


def time_from(source, topic, base_frame, node):
    """A node's `~time_source`: with "tf", under /use_sim_time, the process takes its
    simulated time from the stamps of the transforms to `base_frame` (the robot's
    odometry, `R1/odom -> R1/base_link`) on `topic` instead of from /clock
    (`ros_clock.follow_tf`); the process's shared tf listener on `topic` comes first.
    ParamError when another part of the process follows other transforms."""
    if source != "tf":
        return
    shared_tf_buffer(topic)
    try:
        ros_clock.follow_tf(topic, base_frame)
    except ValueError as exc:
        raise ParamError("time_source", str(exc), node) from None


def listen_tf(buffer, topic="/tf"):
    """A tf listener filling `buffer` from `topic` and `/tf_static`: tf2_ros's own
    listener for `/tf`; for another topic (a robot's own, `tf` in its namespace, where
    the simulator bridge and its localizer publish only that robot's transforms when
    run_mission asks them to) one that does what tf2_ros's does, on that topic."""
    if rospy.resolve_name(topic) == "/tf":
        return tf2_ros.TransformListener(buffer)
    return _TopicListener(buffer, topic)


class _TopicListener(tf2_ros.TransformListener):
    """tf2_ros's listener with its dynamic transforms read from `topic` instead of /tf:
    its callbacks (the authority, the reset when time jumps back) and `unregister` are
    tf2_ros's; only the subscriptions, which its constructor makes to /tf, are made here."""

    def __init__(self, buffer, topic):     # not super().__init__: it subscribes to /tf
        self.buffer = buffer
        self.last_update = rospy.Time.now()
        self.last_update_lock = threading.Lock()
        self.tf_sub = rospy.Subscriber(topic, TFMessage, self.callback)
        self.tf_static_sub = rospy.Subscriber("/tf_static", TFMessage, self.static_callback)


def get_map(path, topic="/map", timeout=30.0):
    """The map: from the map_server YAML `path` when given, else the first message on the
    latched `topic` (waiting up to `timeout` [s] of wall time). FileError when the file
    is bad; ParamError when no map arrives."""
    if path:
        return load_map(path)
    rospy.loginfo("waiting for a map on %s", topic)
    try:
        msg = rospy.wait_for_message(topic, OccupancyGrid, timeout=timeout)
    except rospy.ROSException:
        raise ParamError("map", f"not given, and no map on {topic} within {timeout:.0f} s") from None
    return occupancy_from_msg(msg)


TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException,
             tf2_ros.ExtrapolationException)


def robot_transform(buffer, global_frame, base_frame, odom_frame, timeout=None):
    """The transform `global_frame` <- `base_frame` of the robot as it is now: its latest
    odometry (`odom_frame` <- `base_frame`) under the localizer's latest correction
    (`global_frame` <- `odom_frame`), tf2's `lookup_transform_full` with the odometry
    frame fixed. A plain lookup at the latest time would give the pose of the latest
    instant both links share, the localizer's last scan: a localizer that runs late (it
    is, when its machine is busy) would hand the controller a pose as old as that scan,
    and a robot turning on the spot on it overshoots and swings. Without an odometry
    frame (`odom_frame` "", or not in the tree) it is that plain lookup, which alone waits
    up to `timeout` (a rospy.Duration; none by default) for the transform to come.
    Raises tf2_ros's lookup errors (`TF_ERRORS`)."""
    latest = rospy.Time(0)
    if odom_frame and odom_frame not in (global_frame, base_frame):
        try:
            return buffer.lookup_transform_full(global_frame, latest, base_frame, latest,
                                                odom_frame)
        except TF_ERRORS:
            pass
    return buffer.lookup_transform(global_frame, base_frame, latest,
                                   rospy.Duration(0) if timeout is None else timeout)


def pose_of(transform):
    """(x, y, yaw) of a geometry_msgs/Transform."""
    t, q = transform.translation, transform.rotation
    return t.x, t.y, yaw_from_quaternion(q.x, q.y, q.z, q.w)


def pose_of_msg(pose):
    """(x, y, yaw) of a geometry_msgs/Pose."""
    p, q = pose.position, pose.orientation
    return p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w)


def fill_pose(msg_pose, pose):
    """Write (x, y, yaw) into a geometry_msgs/Pose."""
    msg_pose.position.x, msg_pose.position.y = float(pose[0]), float(pose[1])
    msg_pose.position.z = 0.0
    q = quaternion_from_yaw(float(pose[2]))
    o = msg_pose.orientation
    o.x, o.y, o.z, o.w = q


class PlanarPoseArray(PoseArray):
    """A geometry_msgs/PoseArray of planar poses, the rows (x, y, yaw) of an array,
    serialized at once: the bytes of the PoseArray with one Pose per row (z 0, the
    rotation about z), without making a Python Pose for each: a localizer's cloud of
    2,000 particles takes 0.1 ms, where Pose by Pose took 7.7 ms on a quiet machine (and
    about 50 under load), under the filter's lock. Only for publishing: `poses` stays
    empty. (No `__slots__` of its own: genpy reads the fields from PoseArray's.)"""

    def __init__(self, header, planar):
        super().__init__(header=header, poses=[])
        self.planar = np.asarray(planar, dtype=float).reshape(-1, 3)

    def serialize(self, buff):
        h = self.header
        frame = h.frame_id.encode()
        buff.write(struct.pack(f"<3II{len(frame)}sI", h.seq, h.stamp.secs, h.stamp.nsecs,
                               len(frame), frame, len(self.planar)))
        rows = np.zeros((len(self.planar), 7), dtype="<f8")   # x y z, qx qy qz qw
        rows[:, 0:2] = self.planar[:, 0:2]
        half = self.planar[:, 2] / 2.0
        rows[:, 5], rows[:, 6] = np.sin(half), np.cos(half)
        buff.write(rows.tobytes())


def transform_msg(parent, child, pose, stamp):
    """A TransformStamped parent -> child for (x, y, yaw)."""
    msg = TransformStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = parent
    msg.child_frame_id = child
    msg.transform.translation.x, msg.transform.translation.y = float(pose[0]), float(pose[1])
    q = quaternion_from_yaw(float(pose[2]))
    r = msg.transform.rotation
    r.x, r.y, r.z, r.w = q
    return msg


def robot_frames(default_prefix=None):
    """The robot's frame prefix: its namespace without slashes (`R1` in /R1), as the
    simulator bridge names its frames (`R1/odom`, `R1/base_link`)."""
    if default_prefix is not None:
        return default_prefix
    return rospy.get_namespace().strip("/")

