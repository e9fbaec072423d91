#!/usr/bin/env python3
"""rostest: an object appearing sets the right robot's sensor; the matching action
(published on /R1/props, as an executor does) clears it, and both show on /sim/events."""

import sys
import time
import unittest

import rospy
import rostest

from mrs_msgs.msg import Propositions, SimEvent


def wait(condition, wall_seconds=20.0):
    deadline = time.monotonic() + wall_seconds
    while not condition():
        if time.monotonic() > deadline or rospy.is_shutdown():
            return False
        time.sleep(0.02)
    return True


class TestScenarioEvents(unittest.TestCase):
    def test_waste_sets_r1_waste_and_pick_clears_it(self):
        sensors = {"R1": [], "R2": []}
        events = []
        for name in sensors:
            rospy.Subscriber(f"/{name}/sensors", Propositions,
                             lambda m, n=name: sensors[n].append(m), queue_size=100)
        rospy.Subscriber("/sim/events", SimEvent, events.append, queue_size=100)
        props = rospy.Publisher("/R1/props", Propositions, queue_size=1, latch=True)

        def r1(name):
            return bool(sensors["R1"]) and dict(zip(sensors["R1"][-1].names,
                                                    sensors["R1"][-1].values)).get(name)

        self.assertTrue(wait(lambda: sensors["R1"] and sensors["R2"]), "no sensors")
        first = dict(zip(sensors["R1"][0].names, sensors["R1"][0].values))
        self.assertEqual(first, {"Waste": False, "Carrying": False})
        self.assertTrue(wait(lambda: r1("Waste")), "R1's Waste never turned true")
        # the event comes on another connection: it may arrive a little later
        self.assertTrue(wait(lambda: any(e.kind == "appeared" for e in events)), "no event")
        appeared = [e for e in events if e.kind == "appeared"]
        self.assertEqual([(e.object, e.object_type, e.region) for e in appeared[:1]],
                         [("waste1", "waste", "House")])
        self.assertAlmostEqual(appeared[0].header.stamp.to_sec(), 2.0, places=6)
        turned = next(m for m in sensors["R1"] if dict(zip(m.names, m.values))["Waste"])
        self.assertGreaterEqual(turned.header.stamp.to_sec(), 2.0)
        self.assertLess(turned.header.stamp.to_sec(), 2.1)
        self.assertEqual(turned.region, "House")
        r2 = [dict(zip(m.names, m.values)) for m in sensors["R2"]]
        self.assertTrue(all(set(v) == {"Mailbox"} for v in r2), r2)   # R2 has no Waste

        msg = Propositions(robot="R1", names=["Pick", "Drop", "Fetch", "Catch"],
                           values=[True, False, False, False], state=3)
        props.publish(msg)
        self.assertTrue(wait(lambda: r1("Carrying") and not r1("Waste")),
                        "Pick did not clear Waste")
        self.assertTrue(wait(lambda: any(e.kind == "picked" for e in events)), "no event")
        picked = [e for e in events if e.kind == "picked"]
        self.assertEqual([(e.object, e.robot) for e in picked], [("waste1", "R1")])


if __name__ == "__main__":
    rospy.init_node("test_scenario_events")
    rostest.rosrun("mrs_sim_bridge", "sensors_and_effects", TestScenarioEvents, sys.argv)
