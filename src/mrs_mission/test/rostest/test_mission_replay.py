#!/usr/bin/env python3
"""rostest: a mission bag replays. run_mission records a short mission (test/data/mission/
tiny.mrs, 9 s of simulated time, `--record-scans`); the test starts a roscore of its own on
a free port (a fresh master: not rostest's, not the mission's), sets /use_sim_time, becomes
a node there and runs `rosbag play --clock` on the bag. It checks that the bag holds no
/clock (so the player's is the only one), that the clock it sees never goes back, that
tf2's listener never detects a jump back in time (it clears its buffer then), and that
tf map -> R1/base_link resolves through the replay, at the replayed time, near R1's
recorded ground truth."""

import bisect
import collections
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
import tf2_ros
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool

from mrs_mission.master import Master, free_port, master_env, master_uri, roscore_spec
from mrs_mission.procs import ProcessGroup

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from missionrun import run_mission  # noqa: E402

ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
DATA = os.path.join(HERE, "..", "data", "mission")
DURATION = 9.0         # [s] simulated, of the mission (before tiny's waste comes, at 10 s)
RATE = 1.0             # rosbag play -r
LAG = 1.0              # [s] of replayed time a lookup asks behind the clock: the
                       # localizers' map -> odom lags it by up to a few scans under load


class CountingListener(tf2_ros.TransformListener):
    """tf2's listener, counting the backward time jumps it detects (and clears on)."""

    def __init__(self, buffer):
        self.jumps = []
        super().__init__(buffer)

    def check_for_reset(self):
        now = rospy.Time.now()
        if now < self.last_update:
            self.jumps.append((self.last_update.to_sec(), now.to_sec()))
        super().check_for_reset()


class TestMissionReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="mission_replay_")
        cls.bag = os.path.join(cls.out, "mission.bag")
        cmd = ["rosrun", "mrs_mission", "run_mission", os.path.join(DATA, "tiny.mrs"),
               "--scenario", os.path.join(DATA, "tiny.scenario.yaml"), "--duration",
               str(DURATION), "--record-scans", "--out", cls.out]
        cls.mission = run_mission(cmd, timeout=180, cwd=ROOT)
        if cls.mission.returncode != 0:
            raise AssertionError(f"run_mission: exit {cls.mission.returncode}\n"
                                 f"{cls.mission.stdout[-2000:]}\n{cls.mission.stderr[-2000:]}")
        cls.group = ProcessGroup(os.path.join(cls.out, "replay_logs"))
        try:
            cls.replay()
        finally:
            cls.group.stop()

    @classmethod
    def replay(cls):
        port = free_port()
        uri = master_uri(port)
        core = cls.group.start(roscore_spec(port, cls.group.log_dir))
        Master(uri).wait_up(30.0, alive=lambda: core.popen.poll() is None)
        Master(uri).set_param("/use_sim_time", True)
        env = dict(master_env(uri))
        os.environ.update(env)
        rospy.init_node("test_mission_replay", argv=[f"__master:={uri}"])
        cls.clock = []
        rospy.Subscriber("/clock", Clock, lambda m: cls.clock.append(m.clock.to_sec()))
        buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        cls.listener = CountingListener(buffer)
        clock_sub = rospy.Subscriber("/clock", Clock, lambda m: None)
        play = subprocess.Popen(["rosbag", "play", "--clock", "--pause", "-r", str(RATE),
                                 cls.bag], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True, env={**os.environ, **env})
        cls.resume(Master(uri), [cls.listener.tf_sub, cls.listener.tf_static_sub, clock_sub])
        cls.lookups, cls.failures = [], []
        deadline = time.monotonic() + 3 * DURATION / RATE + 60.0
        while play.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
            now = rospy.Time.now()
            if now.to_sec() <= LAG:
                continue
            at = now - rospy.Duration(LAG)
            try:
                # no timeout: one in simulated time never ends once the replay's clock stops
                tf = buffer.lookup_transform("map", "R1/base_link", at)
            except tf2_ros.TransformException as exc:
                cls.failures.append((at.to_sec(), str(exc)))
                continue
            t = tf.transform.translation
            cls.lookups.append((tf.header.stamp.to_sec(), t.x, t.y))
        if play.poll() is None:
            play.kill()
        cls.play_code = play.wait()
        cls.play_err = play.stderr.read()
        rospy.signal_shutdown("replay over")

    @staticmethod
    def resume(master, subscribers, timeout=30.0):
        """Once every subscriber is connected to the paused player, start playing (its
        pause_playback service, std_srvs/SetBool)."""
        deadline = time.monotonic() + timeout
        service = None
        while time.monotonic() < deadline:
            names = [n for n in master.system_state().services if n.endswith("/pause_playback")]
            if names and all(s.get_num_connections() > 0 for s in subscribers):
                service = names[0]
                break
            time.sleep(0.1)
        if service is None:
            raise AssertionError("rosbag play did not come up with its pause_playback service")
        rospy.ServiceProxy(service, SetBool)(False)

    def test_the_bag_holds_no_clock_and_the_scans(self):
        with rosbag.Bag(self.bag) as bag:
            topics = bag.get_type_and_topic_info().topics
            span = bag.get_end_time() - bag.get_start_time()
        self.assertNotIn("/clock", topics)
        self.assertGreater(topics["/R1/scan"].message_count, 5 * span, topics["/R1/scan"])
        self.assertGreater(topics["/R2/scan"].message_count, 0)
        self.assertGreater(span, 0.8 * DURATION)

    def test_the_bag_plays(self):
        self.assertEqual(self.play_code, 0, self.play_err[-2000:])

    def test_the_replayed_clock_never_goes_back(self):
        self.assertGreater(len(self.clock), 100)
        back = [(a, b) for a, b in zip(self.clock, self.clock[1:]) if b < a]
        self.assertEqual(back, [])
        self.assertGreater(self.clock[-1], 0.8 * DURATION)

    def test_tf2_detects_no_jump_back_in_time(self):
        self.assertEqual(self.listener.jumps, [])

    def test_the_recorded_transforms_go_forward_per_frame(self):
        last, back = {}, []
        with rosbag.Bag(self.bag) as bag:
            for _, msg, _ in bag.read_messages(["/tf"]):
                for t in msg.transforms:
                    key = (t.header.frame_id, t.child_frame_id)
                    stamp = t.header.stamp.to_sec()
                    if stamp < last.get(key, -math.inf):
                        back.append((key, last[key], stamp))
                    last[key] = stamp
        self.assertIn(("map", "R1/odom"), last)
        self.assertIn(("R1/odom", "R1/base_link"), last)
        self.assertEqual(back, [])

    def test_map_to_base_link_resolves_near_the_ground_truth(self):
        # The bag has the chain from the first instant it holds both transforms (the
        # localizer's first scan: the bridge's clock waits for the recorder to connect to
        # its /tf, ~wait_for_node) until the last map -> R1/odom (the runner stops the
        # localizers before the bridge and the recorder).
        with rosbag.Bag(self.bag) as bag:
            truth = [(m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y)
                     for _, m, _ in bag.read_messages(["/R1/ground_truth"])]
            stamps = collections.defaultdict(list)
            for _, m, _ in bag.read_messages(["/tf"]):
                for t in m.transforms:
                    stamps[t.child_frame_id].append(t.header.stamp.to_sec())
        complete = max(stamps["R1/odom"][0], stamps["R1/base_link"][0])
        localized = stamps["R1/odom"][-1]
        first = self.lookups[0][0] if self.lookups else math.inf
        self.assertLess(complete, 1.0)
        self.assertLess(first, complete + 1.0)
        inside = [f for f in self.failures if complete + LAG <= f[0] <= localized]
        self.assertEqual(inside, [], f"{len(inside)} of {len(self.lookups) + len(inside)} "
                         f"lookups between {complete:.2f} s and {localized:.2f} s failed")
        self.assertGreater(len(self.lookups), 0.5 * (localized - complete) / RATE / 0.2)
        times = [t for t, _, _ in truth]
        worst = 0.0
        for stamp, x, y in self.lookups:
            i = min(bisect.bisect_left(times, stamp), len(times) - 1)
            _, tx, ty = truth[i]
            worst = max(worst, math.hypot(x - tx, y - ty))
        print(f"replay: the bag has map -> R1/base_link from {complete:.2f} s to "
              f"{localized:.2f} s; {len(self.lookups)} lookups resolved from {first:.2f} s, "
              f"{len(self.failures)} failed outside; worst distance to ground truth "
              f"{worst:.3f} m", flush=True)
        self.assertLess(worst, 0.3)

if __name__ == "__main__":
    rostest.rosrun("mrs_mission", "mission_replay", TestMissionReplay, sys.argv)
