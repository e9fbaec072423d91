#!/usr/bin/env python3
"""rostest: a robot's executor, driving through a given navigation interface, takes the
robot through the regions its automaton commands, on ground truth.

Params (of this test node):
  ~regions          the regions file
  ~truth            the robot's ground-truth topic (nav_msgs/Odometry, map frame)
  ~status           the executor's status topic (mrs_msgs/ExecutorStatus)
  ~visits           [region, ...]: the ground truth must enter them in this order
                    (consecutive duplicates of the robot's regions dropped)
  ~goal_topic, ~goal_type   the goal topic the executor must use (`navigate` or
                    `move_base`), at least one goal per visit
  ~unused_goal_topic        a goal topic that must see no goal
  ~unused_names     names no node may publish or subscribe (the defaults that remapping
                    replaced; a node that kept one would show it)
  ~publishers       [[topic, [node, ...]], ...]: the only publishers each topic may have
                    (one publisher per topic: cmd_vel only the navigator's)
  ~not_subscribing  [[topic, [node, ...]], ...]: nodes that must not subscribe to the
                    topic (a robot's nodes to /clock when they take their time from
                    odometry)
                    (Lists of pairs, not mappings: roslaunch stores a mapping's absolute
                    keys, the topics, as global parameters, so the test would read none.)
  ~timeout (200) [s of ROS time]
"""

import sys
import threading
import unittest

import rosgraph
import rospy
import rostest
from move_base_msgs.msg import MoveBaseActionGoal
from nav_msgs.msg import Odometry

from mrs_msgs.msg import ExecutorStatus, NavigateActionGoal
from mrs_synthesis.maps.regions import load_regions

GOAL_TYPES = {"navigate": NavigateActionGoal, "move_base": MoveBaseActionGoal}


def pairs(name):
    """The [[topic, [node, ...]], ...] parameter `name` ([] when not given)."""
    value = rospy.get_param(name, [])
    if not (isinstance(value, list) and all(isinstance(p, list) and len(p) == 2 for p in value)):
        raise ValueError(f"{name}: give [[topic, [node, ...]], ...], got {value!r}")
    return value


class TestMissionRegions(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.regions = load_regions(rospy.get_param("~regions"))
        self.visited = []          # regions entered, on ground truth (None: no region)
        self.halts = []
        self.goals = []
        self.unused_goals = 0
        rospy.Subscriber(rospy.get_param("~truth"), Odometry, self.on_truth, queue_size=100)
        rospy.Subscriber(rospy.get_param("~status"), ExecutorStatus, self.on_status,
                         queue_size=100)
        kind = GOAL_TYPES[rospy.get_param("~goal_type")]
        rospy.Subscriber(rospy.get_param("~goal_topic"), kind, self.on_goal, queue_size=100)
        unused = rospy.get_param("~unused_goal_topic", "")
        if unused:
            other = [t for t in GOAL_TYPES.values() if t is not kind][0]
            rospy.Subscriber(unused, other, self.on_unused_goal, queue_size=100)

    def on_truth(self, msg):
        p = msg.pose.pose.position
        region = self.regions.region_at(p.x, p.y)
        with self.lock:
            if region is not None and (not self.visited or self.visited[-1] != region):
                self.visited.append(region)

    def on_status(self, msg):
        if msg.phase == ExecutorStatus.HALTED:
            with self.lock:
                self.halts.append(msg.error)

    def on_goal(self, msg):
        with self.lock:
            self.goals.append(msg)

    def on_unused_goal(self, _msg):
        with self.lock:
            self.unused_goals += 1

    def visits_done(self, visits):
        i = 0
        for region in self.visited:
            if i < len(visits) and region == visits[i]:
                i += 1
        return i

    def test_robot_visits_its_regions(self):
        visits = rospy.get_param("~visits")
        deadline = rospy.get_time() + rospy.get_param("~timeout", 200.0)
        while not rospy.is_shutdown() and rospy.get_time() < deadline:
            with self.lock:
                if self.visits_done(visits) == len(visits) or self.halts:
                    break
            rospy.sleep(0.2)
        with self.lock:
            visited, halts, goals = list(self.visited), list(self.halts), list(self.goals)
            unused = self.unused_goals
        rospy.loginfo("visited on ground truth: %s; %d goals", visited, len(goals))
        self.assertEqual(halts, [], "the executor halted")
        self.assertEqual(self.visits_done(visits), len(visits),
                         f"ground truth visited {visited}, expected {visits} in order")
        self.assertGreaterEqual(len(goals), len(visits) - 1, goals)
        self.assertEqual(unused, 0, "goals on the interface the executor must not use")
        if rospy.get_param("~goal_type") == "move_base":
            for msg in goals:            # pose goals in the map frame, inside a region
                p = msg.goal.target_pose.pose.position
                self.assertEqual(msg.goal.target_pose.header.frame_id, "map")
                self.assertIsNotNone(self.regions.region_at(p.x, p.y), (p.x, p.y))
        self.check_unused_names()

    def check_unused_names(self):
        master = rosgraph.Master(rospy.get_name())
        publishers, subscribers, _ = master.getSystemState()
        used = {topic: nodes for topic, nodes in publishers + subscribers if nodes}
        for name in rospy.get_param("~unused_names", []):
            self.assertNotIn(name, used, f"{name} is still used by {used.get(name)}")
        published = dict(publishers)
        for topic, nodes in pairs("~publishers"):
            self.assertEqual(sorted(published.get(topic, [])), sorted(nodes), topic)
        subscribed = dict(subscribers)
        running = {n for _, ns in publishers for n in ns}
        for topic, nodes in pairs("~not_subscribing"):
            for node in nodes:
                self.assertIn(node, running)        # so that its absence below means something
                self.assertNotIn(node, subscribed.get(topic, []), f"{node} subscribes to {topic}")


if __name__ == "__main__":
    rospy.init_node("test_mission_regions")
    rostest.rosrun("mrs_mission", "mission_regions", TestMissionRegions, sys.argv)
