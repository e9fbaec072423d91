"""`mission_report`: turn a mission's bag into pictures and a summary.

    rosrun mrs_mission mission_report BAG -o DIR

Reads the bag with the rosbag API (no master needed), converts each message into the
ROS-free records of `mrs_mission.records` (`to_record`, also used by the runner's monitor),
and hands them to `mrs_mission.report.write_report`, which writes DIR/map.png,
DIR/timeline.png, DIR/report.md and DIR/report.json. The spec and scenario come from the
bag's /mission/info (run_mission writes it); `--spec` and `--scenario` override them.
Exit status 0, or 2 with one error line (a missing or unreadable bag, a bag without
/mission/info and no --spec).
"""

import argparse
import math
import sys

from mrs_synthesis.errors import FileError, MrsError, internal_error
from mrs_synthesis.files import loads_json

from .records import Event, NavGoal, Pose, Props, Recording, Status

RESULT_REASONS = ("SUCCEEDED", "NO_PATH", "BLOCKED", "LOCALIZATION_LOST", "PREEMPTED",
                  "INVALID_GOAL")
PREEMPTED_STATES = (2, 6, 8)     # actionlib_msgs/GoalStatus PREEMPTED, PREEMPTING, RECALLED


def _t(header, fallback):
    t = header.stamp.to_sec()
    return t if t > 0.0 else fallback


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def status(m, t=0.0):
    return Status(_t(m.header, t), m.robot, m.phase, m.state, m.goal, m.region, m.from_state,
                  m.to_state, m.trigger, dict(zip(m.input_names, m.input_values)),
                  tuple(m.waiting_for), m.error, m.assumption, m.assumption_location)


def props(m, t=0.0, seq=-1):
    return Props(_t(m.header, t), m.robot, dict(zip(m.names, m.values)), m.region, m.state,
                 recv=t, seq=seq)


def event(m, t=0.0):
    return Event(_t(m.header, t), m.kind, m.object, m.object_type, m.robot, m.region,
                 m.position.x, m.position.y, m.detail)


def nav_goal(m, robot, t=0.0):
    return NavGoal(_t(m.header, t), robot, m.goal.region)


def nav_result(m, robot, t=0.0):
    r = m.result
    if m.status.status in PREEMPTED_STATES:
        outcome = "PREEMPTED"
    elif r.success:
        outcome = "SUCCEEDED"
    else:
        outcome = RESULT_REASONS[r.reason] if r.reason < len(RESULT_REASONS) else str(r.reason)
    return NavGoal(_t(m.header, t), robot, "", outcome, r.message)


def odom_pose(m, robot, t=0.0, seq=-1):
    p = m.pose.pose
    return Pose(_t(m.header, t), robot, p.position.x, p.position.y, _yaw(p.orientation), recv=t,
                seq=seq)


def _robot_of(topic):
    parts = topic.strip("/").split("/")
    return parts[0], "/".join(parts[1:])


def to_record(topic, msg, t, seq=-1):
    """(kind, record) for a message of the bag (the `seq`-th), or None for topics the report
    ignores."""
    if topic == "/sim/events":
        return "events", event(msg, t)
    robot, rest = _robot_of(topic)
    if rest == "props":
        return "props", props(msg, t, seq)
    if rest == "sensors":
        return "sensors", props(msg, t, seq)
    if rest == "status":
        return "status", status(msg, t)
    if rest == "ground_truth":
        return "truth", odom_pose(msg, robot, t, seq)
    if rest == "amcl_pose":
        return "localized", odom_pose(msg, robot, t)
    if rest == "navigate/goal":
        return "navigation", nav_goal(msg, robot, t)
    if rest == "navigate/result":
        return "navigation", nav_result(msg, robot, t)
    return None


def _wanted(topic):
    """Whether the report reads `topic` (not /tf, /clock, odometry, plans, scans)."""
    if topic in ("/sim/events", "/mission/info"):
        return True
    rest = _robot_of(topic)[1]
    return rest in ("props", "sensors", "status", "ground_truth", "amcl_pose", "navigate/goal",
                    "navigate/result")


def read_bag(path):
    """The `Recording` of a bag; FileError when it cannot be read."""
    import rosbag
    try:
        bag = rosbag.Bag(path)
    except (OSError, rosbag.ROSBagException) as exc:
        raise FileError(path, f"cannot read the bag: {exc}") from None
    rec = Recording()
    with bag:
        info = bag.get_type_and_topic_info()
        rec.topics = {name: t.message_count for name, t in info.topics.items()}
        if rec.topics:
            rec.end_time = bag.get_end_time()
        wanted = [t for t in rec.topics if _wanted(t)]
        for seq, (topic, msg, stamp) in enumerate(bag.read_messages(topics=wanted)):
            t = stamp.to_sec()
            rec.end_time = max(rec.end_time, t)
            if topic == "/mission/info":
                rec.info = _info(path, msg.data)
                continue
            got = to_record(topic, msg, t, seq)
            if got is not None:
                rec.add(*got)
    rec.sort()
    return rec


def _info(path, text):
    try:
        data = loads_json(text, path)
    except MrsError:
        raise FileError(path, "/mission/info is not JSON") from None
    if not isinstance(data, dict):
        raise FileError(path, "/mission/info is not a JSON object")
    return data


def build_parser():
    p = argparse.ArgumentParser(prog="mission_report", description=__doc__.split("\n\n")[0])
    p.add_argument("bag", help="the mission's bag (run_mission --bag)")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="where to write")
    p.add_argument("--spec", help="the .mrs spec (default: the bag's /mission/info)")
    p.add_argument("--scenario", help="the scenario (default: the bag's /mission/info)")
    return p


def main(argv=None):
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    from .report import write_report
    try:
        rec = read_bag(args.bag)
        for key in ("spec", "scenario"):
            if getattr(args, key):
                rec.info[key] = getattr(args, key)
        if not rec.info.get("spec"):
            raise FileError(args.bag, "no /mission/info in the bag; give --spec and --scenario")
        files = write_report(rec, args.output)
    except MrsError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except Exception as exc:            # a bug: one line, exit 2
        print(internal_error(exc, f"reporting on {args.bag}"), file=sys.stderr)
        return 2
    for f in files:
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
