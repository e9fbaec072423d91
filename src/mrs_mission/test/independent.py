"""An independent reading of a mission bag, for the tests of the continuous check: only
rosbag, the message fields and the regions file's polygons, none of the report's code."""

import math

import rosbag

from mrs_synthesis.maps.regions import load_regions, points_in_polygon


def outside(path, regions_file, robot, action, region):
    """[(start, end)] of the times `action` was published true on /robot/props while the
    robot's ground-truth position lay outside `region`, at the ground truth's rate."""
    polygon = load_regions(regions_file)[region].polygon
    on, out, start, last = False, [], None, None
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=[f"/{robot}/props", f"/{robot}/ground_truth"]):
            t = msg.header.stamp.to_sec()
            if topic.endswith("props"):
                on = dict(zip(msg.names, msg.values)).get(action, False)
                continue
            p = msg.pose.pose.position
            bad = on and not points_in_polygon([[p.x, p.y]], polygon)[0]
            if bad and start is None:
                start = t
            elif not bad and start is not None:
                out.append((start, t))
                start = None
            last = t
    if start is not None:
        out.append((start, last))
    return out


def sensor_changes(path, robot, name):
    """[(t, value)] of each change of sensor `name` on /robot/sensors (not the first value)."""
    out, last = [], None
    with rosbag.Bag(path) as bag:
        for _, msg, _ in bag.read_messages(topics=[f"/{robot}/sensors"]):
            v = dict(zip(msg.names, msg.values)).get(name)
            if v is None:
                continue
            if last is not None and v != last:
                out.append((msg.header.stamp.to_sec(), v))
            last = v
    return out


def first_published(path, robot, action, value, after):
    """When /robot/props first showed `action` = `value` at or after time `after`."""
    with rosbag.Bag(path) as bag:
        for _, msg, _ in bag.read_messages(topics=[f"/{robot}/props"]):
            t = msg.header.stamp.to_sec()
            if t >= after - 0.02 and dict(zip(msg.names, msg.values)).get(action) == value:
                return t
    return None


def moving_at(path, robot, t, speed=0.02):
    """Whether the robot was moving at time t on ground truth: the speed of its last
    /robot/ground_truth message before t above `speed` [m/s]. (Not the executor's status
    phase: ground truth is what the robot did, the phase what its executor meant.)"""
    v = 0.0
    with rosbag.Bag(path) as bag:
        for _, msg, _ in bag.read_messages(topics=[f"/{robot}/ground_truth"]):
            if msg.header.stamp.to_sec() > t:
                break
            v = math.hypot(msg.twist.twist.linear.x, msg.twist.twist.linear.y)
    return v > speed
