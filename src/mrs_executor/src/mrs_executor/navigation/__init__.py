"""Navigation for one robot, ROS-free: the stand-ins for move_base and amcl.

- `costmap`: the map inflated by the robot radius, cost rising near walls (costmap_2d's
  inflation layer), plus marked obstacles seen by the laser.
- `astar`, `dijkstra`: two searches of the same 8-connected grid graph (`gridgraph`);
  `planner` picks one, then shortens the path where line of sight allows (`lineofsight`).
- `follower`: pure pursuit within speed and acceleration limits.
- `motion_model`, `likelihood_field`, `resampling`, `mcl`: Monte Carlo localization as amcl
  does it.
- `goals`: a reachable point well inside a region; `navigator`: the navigation state
  machine behind the `/R/navigate` action.

Failures a caller can act on are typed (`NoPathError`, `InvalidGoalError`), never printed.
"""

from mrs_synthesis.errors import MrsError


class NavigationError(MrsError):
    """Base of the navigation errors."""


class NoPathError(NavigationError):
    """No collision-free path between two points of a costmap.

    `reason` is one of `START_BLOCKED`, `GOAL_BLOCKED`, `OUTSIDE_MAP`, `UNREACHABLE`.
    """

    START_BLOCKED = "start in collision"
    GOAL_BLOCKED = "goal in collision"
    OUTSIDE_MAP = "outside the map"
    UNREACHABLE = "goal unreachable"

    def __init__(self, reason: str, detail: str = "") -> None:
        self.reason = reason
        self.detail = detail
        super().__init__(f"no path: {reason}" + (f" ({detail})" if detail else ""))


class InvalidGoalError(NavigationError):
    """A goal that names no region of the map, or a pose outside the map or in a wall."""
