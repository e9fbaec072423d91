#!/usr/bin/env python3
"""rostest: R1 reaches every region of maps/home through /R1/navigate, and the localizer's
map -> R1/base_link stays within 0.15 m of /R1/ground_truth the whole way; an unknown
region is INVALID_GOAL; a cancel stops the robot; the tf tree is REP 105's, the
localizer subscribes to no tf once it has the laser's pose and the navigator reads R1's
own /R1/tf; the global_localization service and /R1/initialpose reset the filter, and
the particle clouds after each are planar poses in map, over the map and then around the
given pose; a NaN initial pose and one with an infinite covariance are refused with a
warning on rosout, and every estimate stays finite. nav_home.test runs it with the Python
localizer, nav_home_cpp.test with the C++ one."""

import math
import sys
import time
import unittest

import actionlib
import rosgraph.masterapi
import rospy
import rostest
import tf2_ros
import yaml
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from std_srvs.srv import Empty

from mrs_msgs.msg import NavigateAction, NavigateGoal, NavigateResult
from mrs_synthesis.maps.regions import load_regions

ROUTE = ["Gate", "Outside", "Postbox", "Dustbin", "Yard"]
MAX_ERROR = 0.15  # [m]


class Tracker:
    """Localization error at every ground-truth message: the messages are kept as they
    arrive and compared later (`evaluate`) with tf map -> R1/base_link at their stamps,
    so a slow machine delays the comparison but loses no sample."""

    def __init__(self):
        self.buffer = tf2_ros.Buffer(rospy.Duration(600.0))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.pending, self.errors, self.misses = [], [], 0
        self.truth = None
        rospy.Subscriber("/R1/ground_truth", Odometry, self.on_truth, queue_size=1000)

    def on_truth(self, msg):
        self.truth = msg
        self.pending.append(msg)

    def evaluate(self):
        """Compare the messages received so far (waiting up to 1 s for their tf)."""
        pending, self.pending = self.pending, []
        for msg in pending:
            try:
                tf = self.buffer.lookup_transform("map", "R1/base_link", msg.header.stamp,
                                                  rospy.Duration(1.0))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                    tf2_ros.ExtrapolationException):
                self.misses += 1
                continue
            p, t = msg.pose.pose.position, tf.transform.translation
            self.errors.append(math.hypot(t.x - p.x, t.y - p.y))


class TestNavigationOnHome(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tracker = Tracker()
        cls.client = actionlib.SimpleActionClient("/R1/navigate", NavigateAction)
        if not cls.client.wait_for_server(rospy.Duration(60.0)):
            raise AssertionError("no /R1/navigate server")
        regions_path = rospy.get_param("/R1/navigator/regions")
        cls.regions = load_regions(regions_path)

    def navigate(self, region, timeout=150.0):
        self.client.send_goal(NavigateGoal(region=region))
        finished = self.client.wait_for_result(rospy.Duration(timeout))
        self.assertTrue(finished, f"no result for {region} within {timeout} s")
        return self.client.get_result()

    def test_1_every_region_is_reached_and_localization_holds(self):
        for region in ROUTE:
            result = self.navigate(region)
            self.assertEqual((result.success, result.reason), (True, NavigateResult.SUCCEEDED),
                             f"{region}: {result.message}")
            rospy.sleep(0.5)  # the latest ground truth is the robot at rest
            p = self.tracker.truth.pose.pose.position
            self.assertTrue(self.regions[region].contains(p.x, p.y),
                            f"{region}: the robot is really at ({p.x:.2f}, {p.y:.2f})")
            self.tracker.evaluate()
        errors = self.tracker.errors
        worst = max(errors)
        rospy.loginfo("localization error over %d samples (%d without tf): mean %.3f m, "
                      "max %.3f m", len(errors), self.tracker.misses,
                      sum(errors) / len(errors), worst)
        self.assertGreater(len(errors), 2000)  # 50 Hz ground truth over > 40 s
        self.assertLess(self.tracker.misses, len(errors) / 20)
        self.assertLess(worst, MAX_ERROR, f"max localization error {worst:.3f} m")

    def test_2_unknown_region_is_an_invalid_goal(self):
        result = self.navigate("Kitchen", timeout=10.0)
        self.assertEqual((result.success, result.reason), (False, NavigateResult.INVALID_GOAL))
        self.assertIn("unknown region 'Kitchen'; regions: Yard, Gate", result.message)

    def test_3_cancel_stops_the_robot(self):
        self.client.send_goal(NavigateGoal(region="Dustbin"))
        rospy.sleep(4.0)
        self.assertGreater(self.speed(), 0.1)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(self.client.get_result().reason, NavigateResult.PREEMPTED)
        rospy.sleep(1.0)  # the bridge decelerates within its limits
        self.assertLess(self.speed(), 0.01)

    def test_4_tf_tree_follows_rep_105(self):
        frames = yaml.safe_load(self.tracker.buffer.all_frames_as_yaml())
        self.assertEqual(frames["R1/odom"]["parent"], "map")
        self.assertEqual(frames["R1/base_link"]["parent"], "R1/odom")

    def test_4b_tf_topics_the_localizer_and_navigator_use(self):
        # after the first scan (the route of test_1 ran on it) the localizer is no
        # subscriber of /tf or /tf_static, and it publishes map -> R1/odom on /tf and on
        # R1's own /R1/tf, where the bridge puts R1's odometry too and which the navigator
        # (~tf_topic:=tf) reads instead of /tf: the route of test_1 was driven on it
        state = rosgraph.masterapi.Master("/test_nav_home").getSystemState()
        publishers = {topic: set(nodes) for topic, nodes in state[0]}
        subscribers = {topic: set(nodes) for topic, nodes in state[1]}
        for topic in ("/tf", "/tf_static"):
            self.assertNotIn("/R1/localizer", subscribers.get(topic, set()), topic)
        self.assertNotIn("/R1/navigator", subscribers["/tf"])
        self.assertIn("/R1/navigator", subscribers["/R1/tf"])
        self.assertIn("/R1/navigator", subscribers["/tf_static"])
        self.assertLessEqual({"/R1/localizer", "/sim_bridge"}, publishers["/R1/tf"])
        self.assertLessEqual({"/R1/localizer", "/sim_bridge"}, publishers["/tf"])

    def test_5_global_localization_and_initial_pose(self):
        poses, clouds = [], []
        rospy.Subscriber("/R1/amcl_pose", PoseWithCovarianceStamped, poses.append)
        rospy.Subscriber("/R1/particlecloud", PoseArray, clouds.append)
        rospy.wait_for_service("/R1/global_localization", 10.0)
        del poses[:]
        # each node has its own view of /clock: the localizer's may lag this one a little
        called = rospy.Time.now() - rospy.Duration(1.0)
        rospy.ServiceProxy("/R1/global_localization", Empty)()
        spreads = [spread for spread, _ in self.poses_after(poses, called)]
        self.assertGreater(max(spreads), 1.0, spreads)  # particles all over the map [m^2]
        spread_clouds = [c for c in self.clouds_after(clouds, called)
                         if self.cloud_spread(c)[0] > 1.0]
        self.assertTrue(spread_clouds, "no particle cloud over the map after the reset")
        truth = self.tracker.truth.pose.pose
        initial = PoseWithCovarianceStamped()
        initial.header.frame_id = "map"
        initial.header.stamp = rospy.Time.now()
        initial.pose.pose = truth
        initial.pose.covariance = [0.0025 if i in (0, 7) else 0.0 for i in range(36)]
        initial.pose.covariance[35] = 0.01
        publisher = rospy.Publisher("/R1/initialpose", PoseWithCovarianceStamped, queue_size=1,
                                    latch=True)
        del poses[:]
        publisher.publish(initial)
        q = truth.position
        near = [(spread, math.hypot(p.x - q.x, p.y - q.y))
                for spread, p in self.poses_after(poses, initial.header.stamp - rospy.Duration(1.0))]
        self.assertTrue(any(s < 0.02 and d < 0.15 for s, d in near), near)
        # the particle cloud of the reset: planar poses around the given pose
        near_clouds = [(spread, math.hypot(x - q.x, y - q.y))
                       for spread, x, y in map(self.cloud_spread, self.clouds_after(
                           clouds, initial.header.stamp - rospy.Duration(1.0)))]
        self.assertTrue(any(s < 0.02 and d < 0.15 for s, d in near_clouds), near_clouds)

    def test_6_a_bad_initial_pose_is_refused_and_the_estimate_kept(self):
        warnings, poses = [], []
        rosout = rospy.Subscriber("/rosout", Log,
                                  lambda m: m.name == "/R1/localizer" and warnings.append(m.msg))
        rospy.Subscriber("/R1/amcl_pose", PoseWithCovarianceStamped, poses.append)
        publisher = rospy.Publisher("/R1/initialpose", PoseWithCovarianceStamped, queue_size=10)
        # connected to the localizer's initialpose and to every /rosout publisher (its too)
        master = rosgraph.masterapi.Master("/test_nav_home")
        loggers = len(dict(master.getSystemState()[0]).get("/rosout", []))
        deadline = time.monotonic() + 10.0
        while (publisher.get_num_connections() == 0 or rosout.get_num_connections() < loggers) \
                and time.monotonic() < deadline:
            time.sleep(0.05)
        nan_pose = PoseWithCovarianceStamped()
        nan_pose.header.frame_id = "map"
        nan_pose.pose.pose.position.x, nan_pose.pose.pose.position.y = float("nan"), 3.0
        nan_pose.pose.pose.orientation.w = 1.0
        inf_cov = PoseWithCovarianceStamped()
        inf_cov.header.frame_id = "map"
        inf_cov.pose.pose.position.x, inf_cov.pose.pose.position.y = 4.0, 3.0
        inf_cov.pose.pose.orientation.w = 1.0
        inf_cov.pose.covariance = [float("inf") if i == 0 else 0.0 for i in range(36)]
        for msg in (nan_pose, inf_cov):
            publisher.publish(msg)
            time.sleep(0.3)
        want = ["initialpose rejected (1 so far): the pose (nan, 3, 0) is not finite",
                "initialpose rejected (2 so far): the covariance is not finite"]
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and not all(any(w in m for m in warnings) for w in want):
            time.sleep(0.1)
        for w in want:
            self.assertTrue(any(w in m for m in warnings), (w, warnings))
        self.navigate("Yard")                   # it drives on, localized
        self.tracker.evaluate()
        self.assertTrue(poses)
        for m in poses:
            self.assertTrue(all(math.isfinite(v) for v in (m.pose.pose.position.x,
                                                           m.pose.pose.position.y,
                                                           *m.pose.covariance)), m)
        p, q = poses[-1].pose.pose.position, self.tracker.truth.pose.pose.position
        self.assertLess(math.hypot(p.x - q.x, p.y - q.y), MAX_ERROR, (p, q))

    def clouds_after(self, clouds, after):
        """The particle clouds stamped at or after `after` (the poses' are waited for
        first), each checked to be planar poses in the map frame."""
        fresh = [c for c in list(clouds) if c.header.stamp >= after]
        for cloud in fresh:
            self.assertEqual(cloud.header.frame_id, "map")
            self.assertTrue(cloud.poses)
            for pose in cloud.poses:
                o = pose.orientation
                self.assertEqual((pose.position.z, o.x, o.y), (0.0, 0.0, 0.0))
                self.assertAlmostEqual(o.z ** 2 + o.w ** 2, 1.0, places=9)
        return fresh

    @staticmethod
    def cloud_spread(cloud):
        """(x + y variance [m^2], mean x, mean y) of a cloud's positions."""
        xs = [p.position.x for p in cloud.poses]
        ys = [p.position.y for p in cloud.poses]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        var = sum((x - mx) ** 2 for x in xs) / len(xs) + sum((y - my) ** 2 for y in ys) / len(ys)
        return var, mx, my

    def poses_after(self, poses, after):
        """(x + y variance [m^2], position) of every amcl_pose stamped at or after `after`,
        gathered for a second of wall time once the first arrived.

        A reset publishes its belief at once, stamped with the time of the reset; a scan
        update that ran just before it may carry a later scan stamp, so the reset's pose is
        one of the fresh poses, not necessarily the first. The caller empties `poses`
        before the reset: the reset's pose may arrive before the service call returns."""
        # [s] of sim time; the first update after a global reset weighs max_particles
        deadline = rospy.Time.now() + rospy.Duration(30.0)

        def fresh():
            return [p for p in list(poses) if p.header.stamp >= after]

        while not fresh() and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertTrue(fresh(), "no amcl_pose after the reset")
        time.sleep(1.0)
        return [(p.pose.covariance[0] + p.pose.covariance[7], p.pose.pose.position) for p in fresh()]

    def speed(self):
        v = self.tracker.truth.twist.twist.linear
        return math.hypot(v.x, v.y)


if __name__ == "__main__":
    rospy.init_node("test_nav_home")
    rostest.rosrun("mrs_mission", "nav_home_regions", TestNavigationOnHome, sys.argv)
