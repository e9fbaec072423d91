"""One process for a robot's nodes: its localizer, navigator and executor in one rospy node.

    rosrun mrs_executor robot __ns:=R1 _localizer:='{initial_pose_x: 2.0, ...}' \\
        _navigator:='{regions: ...}' _executor:='{automaton: ...}'

Each part runs when its parameters are given (`_localizer:={}` runs it with its defaults),
with the same parameters, topics, services and actions as the node of its own name
(docs/executor.md, docs/navigation.md), in the namespace of this node; its parameters are
the sub-dictionary of this node's (`~localizer/initial_pose_x`). What one process saves:
rospy deserializes each /clock and /tf message once per process and wakes its sleeping
threads on every /clock tick, so three nodes of one robot paid for the clock and the
transforms of the whole team three times (docs/missions.md "Mission speed"). What it
costs: the parts share one interpreter (one core) and one node name (`/R1/robot`), and a
part that dies takes the others with it. `run_mission --one-process-per-robot` starts
robots this way, and `run_mission --processes-per-robot 2` with the navigator and the
executor only (the localizer, which needs its own share of the CPU for the scans when
the clock runs uncapped, stays a process of its own).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import rospy

from mrs_synthesis.errors import MrsError
from mrs_synthesis.node_edge import error_line, parameter_warnings, route_to_rosout

from . import ros_executor, ros_localizer, ros_navigator

NODE = "robot"
# the start order: the navigation server before the executor that waits for it
PARTS: tuple[tuple[str, Callable[[dict[str, Any]], object]], ...] = (
    ("localizer", ros_localizer.build),
    ("navigator", ros_navigator.build),
    ("executor", ros_executor.build),
)


def main() -> None:
    rospy.init_node(NODE)
    route_to_rosout(rospy, "mrs_executor")
    given = rospy.get_param("~", {})
    for line in parameter_warnings(NODE, given, [name for name, _ in PARTS]):
        rospy.logwarn(line)
    for name, build in PARTS:
        if name not in given:
            continue
        part = given[name]
        if part is None:
            part = {}
        if not isinstance(part, dict):
            rospy.logfatal(f"{NODE}: ~{name}: must be a mapping of the {name}'s parameters, "
                           f"got {part!r}")
            raise SystemExit(2)
        try:
            build(part)
        except MrsError as exc:
            rospy.logfatal(error_line(name, exc))
            raise SystemExit(2) from None
    rospy.spin()
