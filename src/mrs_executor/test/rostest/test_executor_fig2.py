#!/usr/bin/env python3
"""rostest: the paper's Fig. 2 robots drive each other through /R1/props and /R2/props.

Checked on the recorded /R1/props and /R2/props of both executors:
- each robot's run is a path of its automaton, from an initial state;
- the guarantees hold along it: G(R2.act2 -> X act1) for R1, G(R1.act1 -> X act3) for R2;
- each state a robot enters has, as its input Rk.p, a value Rk published at most ~window
  seconds earlier (it reacts to what the other robot does, not to a stale or made-up value);
- each robot makes at least ~transitions transitions, and the actions in ~expect_values
  take each of the values listed (the robots' actions propagate from one to the other).

Params: ~automata {robot: path} (read once each executor has published: they may be
synthesized as the test starts), ~cleanup (a directory to remove afterwards),
~guarantees [[robot, input, output], ...], ~expect_values {robot: {action: [bool, ...]}},
~transitions (8), ~observe (0) [s]: record at least this long, ~window (0.6) [s],
~timeout (40) [s].
"""

import shutil
import sys
import threading
import time
import unittest

import rospy
import rostest

from mrs_executor.automaton import load_automaton
from mrs_msgs.msg import Propositions


class TestFig2(unittest.TestCase):
    def setUp(self):
        paths = rospy.get_param("~automata")
        self.lock = threading.Lock()
        self.runs = {r: [] for r in paths}      # (stamp, state, {action: bool})
        for robot in paths:
            rospy.Subscriber(f"/{robot}/props", Propositions, self.on_props, callback_args=robot,
                             queue_size=200)
        # An executor publishes once it has read its automaton: the file is complete then.
        deadline = time.monotonic() + 120.0
        while not all(self.runs.values()) and time.monotonic() < deadline:
            time.sleep(0.1)
        self.automata = {r: load_automaton(p, robot=r) for r, p in paths.items()}
        cleanup = rospy.get_param("~cleanup", "")
        if cleanup:
            self.addCleanup(shutil.rmtree, cleanup, True)

    def on_props(self, msg, robot):
        entry = (msg.header.stamp.to_sec(), msg.state, dict(zip(msg.names, msg.values)))
        with self.lock:
            run = self.runs[robot]
            if not run or run[-1][1:] != entry[1:]:
                run.append(entry)

    def states(self, robot):
        return [e for e in self.runs[robot] if e[1] >= 0]

    def test_robots_drive_each_other(self):
        need = rospy.get_param("~transitions", 8)
        start = rospy.Time.now()
        deadline = start + rospy.Duration(rospy.get_param("~timeout", 40.0))
        observe = rospy.Duration(rospy.get_param("~observe", 0.0))
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            with self.lock:
                if all(len(self.states(r)) > need for r in self.runs) \
                        and rospy.Time.now() - start >= observe:
                    break
            rospy.sleep(0.1)
        with self.lock:
            runs = {r: self.states(r) for r in self.runs}
            published = {r: list(self.runs[r]) for r in self.runs}
        for robot, run in runs.items():
            self.assertGreater(len(run), need, (robot, [e[1] for e in run]))
            # the first state must be initial when the test saw the robot before it (-1)
            self.check_path(robot, run, from_start=published[robot][0][1] == -1)
            self.check_inputs(robot, run, published)
        for robot, want in rospy.get_param("~expect_values", {}).items():
            for action, values in want.items():
                seen = sorted({e[2][action] for e in runs[robot]})
                self.assertEqual(seen, sorted(values), (robot, action))

    def check_path(self, robot, run, from_start):
        a = self.automata[robot]
        ids = [e[1] for e in run]
        if from_start:
            self.assertIn(ids[0], a.initial, (robot, ids))
        for q, q2 in zip(ids, ids[1:]):
            self.assertIn(q2, a.states[q].successors, (robot, q, q2, ids))
        for owner, inp, out in rospy.get_param("~guarantees"):
            if owner != robot:
                continue
            i, o = a.inputs.index(inp), a.outputs.index(out)
            for q, q2 in zip(ids, ids[1:]):
                if a.states[q].inputs[i]:
                    self.assertTrue(a.states[q2].outputs[o], (robot, q, q2, f"G({inp} -> X {out})"))
        for e in run:
            self.assertEqual(e[2], a.action_values(a.states[e[1]]), (robot, e))

    def check_inputs(self, robot, run, published):
        """Each entered state's Rk.p equals a value Rk published within the window before."""
        a = self.automata[robot]
        window = rospy.get_param("~window", 0.6)
        for stamp, sid, _ in run:
            for name, value in zip(a.inputs, a.states[sid].inputs):
                owner, prop = name.split(".", 1)
                history = published[owner]
                if stamp - window < history[0][0]:
                    continue     # before the test heard from the owner
                # the value in force at each instant of [stamp - window, stamp]
                before = [v for t, _, v in history if t <= stamp - window][-1:]
                during = [v for t, _, v in history if stamp - window < t <= stamp]
                values = {v[prop] for v in before + during}
                self.assertIn(value, values, (robot, sid, name, stamp))


if __name__ == "__main__":
    rospy.init_node("test_executor_fig2")
    rostest.rosrun("mrs_executor", "executor_fig2", TestFig2, sys.argv)
