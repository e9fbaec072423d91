"""Colours of a mission's regions, robots and events, chosen so that a screenshot can be
read back (`screen`): each region and robot has its own hue; regions are pale (low
saturation, drawn translucent over the map) and robots saturated and opaque, so a pixel's
hue and saturation tell which one it shows. Hues near the tf axes' red, green and blue
(0, 120, 240 deg) and the events' yellow are avoided."""

from __future__ import annotations

import colorsys

RGB = tuple[float, float, float]      # each in 0..1

REGION_HUES = (95, 200, 25, 160, 270, 140, 215, 340, 180, 80, 320, 295)   # [deg]
ROBOT_HUES = (300, 35, 175, 275, 150, 205, 15, 320)                       # [deg]
EVENT_HUE = 55                                                            # [deg]
REGION_SATURATION = 0.6
REGION_FILL_ALPHA = 0.35
ROBOT_SATURATION = 1.0


def rgb(hue: float, saturation: float, value: float = 1.0) -> RGB:
    """(r, g, b) in 0..1 of a hue [deg], saturation and value (HSV)."""
    return colorsys.hsv_to_rgb((hue % 360) / 360.0, saturation, value)


def region_hue(index: int) -> int:
    """Hue [deg] of the region at `index` of the regions file (cycling past the table)."""
    return REGION_HUES[index % len(REGION_HUES)]


def robot_hue(index: int) -> int:
    """Hue [deg] of the robot at `index` of the mission (cycling past the table)."""
    return ROBOT_HUES[index % len(ROBOT_HUES)]


def region_rgb(index: int) -> RGB:
    return rgb(region_hue(index), REGION_SATURATION)


def robot_rgb(index: int) -> RGB:
    return rgb(robot_hue(index), ROBOT_SATURATION)


def event_rgb() -> RGB:
    return rgb(EVENT_HUE, 0.9)


def robot_text_rgb(index: int) -> RGB:
    """A robot's text: its hue, dark (readable on the pale regions) and half saturated, so
    that the text, drawn over the robot in a top-down view, never counts as the robot's
    body in a screenshot (`screen.ROBOT_SATURATION_MIN`)."""
    return rgb(robot_hue(index), 0.5, 0.4)


def event_text_rgb() -> RGB:
    return rgb(EVENT_HUE, 0.9, 0.4)
