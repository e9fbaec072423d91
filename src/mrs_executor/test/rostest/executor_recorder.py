"""Records what an executor publishes, for the executor rostests (imported by their scripts)."""

import threading

import rospy
from actionlib_msgs.msg import GoalID

from mrs_msgs.msg import ExecutorStatus, NavigateActionGoal, Propositions


class Recorder:
    """Every /R/props (consecutive duplicates dropped), /R/status, navigation goal, and the
    cancels of navigation goals (how an executor stops its robot: the navigation server
    stops it; the executor publishes no cmd_vel)."""

    def __init__(self, robot, gate_sensors=True):
        self.robot = robot
        self.lock = threading.Lock()
        self.props = []       # (state, region, {action: value})
        self.statuses = []    # ExecutorStatus
        self.goals = []       # region names
        self.stops = 0        # cancels on /R/navigate/cancel
        rospy.Subscriber(f"/{robot}/props", Propositions, self._on_props, queue_size=100)
        rospy.Subscriber(f"/{robot}/status", ExecutorStatus, self._on_status, queue_size=100)
        rospy.Subscriber(f"/{robot}/navigate/goal", NavigateActionGoal, self._on_goal, queue_size=100)
        rospy.Subscriber(f"/{robot}/navigate/cancel", GoalID, self._on_cancel, queue_size=100)
        if gate_sensors:
            # Scripted sensors wait for this subscriber too (wait_for_subscribers: 2), so the
            # script starts once the executor's first, latched messages are recorded.
            self.wait_until(lambda r: r.props and r.statuses, 30.0)
            self._sensors = rospy.Subscriber(f"/{robot}/sensors", Propositions, lambda m: None)

    def _on_props(self, msg):
        entry = (msg.state, msg.region, dict(zip(msg.names, msg.values)))
        with self.lock:
            if not self.props or self.props[-1] != entry:
                self.props.append(entry)

    def _on_status(self, msg):
        with self.lock:
            self.statuses.append(msg)

    def _on_goal(self, msg):
        with self.lock:
            self.goals.append(msg.goal.region)

    def _on_cancel(self, msg):
        with self.lock:
            self.stops += 1

    def wait_until(self, predicate, timeout):
        """Poll `predicate(self)` (under the lock) until true or `timeout` [s] wall time."""
        deadline = rospy.get_rostime() + rospy.Duration(timeout)
        while not rospy.is_shutdown():
            with self.lock:
                if predicate(self):
                    return True
            if rospy.get_rostime() > deadline:
                return False
            rospy.sleep(0.05)
        return False


def status_matches(msg, want):
    """Whether ExecutorStatus `msg` has the fields of `want` (a dict; `error` and `trigger`
    match as substrings, "" only "", `waiting_for` as a list)."""
    for key, value in want.items():
        got = getattr(msg, key)
        if key in ("error", "trigger"):
            if (value not in got) if value else got:
                return False
        elif key == "waiting_for":
            if list(got) != list(value):
                return False
        elif got != value:
            return False
    return True
