"""Where a fast/slow robot is, conservatively: the sensed region and whether it is inside.

Under fast/slow semantics (docs/language.md "Motion under fast/slow semantics") the strategy reads
two location inputs: the region the robot was last sensed inside, and whether it is
inside that region now. For what the strategy assumes to hold on the ground, "inside"
must mean *certainly* inside: the localized position lies in the region's polygon by
more than the localization uncertainty, with a margin, so that the true position is in
the region whenever the sensor says so.

- The robot enters a region (the sensed region becomes it, `inside` true) once its
  position is deeper than ``enter_margin + sigmas * std`` inside the polygon [m], `std`
  being the localizer's position standard deviation.
- It stays inside while deeper than ``exit_margin + sigmas * std``; below that, `inside`
  turns false and the sensed region stays what it was until the robot enters another
  region (or comes back deep into this one). ``exit_margin < enter_margin`` is the
  hysteresis: noise at a border does not toggle the input.

`RegionSensor.update(x, y, std)` returns ``(region, inside)``; before the first position
inside some region it returns ``(None, False)``. The first region needs only the exit
depth, so that a robot placed near a border starts.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from mrs_synthesis.maps.regions import Region


@dataclass(frozen=True)
class SensorConfig:
    enter_margin: float = 0.05    # [m] depth to enter a region, beyond the uncertainty
    exit_margin: float = 0.02     # [m] depth below which the robot is no longer inside
    sigmas: float = 2.0           # localization standard deviations added to both margins

    def __post_init__(self) -> None:
        for name in ("enter_margin", "exit_margin", "sigmas"):
            value = getattr(self, name)
            if not math.isfinite(value) or value < 0:
                raise ValueError(f"{name} must be a number >= 0, got {value!r}")
        if self.exit_margin > self.enter_margin:
            raise ValueError(f"exit_margin ({self.exit_margin}) must not exceed enter_margin "
                             f"({self.enter_margin})")


def depth_in(polygon: list[tuple[float, float]], x: float, y: float) -> float:
    """How deep [m] point (x, y) lies inside `polygon`: the distance to its boundary,
    negative outside."""
    best = math.inf
    for (x1, y1), (x2, y2) in zip(polygon, polygon[1:] + polygon[:1]):
        dx, dy = x2 - x1, y2 - y1
        length2 = dx * dx + dy * dy
        t = 0.0 if length2 == 0 else min(max(((x - x1) * dx + (y - y1) * dy) / length2, 0.0), 1.0)
        best = min(best, math.hypot(x - x1 - t * dx, y - y1 - t * dy))
    return best if point_in_polygon(polygon, x, y) else -best


def point_in_polygon(polygon: list[tuple[float, float]], x: float, y: float) -> bool:
    """Whether (x, y) lies inside `polygon`, by the even-odd rule of
    `mrs_synthesis.maps.regions.points_in_polygon` (the same edges count), for one point
    without numpy's per-call cost: the sensor asks it for every region at ~location_rate."""
    inside = False
    for (x1, y1), (x2, y2) in zip(polygon, polygon[1:] + polygon[:1]):
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


class RegionSensor:
    """The sensed region and `inside` of one robot over a RegionMap's regions."""

    def __init__(self, regions: Iterable[Region], config: SensorConfig = SensorConfig()) -> None:
        self.regions: list[tuple[str, list[tuple[float, float]]]] = [
            (r.name, list(r.polygon)) for r in regions]
        # each polygon's bounding box, so that `update` skips the regions a point is not in
        self._boxes = [(min(x for x, _ in poly), min(y for _, y in poly),
                        max(x for x, _ in poly), max(y for _, y in poly))
                       for _, poly in self.regions]
        self.config = config
        self.region: str | None = None
        self.inside = False

    def containing(self, x: float, y: float) -> dict[str, float]:
        """{region name: depth [m]} of the regions that contain point (x, y) (`depth_in`
        >= 0), without the distances to the other regions' borders: the warehouse of
        ten has 35 regions, and the sensor runs at ~location_rate."""
        return {name: depth_in(poly, x, y)
                for (name, poly), (x0, y0, x1, y1) in zip(self.regions, self._boxes)
                if x0 <= x <= x1 and y0 <= y <= y1 and point_in_polygon(poly, x, y)}

    def update(self, x: float, y: float, std: float) -> tuple[str | None, bool]:
        """Feed a localized position (x, y) [m] with position standard deviation `std` [m];
        return the new ``(region, inside)``. A non-finite input changes nothing."""
        if not all(math.isfinite(v) for v in (x, y, std)):
            return self.region, self.inside
        c = self.config
        slack = c.sigmas * max(std, 0.0)
        # both thresholds are >= 0, so only the regions that contain the point can pass
        depths = self.containing(x, y)
        if self.region is not None and self.inside:
            if depths.get(self.region, -math.inf) > c.exit_margin + slack:
                return self.region, True
            self.inside = False
        enter = c.enter_margin if self.region is not None else c.exit_margin   # at start
        deep = [(d, name) for name, d in depths.items() if d > enter + slack]
        if deep:
            _, name = max(deep)
            self.region, self.inside = name, True
        return self.region, self.inside
