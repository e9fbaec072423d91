#!/usr/bin/env python3
"""rostest: the C++ handler `action_switch` performs R1's action Pick, bound as a service.

The executor must call /R1/pick/set once for the initial state and at each change of Pick,
and go through the run as without a binding. (That it enters a state only once the switch
has answered is executor_cpp_refuses.test: a refusing switch keeps it out of state 0.)
"""

import sys
import threading
import unittest

import rospy
import rostest
from executor_recorder import Recorder
from std_msgs.msg import Bool, UInt32


class TestCppHandler(unittest.TestCase):
    def test_switch_follows_the_action(self):
        lock = threading.Lock()
        events = []    # ("switch", bool) from the C++ node
        calls = []

        def on_state(msg):
            with lock:
                if not any(e[0] == "switch" for e in events) or \
                        [e for e in events if e[0] == "switch"][-1][1] != msg.data:
                    events.append(("switch", msg.data))

        rospy.Subscriber("/R1/pick/state", Bool, on_state)
        rospy.Subscriber("/R1/pick/calls", UInt32, lambda m: calls.append(m.data))
        rec = Recorder("R1")
        ok = rec.wait_until(lambda r: len(r.props) >= 4, 30.0)
        rospy.sleep(1.0)
        with rec.lock:
            props = list(rec.props)
        self.assertTrue(ok, props)
        self.assertEqual(props, [(-1, "Gate", {"Pick": False}), (0, "Gate", {"Pick": False}),
                                 (1, "Yard", {"Pick": True}), (2, "Gate", {"Pick": False})])
        with lock:
            switch = [e[1] for e in events]
        self.assertEqual(switch, [False, True, False])
        self.assertEqual(calls[-1], 3)          # initial state (off), on, off
        status = rec.statuses[-1]
        self.assertEqual((status.phase, status.state, status.error), (0, 2, ""))
        # ACTING (2) while the switch takes its 0.2 s: at each of the three calls
        phases = [m.phase for m in rec.statuses]
        acting = sum(1 for a, b in zip([None] + phases, phases) if b == 2 and a != 2)
        self.assertEqual(acting, 3, phases)


if __name__ == "__main__":
    rospy.init_node("test_executor_cpp_handler")
    rostest.rosrun("mrs_executor", "executor_cpp_handler", TestCppHandler, sys.argv)
