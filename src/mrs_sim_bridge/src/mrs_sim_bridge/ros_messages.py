"""Pre-allocated ROS messages of the bridge, filled in place from the simulation's state.

One message object per robot and topic is made once; publishing only overwrites numbers,
so a step costs no message construction. rospy serialises a message inside `publish`, so
reusing the object for the next step is safe.
"""

import math

import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from mrs_msgs.msg import Propositions, SimEvent

NS = 1_000_000_000
UNUSED = 1e6            # covariance of the dimensions a planar robot does not move in


def stamp(time_ns):
    return rospy.Time(time_ns // NS, time_ns % NS)


def set_yaw(q, yaw):
    q.x = q.y = 0.0
    q.z, q.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)


class RobotMessages:
    """The messages of one robot: odom, ground truth, scan, and its odom -> base_link tf."""

    def __init__(self, name, laser_config, scan_rate):
        self.odom = Odometry()
        self.odom.header.frame_id = f"{name}/odom"
        self.odom.child_frame_id = f"{name}/base_link"
        self.truth = Odometry()
        self.truth.header.frame_id = "map"
        self.truth.child_frame_id = f"{name}/base_link"
        self.tf = TransformStamped()
        self.tf.header.frame_id = f"{name}/odom"
        self.tf.child_frame_id = f"{name}/base_link"
        self.scan = LaserScan()
        c = laser_config
        s = self.scan
        s.header.frame_id = f"{name}/base_scan"
        s.angle_min, s.angle_max, s.angle_increment = c.angle_min, c.angle_max, c.angle_increment
        s.time_increment = 0.0                  # all beams of a scan are taken at once
        s.scan_time = 1.0 / scan_rate
        s.range_min, s.range_max = c.range_min, c.range_max
        self.pose_cov = [0.0] * 36
        for i in (14, 21, 28):
            self.pose_cov[i] = UNUSED
        self.twist_cov = list(self.pose_cov)

    def fill_odom(self, t, odometry, dt):
        """Odometry in R/odom and its transform, from an `odometry.Odometry`."""
        x, y, yaw = odometry.pose
        v, w = odometry.twist
        m = self.odom
        m.header.stamp = t
        p = m.pose.pose
        p.position.x, p.position.y = x, y
        set_yaw(p.orientation, yaw)
        cov = self.pose_cov
        cov[0] = cov[7] = odometry.var_trans + 1e-6
        cov[35] = odometry.var_rot + 1e-6
        m.pose.covariance = cov
        m.twist.twist.linear.x, m.twist.twist.angular.z = v, w
        n = odometry.noise
        tc = self.twist_cov
        tc[0] = n.sigma_trans ** 2 * abs(v) / max(dt, 1e-9) + 1e-6
        tc[7] = 1e-6
        tc[35] = (n.sigma_rot ** 2 * abs(w) + n.sigma_rot_per_m ** 2 * abs(v)) / max(dt, 1e-9) + 1e-6
        m.twist.covariance = tc
        tf = self.tf
        tf.header.stamp = t
        tf.transform.translation.x, tf.transform.translation.y = x, y
        set_yaw(tf.transform.rotation, yaw)
        return m

    def fill_truth(self, t, robot):
        """Ground truth in `map` from a `simulation.RobotState`."""
        m = self.truth
        m.header.stamp = t
        p = m.pose.pose
        p.position.x, p.position.y = robot.x, robot.y
        set_yaw(p.orientation, robot.yaw)
        v, lateral, w = robot.body_twist()
        m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.angular.z = v, lateral, w
        return m

    def fill_scan(self, t, ranges):
        self.scan.header.stamp = t
        self.scan.ranges = ranges.tolist()
        return self.scan


def clock(time_ns, msg=None):
    msg = msg or Clock()
    msg.clock = stamp(time_ns)
    return msg


def static_transforms(names, laser_height):
    """The latched /tf_static message: R/base_link -> R/base_scan for every robot."""
    out = []
    for name in names:
        tf = TransformStamped()
        tf.header.frame_id = f"{name}/base_link"
        tf.child_frame_id = f"{name}/base_scan"
        tf.transform.translation.z = laser_height
        tf.transform.rotation.w = 1.0
        out.append(tf)
    return TFMessage(out)


def propositions(t, robot, values, region):
    msg = Propositions()
    msg.header.stamp = t
    msg.robot = robot
    msg.names = list(values)
    msg.values = [bool(v) for v in values.values()]
    msg.region = region
    msg.state = -1
    return msg


def sim_event(event):
    msg = SimEvent()
    msg.header.stamp = stamp(int(round(event.time * NS)))
    msg.header.frame_id = "map"
    msg.kind, msg.object, msg.object_type = event.kind, event.object, event.object_type
    msg.robot, msg.region, msg.detail = event.robot, event.region, event.detail
    msg.position.x, msg.position.y = event.x, event.y
    return msg


def occupancy_grid(occupancy):
    """The map as a nav_msgs/OccupancyGrid in frame `map` (row 0 at the origin)."""
    msg = OccupancyGrid()
    msg.header.frame_id = "map"
    info = msg.info
    info.resolution = occupancy.resolution
    info.width, info.height = occupancy.width, occupancy.height
    ox, oy, yaw = occupancy.origin
    info.origin.position.x, info.origin.position.y = ox, oy
    set_yaw(info.origin.orientation, yaw)
    msg.data = occupancy.data.ravel().tolist()
    return msg
