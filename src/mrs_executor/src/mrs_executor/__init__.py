"""mrs_executor: runs synthesized automata on robots.

ROS-free cores (the automaton runtime, navigation algorithms under `navigation/`, the
mission runner's planning) and thin ROS bindings in `ros_*.py` modules and `nodes/`.
"""

__version__ = "0.1.0"
