"""What the localizer and navigator nodes share: maps from nav_msgs/OccupancyGrid and
poses from and to tf messages (their `~params`, `ParamError` and logging to rosout are every
node's: `mrs_synthesis.node_edge`)."""

from __future__ import annotations

import numpy as np
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid

from mrs_synthesis.maps.occupancy import OccupancyMap, load_map
from mrs_synthesis.node_edge import ParamError

from .navigation.pose2d import quaternion_from_yaw, yaw_from_quaternion


def occupancy_from_msg(msg):
    """An OccupancyMap from a nav_msgs/OccupancyGrid."""
    info = msg.info
    data = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
    q = info.origin.orientation
    origin = (info.origin.position.x, info.origin.position.y,
              yaw_from_quaternion(q.x, q.y, q.z, q.w))
    return OccupancyMap(data, info.resolution, origin)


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

