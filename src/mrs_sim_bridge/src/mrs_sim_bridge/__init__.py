"""mrs_sim_bridge: the simulated world behind the topics of a real robot base.

A ROS-free core (world from a map, robots, sensors, scenario) and the thin `sim_bridge`
node in `nodes/` with its `ros_*.py` bindings.
"""

__version__ = "0.1.0"
