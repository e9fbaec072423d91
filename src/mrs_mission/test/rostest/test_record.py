#!/usr/bin/env python3
"""rostest: `mrs_mission record` writes the bag `rosbag record` writes (record.test)."""

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
from std_msgs.msg import Int32, String

COUNT = 300
# relative names, as a user may give them: both recorders run in /rec, subscribe to
# /rec/count and record it as "count"
TOPICS = ["latched", "count", "absent"]


def wait_for(pred, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


class TestRecord(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("record_test")
        cls.dir = tempfile.mkdtemp(prefix="record_test_")
        latched = rospy.Publisher("/rec/latched", String, queue_size=1, latch=True)
        latched.publish(String("before the recorders"))
        count = rospy.Publisher("/rec/count", Int32, queue_size=COUNT)
        cls.ours = os.path.join(cls.dir, "ours.bag")
        cls.theirs = os.path.join(cls.dir, "rosbag.bag")
        cls.procs = [
            subprocess.Popen(["rosrun", "mrs_mission", "record", "__ns:=/rec", "__name:=ours",
                              "-O", cls.ours, *TOPICS], stderr=subprocess.PIPE, text=True),
            subprocess.Popen(["rosrun", "rosbag", "record", "__ns:=/rec", "__name:=rosbag", "-O",
                              cls.theirs, *TOPICS], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)]
        try:
            wait_for(lambda: count.get_num_connections() >= 2 and
                     latched.get_num_connections() >= 2, 30, "both recorders to connect")
            time.sleep(0.5)              # rosbag record's writer starts after its spinner
            cls.sent = []
            for i in range(COUNT):
                cls.sent.append(time.time())
                count.publish(Int32(i))
                time.sleep(1.0 / COUNT)
            cls.end = time.time()
            time.sleep(1.0)
            for p in cls.procs:
                p.send_signal(signal.SIGINT)
            cls.codes = [p.wait(20) for p in cls.procs]
            cls.errors = [p.stderr.read() for p in cls.procs]
        finally:
            for p in cls.procs:          # nothing left running, also when setting up failed
                if p.poll() is None:
                    p.kill()
                    p.wait()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def read(self, path):
        with rosbag.Bag(path) as bag:
            conns = {c.topic: c for c in bag._get_connections()}
            msgs = [(t, m, rt.to_sec()) for t, m, rt in bag.read_messages()]
        return conns, msgs

    def test_closed_and_renamed(self):
        self.assertEqual(self.codes[0], 0, self.errors[0])
        self.assertTrue(os.path.exists(self.ours))
        self.assertFalse(os.path.exists(self.ours + ".active"))

    def test_every_message_in_order(self):
        _, msgs = self.read(self.ours)
        counted = [m.data for t, m, _ in msgs if t == "count"]
        self.assertEqual(counted, list(range(COUNT)))
        self.assertEqual([m.data for t, m, _ in msgs if t == "latched"],
                         ["before the recorders"])
        self.assertNotIn("absent", {t for t, _, _ in msgs})

    def test_the_same_bag_as_rosbag_record(self):
        ours, ours_msgs = self.read(self.ours)
        theirs, theirs_msgs = self.read(self.theirs)
        self.assertEqual(set(ours), set(theirs))
        for topic, c in ours.items():
            t = theirs[topic]
            self.assertEqual((c.datatype, c.md5sum, c.msg_def), (t.datatype, t.md5sum, t.msg_def))
            for key in ("type", "md5sum", "message_definition", "latching", "callerid"):
                self.assertEqual(c.header.get(key), t.header.get(key), (topic, key))
        self.assertEqual(ours["latched"].header.get("latching"), b"1")
        self.assertEqual([(t, str(m)) for t, m, _ in ours_msgs],
                         [(t, str(m)) for t, m, _ in theirs_msgs])

    def test_record_times_are_receipt_times(self):
        _, msgs = self.read(self.ours)
        times = [rt for t, _, rt in msgs if t == "count"]
        self.assertEqual(times, sorted(times))
        self.assertLessEqual(times[-1], self.end + 0.5)
        lags = [r - s for r, s in zip(times, self.sent)]
        self.assertGreaterEqual(min(lags), -0.001)      # never before it was sent

    # -- bad arguments: one line, a non-zero exit, no file --------------------------------
    def run_record(self, *args):
        p = subprocess.run(["rosrun", "mrs_mission", "record", "__name:=rec_bad", *args],
                           capture_output=True, text=True, timeout=30)
        return p.returncode, p.stderr

    def test_no_bag(self):
        code, err = self.run_record("/a")
        self.assertEqual(code, 2)
        self.assertIn("record: error: no bag given (-O BAG)\n", err)
        self.assertNotIn("Traceback", err)

    def test_unknown_option(self):
        code, err = self.run_record("-O", "/tmp/x.bag", "--split", "/a")
        self.assertEqual((code, err.splitlines()[0]), (2, "record: error: unknown option '--split'"))

    def test_no_topics(self):
        code, err = self.run_record("-O", "/tmp/x.bag")
        self.assertEqual((code, err.splitlines()[0]), (2, "record: error: no topics given"))

    def test_unwritable_bag(self):
        path = "/nonexistent_dir_for_record_test/x.bag"
        code, err = self.run_record("-O", path, "/a")
        self.assertEqual(code, 1)
        self.assertRegex(err, rf"record: error: cannot open {path}\.active: ")
        self.assertFalse(os.path.exists(path + ".active"))


if __name__ == "__main__":
    rostest.rosrun("mrs_mission", "record", TestRecord, sys.argv)
