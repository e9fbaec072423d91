"""The `.rviz` configuration of a mission: Fixed Frame `map`; the map (`/map`), the
mission's markers (MarkerArray, `mission_viz`), tf, and per robot its laser scan
(`/R/scan`), its RobotModel (`R/robot_description`) and its plan (`/R/plan`, nav_msgs/Path,
the navigator's). The view looks straight down (TopDownOrtho) with the whole map in the
window; the side docks are hidden so the render panel fills the window.

    python -m mrs_mission.viz.rviz_config SCENARIO [-o FILE]

writes the configuration of a scenario's robots and map (`run_mission --rviz` writes
OUT/mission.rviz the same way).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import yaml

from . import colors

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap

Bounds = tuple[float, float, float, float]    # (xmin, ymin, xmax, ymax) [m]

MARKER_TOPIC = "/mission/markers"
WIDTH, HEIGHT = 1024, 720          # [px] rviz's window
CHROME = (32, 100)                 # [px] what the window's frame takes of its width (the
                                   # dock handles) and height (menu, tool and status bars)
FRAME_RATE = 10                    # [Hz] rviz's rendering (software OpenGL under Xvfb)


def _rgb255(rgb: Iterable[float]) -> str:
    return "; ".join(str(int(round(255 * c))) for c in rgb)


def view_of(bounds: Bounds, width: int = WIDTH, height: int = HEIGHT) -> tuple[float, float, float]:
    """(x, y, scale): the centre [m] and pixels per metre of a top-down view showing
    `bounds` (xmin, ymin, xmax, ymax) [m] with a margin."""
    xmin, ymin, xmax, ymax = bounds
    if not (xmax > xmin and ymax > ymin):
        raise ValueError(f"the map's bounds {bounds} are empty")
    scale = 0.95 * min((width - CHROME[0]) / (xmax - xmin), (height - CHROME[1]) / (ymax - ymin))
    return (xmin + xmax) / 2, (ymin + ymax) / 2, scale


def robot_displays(robot: str, index: int) -> list[dict[str, Any]]:
    col = _rgb255(colors.robot_rgb(index))
    return [
        {"Class": "rviz/RobotModel", "Name": f"{robot} model", "Enabled": True, "Value": True,
         "Robot Description": f"{robot}/robot_description", "TF Prefix": "",
         "Visual Enabled": True, "Collision Enabled": False, "Alpha": 1,
         "Update Interval": 0},
        {"Class": "rviz/LaserScan", "Name": f"{robot} scan", "Enabled": True, "Value": True,
         "Topic": f"/{robot}/scan", "Color Transformer": "FlatColor",
         "Color": "255; 255; 255", "Style": "Points", "Size (Pixels)": 2, "Alpha": 1,
         "Decay Time": 0, "Queue Size": 10, "Position Transformer": "XYZ",
         "Use Fixed Frame": True, "Selectable": False},
        {"Class": "rviz/Path", "Name": f"{robot} plan", "Enabled": True, "Value": True,
         "Topic": f"/{robot}/plan", "Color": col, "Alpha": 1, "Line Style": "Lines",
         "Line Width": 0.03, "Buffer Length": 1, "Pose Style": "None", "Queue Size": 10},
    ]


def rviz_config(robots: Iterable[str], bounds: Bounds, width: int = WIDTH, height: int = HEIGHT,
                marker_topic: str = MARKER_TOPIC) -> str:
    """The configuration (YAML text) for `robots` (names, in the mission's order: their
    colours) on a map of `bounds` (xmin, ymin, xmax, ymax) [m]."""
    x, y, scale = view_of(bounds, width, height)
    displays: list[dict[str, Any]] = [
        {"Class": "rviz/Map", "Name": "Map", "Enabled": True, "Value": True, "Topic": "/map",
         "Alpha": 0.7, "Color Scheme": "map", "Draw Behind": True, "Unreliable": False,
         "Use Timestamp": False},
        {"Class": "rviz/MarkerArray", "Name": "Mission", "Enabled": True, "Value": True,
         "Marker Topic": marker_topic, "Queue Size": 100, "Namespaces": {}},
        {"Class": "rviz/TF", "Name": "TF", "Enabled": True, "Value": True,
         "Frame Timeout": 15, "Marker Scale": 0.5, "Show Arrows": False, "Show Axes": True,
         "Show Names": False},
    ]
    for i, robot in enumerate(robots):
        displays += robot_displays(robot, i)
    config = {
        "Panels": [],             # no Displays panel: the render panel fills the window
        "Visualization Manager": {
            "Class": "", "Name": "root", "Enabled": True, "Value": True,
            "Displays": displays,
            "Global Options": {"Fixed Frame": "map", "Background Color": "48; 48; 48",
                               "Default Light": True, "Frame Rate": FRAME_RATE},
            "Tools": [{"Class": "rviz/Interact", "Hide Inactive Objects": True},
                      {"Class": "rviz/MoveCamera"}, {"Class": "rviz/Measure"},
                      {"Class": "rviz/SetInitialPose", "Topic": "/initialpose"},
                      {"Class": "rviz/SetGoal", "Topic": "/move_base_simple/goal"}],
            "Views": {"Current": {"Class": "rviz/TopDownOrtho", "Name": "Current View",
                                  "Angle": 0, "Scale": round(scale, 3), "X": round(x, 3),
                                  "Y": round(y, 3), "Near Clip Distance": 0.01,
                                  "Target Frame": "<Fixed Frame>", "Invert Z Axis": False},
                      "Saved": None},
        },
        "Window Geometry": {"Width": width,
                            "Height": height, "X": 0, "Y": 0, "Hide Left Dock": True,
                            "Hide Right Dock": True},
    }
    return "# rviz configuration of a mission (mrs_mission.viz.rviz_config)\n" + yaml.safe_dump(
        config, sort_keys=False, default_flow_style=False)


def map_bounds(occupancy: OccupancyMap) -> Bounds:
    """(xmin, ymin, xmax, ymax) [m] of an `OccupancyMap` (its origin's yaw taken as 0)."""
    x0, y0 = occupancy.origin[0], occupancy.origin[1]
    res = occupancy.resolution
    return x0, y0, x0 + occupancy.width * res, y0 + occupancy.height * res


def main(argv: Sequence[str] | None = None) -> int:
    from mrs_sim_bridge.scenario import load_scenario
    from mrs_synthesis.errors import MrsError
    p = argparse.ArgumentParser(prog="python -m mrs_mission.viz.rviz_config",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("scenario", help="the *.scenario.yaml file")
    p.add_argument("-o", "--output", help="the .rviz file to write (default: stdout)")
    args = p.parse_args(argv)
    try:
        scenario = load_scenario(args.scenario)
    except MrsError as exc:
        print(exc, file=sys.stderr)
        return 2
    if scenario.occupancy is None:
        raise AssertionError("load_scenario loads the scenario's map")
    text = rviz_config(scenario.robot_names(), map_bounds(scenario.occupancy))
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
