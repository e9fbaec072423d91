"""The navigation state machine behind the `/R/navigate` action, ROS-free: what move_base
does between a goal and a result (ROS navigation, move_base 1.16: plan, control,
replan, give up), for a goal that is a region or a pose.

    start(goal) -> ACTIVE --step()--> plan / follow / replan --> SUCCEEDED
                     |                  | no path now, but one without the marked
                     |                  v obstacles: WAITING (stopped), retrying
                     |               BLOCKED after `blocked_timeout` or no progress
                     +-- cancel() or a new goal: PREEMPTED (the robot is stopped)

- A region goal drives to `goals.region_goal` (reachable, deep inside the region) and
  succeeds as soon as the localized pose is `arrival_margin` inside the region; a pose
  goal succeeds at the pose within the follower's tolerances. With `keep_to_regions`
  (the default) the path of a region goal keeps the robot's centre in the region it
  starts in, the goal region and cells of no region (`goals.corridor`), so a move
  between adjacent regions never crosses a third one, as the synthesized controllers
  assume (the map's adjacency guarantees such a path); so does the path of a pose goal
  that lies in a region (a `move_base` goal standing for it, `goals.pose_goal`).
- Replanning: at `planner_frequency`, when the robot is `off_path_distance` from the
  path, and when marked obstacles (laser points the map does not explain) block the path
  ahead.
- Failures: INVALID_GOAL (unknown region, pose off the map or in a wall), NO_PATH (none
  even on the static map), BLOCKED, LOCALIZATION_LOST (no pose, or a position standard
  deviation above `localization_max_std`, for `localization_timeout`).
Result codes equal mrs_msgs/Navigate's.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from . import NoPathError
from .costmap import INSCRIBED, Costmap, Floats
from .follower import FollowerConfig, PurePursuit
from .goals import RegionCells, arrived, corridor, depth, region_goal
from .lineofsight import segment_cells
from .planner import GridPlanner, Plan
from .pose2d import PoseLike

if TYPE_CHECKING:
    from mrs_synthesis.maps.regions import Region, RegionMap

log = logging.getLogger(__name__)

SUCCEEDED, NO_PATH, BLOCKED, LOCALIZATION_LOST, PREEMPTED, INVALID_GOAL = range(6)
REASONS = {SUCCEEDED: "succeeded", NO_PATH: "no path", BLOCKED: "blocked",
           LOCALIZATION_LOST: "localization lost", PREEMPTED: "preempted",
           INVALID_GOAL: "invalid goal"}
IDLE, ACTIVE, WAITING = "IDLE", "ACTIVE", "WAITING"


@dataclass(frozen=True)
class NavigatorConfig:
    region_margin: float = 0.4          # goal point depth inside a region, when it has room [m]
    arrival_margin: float = 0.25        # a region is reached this far inside it [m]
    planner_frequency: float = 1.0      # periodic replanning [Hz]; 0: only when needed
    off_path_distance: float = 0.35     # replan when this far from the path [m]
    blocked_check_distance: float = 1.5  # how far ahead marked obstacles trigger a replan [m]
    retry_period: float = 0.5           # replanning period while waiting [s]
    blocked_timeout: float = 15.0       # [s]
    progress_distance: float = 0.1      # [m] of progress needed every progress_timeout
    progress_timeout: float = 20.0      # [s]
    localization_max_std: float = 0.5   # [m]
    localization_timeout: float = 3.0   # [s]
    keep_to_regions: bool = True        # a region goal's path stays in its start and goal regions


@dataclass(frozen=True)
class Goal:
    """A region name, or a pose (x, y, yaw) in the map frame."""

    region: str = ""
    pose: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class Outcome:
    reason: int
    message: str

    @property
    def success(self) -> bool:
        return self.reason == SUCCEEDED


@dataclass(frozen=True)
class Step:
    """What one control step decided: the command (v [m/s], w [rad/s]), the distance left
    along the plan [m], the outcome when the goal ended, and whether the plan changed."""

    v: float
    w: float
    distance_remaining: float
    outcome: Outcome | None = None
    new_plan: bool = False


class Navigator:
    """Drives one robot to one goal at a time.

    `costmap` carries the static map and the marked obstacles (`observe` updates them);
    `static_costmap` (the same map, never marked) tells "no path at all" from "blocked";
    `regions` is a RegionMap.
    """

    def __init__(self, costmap: Costmap, static_costmap: Costmap, regions: RegionMap | None,
                 config: NavigatorConfig = NavigatorConfig(),
                 follower_config: FollowerConfig | None = None, search: str = "dijkstra",
                 cost_factor: float = 3.0) -> None:
        self.costmap = costmap
        self.regions = regions
        self.region_cells: dict[int, RegionCells] = {}   # id(costmap) -> its regions' cells
        self.config = config
        self.planner = GridPlanner(costmap, cost_factor=cost_factor, search=search)
        self.static_planner = GridPlanner(static_costmap, cost_factor=cost_factor, search=search)
        self.follower = PurePursuit(follower_config or FollowerConfig())
        self.state = IDLE
        self.goal: Goal | None = None
        self.plan: Plan | None = None
        self.restricted = False
        self.widened = False     # the current region goal is planned across other regions

    # -- goals --------------------------------------------------------------------------
    def start(self, goal: Goal, now: float, keep_velocity: bool = False) -> Outcome | None:
        """Accept `goal` (replacing any current one, which the caller reports PREEMPTED).
        With `keep_velocity` the robot is not stopped in between: the new goal starts from
        the velocity the last one left (a re-targeting while the robot drives). Returns an
        Outcome (INVALID_GOAL) when the goal cannot be accepted, else None."""
        last = self.follower.last
        self.follower.stop()
        if keep_velocity:
            self.follower.last = last
        self.plan = None
        self.goal = None
        self.state = IDLE
        self._unrestrict()
        self.widened = False
        problem = self._check(goal)
        if problem:
            return Outcome(INVALID_GOAL, problem)
        self.goal = goal
        self.target: Sequence[float] | None = goal.pose[:2] if goal.pose is not None else None
        self.state = ACTIVE
        self.last_plan_time: float | None = None
        self.last_check: float | None = None
        self.last_step: float | None = None
        self.blocked_since: float | None = None
        self.lost_since: float | None = now
        self.progress: tuple[float, tuple[float, ...] | None] = (now, None)
        self.plan_version: int | None = None
        if goal.region:
            self.arrival = self._arrival_margin(self._region(goal.region))
        return None

    def _region(self, name: str) -> Region:
        """Region `name` of the map (`_check` accepts region goals only with regions)."""
        if self.regions is None:
            raise AssertionError("a region goal without regions")
        return self.regions[name]

    def _active_goal(self) -> Goal:
        """The goal being driven to (the private steps run only while there is one)."""
        if self.goal is None:
            raise AssertionError("no goal is active")
        return self.goal

    def _check(self, goal: Goal) -> str | None:
        if goal.region:
            if self.regions is None or goal.region not in self.regions:
                names = ", ".join(self.regions.names) if self.regions is not None else "none"
                return f"unknown region '{goal.region}'; regions: {names}"
            return None
        if goal.pose is None:
            return "a goal needs a region name or a pose"
        x, y = goal.pose[0], goal.pose[1]
        row, col = self.costmap.world_to_cell(x, y)
        if not self.costmap.contains(row, col):
            return f"pose ({x:.2f}, {y:.2f}) is outside the map"
        if self.costmap.static_obstacles[row, col]:
            return f"pose ({x:.2f}, {y:.2f}) is in a wall"
        return None

    def _arrival_margin(self, region: Region) -> float:
        rows, cols, centres = self._cells(self.costmap).cells[region.name]
        deepest = float(depth(self.costmap, region, rows, cols, centres).max()) if len(rows) else 0
        return min(self.config.arrival_margin, 0.5 * deepest)

    def cancel(self) -> Outcome:
        """Stop the current goal (PREEMPTED) and the robot."""
        self.follower.stop()
        self.state, self.goal, self.plan = IDLE, None, None
        self._unrestrict()
        return Outcome(PREEMPTED, "cancelled")

    def _restrict(self, pose: PoseLike) -> None:
        """Keep a region goal's path to its start region, goal region and no region; and
        a pose goal's that lies in a region (a move_base goal standing for that region,
        `goals.pose_goal`) to its start region, that region and no region."""
        if not self.config.keep_to_regions or self.regions is None or self.restricted \
                or self.widened:
            return
        goal = self._active_goal()
        if goal.region:
            names = {goal.region}
        else:
            x, y, _ = _pose_of(goal)
            inside = self.regions.region_at(x, y)
            if inside is None:
                return
            names = {inside}
        here = self.regions.region_at(pose[0], pose[1])
        if here is not None:
            names.add(here)
        for cm in (self.costmap, self.static_planner.costmap):
            cm.restrict(corridor(cm, self.regions, names, self._cells(cm)))
        self.restricted = True

    def _cells(self, costmap: Costmap) -> RegionCells:
        """The regions' cells on `costmap` (one of this navigator's two), made once."""
        if self.regions is None:
            raise AssertionError("region cells without regions")
        key = id(costmap)
        if key not in self.region_cells:
            self.region_cells[key] = RegionCells(costmap, self.regions)
        return self.region_cells[key]

    def _unrestrict(self) -> None:
        if self.restricted:
            for cm in (self.costmap, self.static_planner.costmap):
                cm.restrict(None)
        self.restricted = False

    # -- obstacles ----------------------------------------------------------------------
    def observe(self, points: Floats | Sequence[Sequence[float]]) -> None:
        """Laser end points (N x 2, map frame) the map does not explain become the marked
        obstacles of the costmap (replacing the previous ones)."""
        self.costmap.mark(points)

    # -- control ------------------------------------------------------------------------
    def step(self, now: float, pose: PoseLike | None, position_std: float) -> Step:
        """One control step at time `now` [s] with the localized `pose` (x, y, yaw), or None
        when there is none, and its position standard deviation [m]."""
        if self.state == IDLE:
            return Step(0.0, 0.0, 0.0)
        dt = 0.0 if self.last_step is None else max(now - self.last_step, 0.0)
        self.last_step = now
        lost = self._localization(now, pose, position_std)
        if lost is not None:
            return lost
        if pose is None:
            raise AssertionError("_localization ends a step without a pose")
        if self._arrived(pose):
            return self._finish(Outcome(SUCCEEDED, self._arrival_text(pose)))
        new_plan = False
        if self._needs_plan(now, pose):
            ended = self._replan(now, pose)
            if ended is not None:
                return ended
            new_plan = self.state == ACTIVE
        if self.state == WAITING:
            return self._wait(now)
        v, w = self.follower.command(pose, dt)
        stuck = self._progress(now, pose)
        if stuck is not None:
            return stuck
        if self.follower.done:  # a pose goal reached, or a region's point (a small region)
            text = self._arrival_text(pose) if self._active_goal().region else "reached the pose"
            return self._finish(Outcome(SUCCEEDED, text))
        return Step(v, w, self.follower.remaining, new_plan=new_plan)

    def _finish(self, outcome: Outcome) -> Step:
        self.follower.stop()
        remaining = 0.0 if outcome.success else self.follower.remaining
        self.state, self.goal = IDLE, None
        self._unrestrict()
        level = logging.INFO if outcome.success else logging.WARNING
        log.log(level, "navigation %s: %s", REASONS[outcome.reason], outcome.message)
        return Step(0.0, 0.0, remaining, outcome)

    def _localization(self, now: float, pose: PoseLike | None, position_std: float) -> Step | None:
        c = self.config
        if pose is not None and position_std <= c.localization_max_std:
            self.lost_since = None
            return None
        if self.lost_since is None:
            self.lost_since = now
        if now - self.lost_since >= c.localization_timeout:
            what = "no pose" if pose is None else f"position std {position_std:.2f} m"
            return self._finish(Outcome(LOCALIZATION_LOST, f"{what} for "
                                        f"{now - self.lost_since:.1f} s"))
        self.follower.last = (0.0, 0.0)
        return Step(0.0, 0.0, self.follower.remaining)

    def _arrived(self, pose: PoseLike) -> bool:
        goal = self._active_goal()
        if goal.region:
            return arrived(self._region(goal.region), pose[:2], self.arrival)
        return False  # a pose goal ends when the follower has reached the pose and heading

    def _arrival_text(self, pose: PoseLike) -> str:
        goal = self._active_goal()
        return f"inside {goal.region} at ({pose[0]:.2f}, {pose[1]:.2f})"

    # -- planning -----------------------------------------------------------------------
    def _needs_plan(self, now: float, pose: PoseLike) -> bool:
        c = self.config
        if self.plan is None and self.state == ACTIVE:
            return True
        since = math.inf if self.last_plan_time is None else now - self.last_plan_time
        if self.state == WAITING:
            return since >= c.retry_period
        if c.planner_frequency > 0 and since >= 1.0 / c.planner_frequency:
            return True
        if self.follower.cross_track > c.off_path_distance:
            return since >= c.retry_period
        # marked obstacles: look ahead again whenever they change or the robot moved on
        changed = self.plan_version != self.costmap.version
        checked = math.inf if self.last_check is None else now - self.last_check
        if (changed or self.costmap.marked.any()) and checked >= c.retry_period:
            self.plan_version = self.costmap.version
            self.last_check = now
            return self._path_blocked()
        return False

    def _path_blocked(self) -> bool:
        """Whether the path within `blocked_check_distance` ahead crosses a cell the robot
        cannot occupy (the first robot radius is skipped: the robot is there already)."""
        ahead = self.follower.ahead(self.config.blocked_check_distance,
                                    skip=self.costmap.inscribed_radius)
        if len(ahead) < 2:
            return False
        rows, cols = self.costmap.world_to_cells(ahead)
        for a, b in zip(zip(rows, cols), list(zip(rows, cols))[1:]):
            rr, cc = segment_cells(a, b)
            inside = (rr >= 0) & (rr < self.costmap.shape[0]) & (cc >= 0) & (cc < self.costmap.shape[1])
            if not inside.all() or not self.costmap.traversable()[rr, cc].all():
                return True
        return False

    def _target(self, costmap: Costmap, pose: PoseLike) -> Sequence[float]:
        """The point to plan to: the pose goal's, or a region's (kept while passable)."""
        goal = self._active_goal()
        if not goal.region:
            return _pose_of(goal)[:2]
        if costmap is self.costmap and self.target is not None and \
                costmap.cost_at(*self.target) < INSCRIBED:
            return self.target
        return region_goal(costmap, self._region(goal.region), pose[:2],
                           self.config.region_margin)

    def _replan(self, now: float, pose: PoseLike) -> Step | None:
        """Plan from `pose`; returns a finished Step when the goal ends (NO_PATH)."""
        goal = self._active_goal()
        self._restrict(pose)
        self.last_plan_time = now
        self.plan_version = self.costmap.version
        try:
            self.target = self._target(self.costmap, pose)
            plan = self.planner.plan(pose[:2], self.target)
        except NoPathError as exc:
            return self._no_path(now, pose, exc)
        self.plan = plan
        yaw = goal.pose[2] if goal.pose is not None and not goal.region else None
        self.follower.set_path(plan.points, goal_yaw=yaw)
        if self.state == WAITING and self.blocked_since is not None:
            log.info("navigation: path free again after %.1f s", now - self.blocked_since)
        self.state, self.blocked_since = ACTIVE, None
        return None

    def _no_path(self, now: float, pose: PoseLike, exc: NoPathError) -> Step | None:
        """No path with the marked obstacles: wait if the static map has one. A region goal
        that is not adjacent to the start region has no path within the two: it is planned
        across the others (a synthesized controller never asks for one)."""
        goal = self._active_goal()
        try:
            self.static_planner.plan(pose[:2], self._target(self.static_planner.costmap, pose))
        except NoPathError as static_exc:
            if self.restricted:
                where = goal.region or "({:.2f}, {:.2f})".format(*_pose_of(goal)[:2])
                log.info("navigation: no path to %s through the start and goal regions "
                         "only (%s); planning across other regions", where, static_exc)
                self._unrestrict()
                self.widened = True
                return self._replan(now, pose)
            return self._finish(Outcome(NO_PATH, str(static_exc)))
        if self.state != WAITING:
            log.info("navigation: path blocked (%s); waiting", exc)
            self.blocked_since = now
        self.state = WAITING
        self.follower.last = (0.0, 0.0)
        return None

    def _wait(self, now: float) -> Step:
        since = self.blocked_since
        if since is None:
            raise AssertionError("waiting without blocked_since")
        if now - since >= self.config.blocked_timeout:
            return self._finish(Outcome(BLOCKED, f"path blocked for {now - since:.1f} s"))
        return Step(0.0, 0.0, self.follower.remaining)

    def _progress(self, now: float, pose: PoseLike) -> Step | None:
        """BLOCKED when the robot has not moved `progress_distance` in `progress_timeout`."""
        t, where = self.progress
        if where is None or math.dist(where, pose[:2]) >= self.config.progress_distance:
            self.progress = (now, tuple(pose[:2]))
            return None
        if now - t >= self.config.progress_timeout:
            return self._finish(Outcome(BLOCKED, f"no progress for {now - t:.1f} s"))
        return None


def _pose_of(goal: Goal) -> tuple[float, float, float]:
    """The pose of a pose goal (`_check` accepts a goal without a region only with one)."""
    if goal.pose is None:
        raise AssertionError("a pose goal without a pose")
    return goal.pose
