"""A simple URDF per robot, matching the simulator bridge's frames: the link `R/base_link`
(a cylinder of the robot's radius, as tall as the bridge's body, in the robot's colour,
with a dark box at its front) and the laser link `R/base_scan`, joined by a fixed joint
`scan_height` above `R/base_link` (the bridge's `~scan_height`, the tf it publishes on
/tf_static). Link names carry the robot's prefix, so robot_state_publisher and rviz's
RobotModel need no tf prefix."""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

from . import colors

BODY_CLEARANCE = 0.05   # [m] the bridge's body top below the laser plane (mrs_sim_bridge)
LASER_RADIUS = 0.04     # [m]
LASER_LENGTH = 0.04     # [m]


def body_height(height: float, scan_height: float) -> float:
    """The bridge's body height: the robot's, at most `BODY_CLEARANCE` below the laser."""
    return min(float(height), float(scan_height) - BODY_CLEARANCE)


def robot_urdf(robot: str, index: int, radius: float, height: float, scan_height: float) -> str:
    """The URDF (text) of robot `robot`, the `index`-th of the mission (its colour):
    `radius`, `height` [m] of its body, laser `scan_height` [m] above base_link."""
    if not (radius > 0 and height > 0 and scan_height > BODY_CLEARANCE):
        raise ValueError(f"robot {robot}: radius {radius}, height {height} and scan height "
                         f"{scan_height} must be positive (scan height > {BODY_CLEARANCE} m)")
    h = body_height(height, scan_height)
    r, g, b = colors.robot_rgb(index)
    base, scan = f"{robot}/base_link", f"{robot}/base_scan"
    nose = 0.35 * radius
    return f"""<?xml version="1.0"?>
<robot name={quoteattr(robot)}>
  <material name={quoteattr(robot + "_body")}><color rgba="{r:.3f} {g:.3f} {b:.3f} 1"/></material>
  <material name={quoteattr(robot + "_dark")}><color rgba="0.15 0.15 0.15 1"/></material>
  <link name={quoteattr(base)}>
    <visual>
      <origin xyz="0 0 {h / 2:.4f}"/>
      <geometry><cylinder radius="{radius:.4f}" length="{h:.4f}"/></geometry>
      <material name={quoteattr(robot + "_body")}/>
    </visual>
    <visual>
      <origin xyz="{radius - nose / 2:.4f} 0 {h + 0.005:.4f}"/>
      <geometry><box size="{nose:.4f} {nose:.4f} 0.01"/></geometry>
      <material name={quoteattr(robot + "_dark")}/>
    </visual>
    <collision>
      <origin xyz="0 0 {h / 2:.4f}"/>
      <geometry><cylinder radius="{radius:.4f}" length="{h:.4f}"/></geometry>
    </collision>
  </link>
  <link name={quoteattr(scan)}>
    <visual>
      <geometry><cylinder radius="{LASER_RADIUS}" length="{LASER_LENGTH}"/></geometry>
      <material name={quoteattr(robot + "_dark")}/>
    </visual>
  </link>
  <joint name={quoteattr(robot + "/base_scan_joint")} type="fixed">
    <parent link={quoteattr(base)}/>
    <child link={quoteattr(scan)}/>
    <origin xyz="0 0 {scan_height:.4f}"/>
  </joint>
</robot>
"""
