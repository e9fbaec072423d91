"""The `sim_bridge` node's parameters, read once into frozen, validated configs (ROS-free).

`read_params(params)` takes the node's private parameters as a dict (what
`rospy.get_param("~", {})` returns) and returns a `BridgeConfig` holding a `SimConfig`,
read by the reader every node shares (`mrs_synthesis.node_edge.read_params`): the laser's
settings are `~scan_<field>` of `LaserConfig`, the odometry errors `~odom_<field>` of
`OdometryNoise`. A bad value is a `ParamError` naming the parameter
(``sim_bridge: ~scan_beams: must be an integer, got 36.5``); unknown names are listed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from mrs_synthesis.node_edge import ParamError, checked, param, param_names
from mrs_synthesis.node_edge import read_params as read_fields

from .laser import LaserConfig
from .odometry import OdometryNoise
from .simulation import SimConfig

__all__ = ["BridgeConfig", "KNOWN", "NODE", "ParamError", "read_params"]

NODE = "sim_bridge"


@dataclass(frozen=True)
class BridgeConfig:
    scenario: str = param("", required="the path of a *.scenario.yaml file")
    map: str = ""                 # overrides the scenario's map
    real_time_factor: float = param(0.0, at_least=0)   # 0: as fast as possible
    duration: float = param(0.0, at_least=0)  # [s] of simulated time, then exit; 0: run until shut down
    queue_size: int = param(0, at_least=0)    # 0: publish synchronously (fastest)
    wait_for: tuple[str, ...] = param((), kind="a list of topic names")  # subscribed before time starts
    wait_for_node: str = ""       # when set, the subscriber must be this node
    # executors' status topics (mrs_msgs/ExecutorStatus): until each has chosen its
    # initial state (or halted), time runs at most at startup_real_time_factor
    startup_status: tuple[str, ...] = param((), kind="a list of topic names")
    startup_real_time_factor: float = param(1.0, above=0)
    robot_tf_topic: str = ""      # also each robot's odom tf on R/<this> ("tf"); "": not
    sim: SimConfig = SimConfig()


LASER_PREFIX, NOISE_PREFIX = "scan_", "odom_"
PARTS = ("laser", "odom_noise")          # SimConfig's fields that are configs of their own
KNOWN = (param_names(BridgeConfig, skip=("sim",)) | param_names(SimConfig, skip=PARTS)
         | param_names(LaserConfig, LASER_PREFIX) | param_names(OdometryNoise, NOISE_PREFIX))


def read_params(params: Mapping[str, Any] | None) -> tuple[BridgeConfig, list[str]]:
    """(BridgeConfig, unknown parameter names) from the private parameters `params`."""
    params = dict(params or {})
    unknown = sorted(k for k in params if k not in KNOWN)
    laser = read_fields(LaserConfig, params, NODE, prefix=LASER_PREFIX)
    noise = read_fields(OdometryNoise, params, NODE, prefix=NOISE_PREFIX)
    sim = read_fields(SimConfig, params, NODE, fixed={"laser": laser, "odom_noise": noise},
                      check=False)
    names = {f.name: f.name for f in fields(SimConfig) if f.name not in PARTS}
    names |= {f.name: LASER_PREFIX + f.name for f in fields(LaserConfig)}
    names |= {f.name: NOISE_PREFIX + f.name for f in fields(OdometryNoise)}
    checked(sim, NODE, names)           # the rates against physics_rate, the laser's height
    config = read_fields(BridgeConfig, params, NODE, fixed={"sim": sim})
    return config, unknown
