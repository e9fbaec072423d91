"""The parts of the localizer and navigator nodes that need no ROS master: their
parameters, maps from OccupancyGrid messages, odometry lookup at scan times."""

import math

import numpy as np
import pytest
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid

from mrs_executor import ros_localizer, ros_navigator
from mrs_executor.navigation.pose2d import compose, inverse, quaternion_from_yaw
from mrs_executor.ros_localizer import OdometryHistory
from mrs_executor.ros_nav_common import occupancy_from_msg, pose_of, robot_transform
from mrs_synthesis.errors import MrsError
from mrs_synthesis.node_edge import ParamError, convert


@pytest.mark.parametrize("raw, kind, want", [
    (3, float, 3.0), ("0.5", float, 0.5), (7, int, 7), (7.0, int, 7), (True, bool, True),
    ("false", bool, False), ("R1/odom", str, "R1/odom")])
def test_convert_accepts(raw, kind, want):
    got = convert("x", raw, kind)
    assert got == want and type(got) is kind, got


@pytest.mark.parametrize("raw, kind, message", [
    ("fast", float, "~max_vel_x: must be a number, got 'fast'"),
    (2.5, int, "~max_vel_x: must be an integer, got 2.5"),
    (True, float, "~max_vel_x: must be a number, got True"),
    (float("nan"), float, "~max_vel_x: must be a number, got nan"),
    ("maybe", bool, "~max_vel_x: must be true or false, got 'maybe'")])
def test_convert_rejects_with_the_param_name(raw, kind, message):
    with pytest.raises(ParamError) as err:
        convert("max_vel_x", raw, kind)
    assert str(err.value) == message, str(err.value)
    assert isinstance(err.value, MrsError)


def test_the_navigator_reads_its_configs_with_the_namespace_frames():
    node, follower, machine = ros_navigator.read_configs(
        {"max_vel_x": 0.4, "search": "astar", "keep_to_regions": "false"}, "R1")
    assert (node.base_frame_id, node.odom_frame_id, node.search, node.controller_frequency) == \
        ("R1/base_link", "R1/odom", "astar", 10.0)
    assert (follower.max_vel_x, machine.keep_to_regions) == (0.4, False)


@pytest.mark.parametrize("given, message", [
    ({"search": "bfs"}, "navigator: ~search: must be one of dijkstra, astar, got 'bfs'"),
    ({"controller_frequency": 0}, "navigator: ~controller_frequency: must be > 0, got 0"),
    ({"lookahead": "far"}, "navigator: ~lookahead: must be a number, got 'far'")])
def test_a_bad_navigator_parameter_is_one_line_naming_it(given, message):
    with pytest.raises(ParamError) as err:
        ros_navigator.read_configs(given, "R1")
    assert str(err.value) == message, str(err.value)


def test_the_localizer_checks_the_filter_parameters_together():
    node = ros_localizer.read_node_config({"seed": 3}, "R2")
    assert (node.odom_frame_id, node.base_frame_id, node.seed) == ("R2/odom", "R2/base_link", 3)
    with pytest.raises(ParamError) as err:
        ros_localizer.read_mcl_config({"min_particles": 10, "max_particles": 5})
    assert str(err.value).startswith("localizer: ~min_particles: need 1 <= min_particles"), \
        str(err.value)


def test_occupancy_grid_message_becomes_the_same_map():
    msg = OccupancyGrid()
    msg.info.width, msg.info.height, msg.info.resolution = 3, 2, 0.1
    msg.info.origin.position.x, msg.info.origin.position.y = -1.0, 2.0
    o = msg.info.origin.orientation
    o.x, o.y, o.z, o.w = quaternion_from_yaw(0.25)
    msg.data = [0, 100, -1, 0, 0, 100]  # row-major from the origin: bottom row first
    grid = occupancy_from_msg(msg)
    assert grid.data.tolist() == [[0, 100, -1], [0, 0, 100]]
    assert grid.origin == pytest.approx((-1.0, 2.0, 0.25)) and grid.resolution == 0.1


def test_odometry_history_interpolates_at_scan_times():
    history = OdometryHistory(span=1.0)
    history.add(10.0, (0.0, 0.0, 3.1))
    history.add(10.1, (0.1, 0.2, -3.1))  # across the +-pi seam
    x, y, yaw = history.at(10.05)
    assert (x, y) == pytest.approx((0.05, 0.1)) and abs(abs(yaw) - math.pi) < 1e-9, yaw
    assert history.at(9.9) is None        # before the history
    assert history.at(10.12) == (0.1, 0.2, -3.1)  # just past its end: the last pose
    assert history.at(10.5) is None        # too far past it
    history.add(11.5, (1.0, 0.0, 0.0))
    assert history.times[0] == 11.5 and history.reached(11.5) and not history.reached(11.6)


def test_map_to_odom_composes_back_to_the_estimate():
    estimate, odom = (2.0, 1.0, 0.5), (0.7, -0.3, -1.2)
    map_to_odom = compose(estimate, inverse(odom))
    assert np.allclose(compose(map_to_odom, odom), estimate), compose(map_to_odom, odom)


def test_one_tf_buffer_per_topic_is_shared_within_a_process(monkeypatch):
    """The navigator and the executor of one robot process read tf through one buffer
    and one listener per topic (each transform converted and stored once)."""
    from mrs_executor import ros_nav_common
    made = []
    monkeypatch.setattr(ros_nav_common, "_SHARED_BUFFERS", {})
    monkeypatch.setattr(ros_nav_common.tf2_ros, "Buffer", object)   # its debug service needs a master
    monkeypatch.setattr(ros_nav_common, "listen_tf",
                        lambda buffer, topic: made.append((buffer, topic)) or object())
    first = ros_nav_common.shared_tf_buffer("/R1/tf")
    assert ros_nav_common.shared_tf_buffer("/R1/tf") is first
    other = ros_nav_common.shared_tf_buffer("/R2/tf")
    assert other is not first
    assert [(b is first, t) for b, t in made] == [(True, "/R1/tf"), (False, "/R2/tf")]


def test_a_planar_pose_array_serializes_as_the_pose_array_of_its_rows():
    """The localizer's particle cloud, packed at once, is the PoseArray of one Pose per
    particle, and reads back as those poses."""
    import io

    import rospy
    from geometry_msgs.msg import Pose, PoseArray
    from std_msgs.msg import Header

    from mrs_executor.ros_nav_common import PlanarPoseArray, fill_pose
    rows = np.array([[1.5, -2.0, 0.0], [0.25, 3.0, math.pi / 3], [-4.0, 0.5, -2.9]])
    header = Header(seq=7, stamp=rospy.Time(12, 340000000), frame_id="map")
    slow = PoseArray(header=header)
    for row in rows:
        pose = Pose()
        fill_pose(pose, row)
        slow.poses.append(pose)
    want, got = io.BytesIO(), io.BytesIO()
    slow.serialize(want)
    PlanarPoseArray(header, rows).serialize(got)
    # the header and the count byte for byte; the 7 doubles of each pose to the last bit
    # or so (numpy's sin and cos may round otherwise than math's)
    head = len(got.getvalue()) - 7 * 8 * len(rows)
    assert got.getvalue()[:head] == want.getvalue()[:head]
    assert np.allclose(np.frombuffer(got.getvalue()[head:], "<f8"),
                       np.frombuffer(want.getvalue()[head:], "<f8"), rtol=1e-15, atol=1e-15)
    back = PoseArray().deserialize(got.getvalue())
    assert back.header.frame_id == "map" and back.header.stamp == rospy.Time(12, 340000000)
    read = [(p.position.x, p.position.y, 2 * math.atan2(p.orientation.z, p.orientation.w))
            for p in back.poses]
    assert np.allclose(read, rows)
    empty = io.BytesIO()
    PlanarPoseArray(header, np.zeros((0, 3))).serialize(empty)
    assert PoseArray().deserialize(empty.getvalue()).poses == []


def _buffer_with_a_late_localizer():
    """map -> R1/odom last at t = 1 s (a localizer that has not caught up); the odometry
    R1/odom -> R1/base_link from 1 to 2 s, the robot driving 0.1 m and turning 0.1 rad
    every 0.1 s."""
    buffer = tf2_ros.Buffer(debug=False)      # its debug service needs a master

    def put(parent, child, t, x, yaw):
        m = TransformStamped()
        m.header.frame_id, m.child_frame_id = parent, child
        m.header.stamp = rospy.Time.from_sec(t)
        m.transform.translation.x = x
        m.transform.rotation.z, m.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        buffer.set_transform(m, "test")
    put("map", "R1/odom", 1.0, 1.0, 0.5)
    for i in range(11):
        put("R1/odom", "R1/base_link", 1.0 + 0.1 * i, 0.1 * i, 0.1 * i)
    return buffer


def test_the_robots_pose_is_its_latest_odometry_under_the_latest_correction():
    """A plain lookup at the latest time gives the pose of the localizer's last scan (1 s
    old here); `robot_transform` gives the latest odometry (x 1.0, yaw 1.0 in odom) under
    the latest map -> odom (x 1.0, yaw 0.5): the controller sees the robot where it is."""
    buffer = _buffer_with_a_late_localizer()
    want = compose((1.0, 0.0, 0.5), (1.0, 0.0, 1.0))
    got = pose_of(robot_transform(buffer, "map", "R1/base_link", "R1/odom").transform)
    assert got == pytest.approx(want)
    stale = pose_of(buffer.lookup_transform("map", "R1/base_link", rospy.Time(0)).transform)
    assert stale == pytest.approx((1.0, 0.0, 0.5))


@pytest.mark.parametrize("odom", ["", "R1/no_such_frame", "map"])
def test_without_an_odometry_frame_the_robots_pose_is_the_plain_lookup(odom):
    got = pose_of(robot_transform(_buffer_with_a_late_localizer(), "map", "R1/base_link",
                                  odom).transform)
    assert got == pytest.approx((1.0, 0.0, 0.5))
