"""What `run_mission --rviz` adds to a mission: the robots' URDFs as parameters
(`/R/robot_description`), and the processes `mission_viz` (the markers), one
`robot_state_publisher` per robot (in its namespace) and `rviz` with the mission's
configuration (OUT/mission.rviz, `viz.rviz_config`). rviz opens on $DISPLAY; under a
headless machine run the mission inside `xvfb-run`, or give it an Xvfb display."""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .procs import ProcessSpec
from .viz.rviz_config import map_bounds, rviz_config
from .viz.urdf import robot_urdf

if TYPE_CHECKING:
    from mrs_sim_bridge.scenario import Scenario

    from .plan import MissionConfig

STAGE = "viz"


@dataclass(frozen=True)
class VizPlan:
    params: tuple[tuple[str, str], ...]   # ((name, value), ...) to set on the master first
    processes: tuple[ProcessSpec, ...]    # in start order
    config_path: str     # the .rviz file written


def scan_height(bridge_params: Iterable[tuple[str, Any]]) -> float:
    """The laser height [m] the bridge uses (its ~scan_height, or the default)."""
    from mrs_sim_bridge.laser import LaserConfig
    return float(dict(bridge_params).get("scan_height", LaserConfig().height))


def plan_viz(config: MissionConfig, scenario: Scenario, out_dir: str) -> VizPlan:
    """The `VizPlan` of a mission (`plan.MissionConfig`, its loaded scenario); writes
    OUT/mission.rviz."""
    specs = {r.name: r for r in scenario.robots}
    height = scan_height(config.bridge_params)
    params: list[tuple[str, str]] = []
    procs: list[ProcessSpec] = []
    names = [r.name for r in config.robots]
    procs.append(ProcessSpec(
        "mission_viz", ("rosrun", "mrs_mission", "mission_viz", "__name:=mission_viz",
                        f"_regions:={os.path.abspath(config.regions)}",
                        "_robots:=[" + ", ".join(names) + "]"),
        STAGE, node="/mission_viz"))
    for i, robot in enumerate(config.robots):
        spec = specs[robot.name]
        params.append((f"/{robot.name}/robot_description",
                       robot_urdf(robot.name, i, spec.radius, spec.height, height)))
        procs.append(ProcessSpec(
            f"{robot.name}_robot_state_publisher",
            ("rosrun", "robot_state_publisher", "robot_state_publisher", f"__ns:=/{robot.name}",
             "__name:=robot_state_publisher"),
            STAGE, robot.name, f"/{robot.name}/robot_state_publisher"))
    path = os.path.abspath(os.path.join(out_dir, "mission.rviz"))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if scenario.occupancy is None:
        raise AssertionError("a mission's scenario has a map (load_scenario loads it)")
    with open(path, "w") as f:
        f.write(rviz_config(names, map_bounds(scenario.occupancy)))
    procs.append(ProcessSpec("rviz", ("rosrun", "rviz", "rviz", "-d", path, "__name:=rviz"),
                             STAGE, node="/rviz"))
    return VizPlan(tuple(params), tuple(procs), path)
