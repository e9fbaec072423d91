#!/usr/bin/env python3
"""A stand-in for the navigation server in rostests: /R/navigate goals to a region succeed
after ~duration seconds (ROS time); regions in ~unreachable are answered NO_PATH; a goal
outside ~regions (when given) is INVALID_GOAL; cancels are PREEMPTED.

Params: ~robot (str), ~duration (float, 0.3) [s], ~regions (list, []), ~unreachable (list, []).
"""

import actionlib
import rospy

from mrs_msgs.msg import NavigateAction, NavigateResult


def main():
    rospy.init_node("fake_navigator")
    robot = rospy.get_param("~robot")
    duration = float(rospy.get_param("~duration", 0.3))
    regions = set(rospy.get_param("~regions", []))
    unreachable = set(rospy.get_param("~unreachable", []))
    server = None

    def execute(goal):
        result = NavigateResult()
        if regions and goal.region not in regions:
            result.reason, result.message = NavigateResult.INVALID_GOAL, f"no region {goal.region}"
            server.set_aborted(result)
            return
        if goal.region in unreachable:
            result.reason, result.message = NavigateResult.NO_PATH, f"{goal.region} is walled off"
            server.set_aborted(result)
            return
        end = rospy.Time.now() + rospy.Duration(duration)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            if server.is_preempt_requested():
                result.reason, result.message = NavigateResult.PREEMPTED, "cancelled"
                server.set_preempted(result)
                return
            rospy.sleep(0.02)
        result.success, result.reason, result.message = True, NavigateResult.SUCCEEDED, "arrived"
        server.set_succeeded(result)

    server = actionlib.SimpleActionServer(f"/{robot}/navigate", NavigateAction, execute,
                                          auto_start=False)
    server.start()
    rospy.spin()


if __name__ == "__main__":
    main()
