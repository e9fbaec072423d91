"""The `sim_bridge` node's parameters, read once into frozen, validated configs (ROS-free).

`read_params(params)` takes the node's private parameters as a dict (what
`rospy.get_param("~")` returns) and returns a `BridgeConfig` holding a `SimConfig`. A bad
value is a `ParamError` naming the parameter; an unknown one is listed in `unknown`.
"""

import math
from dataclasses import dataclass, fields

from mrs_synthesis.errors import MrsError

from .laser import LaserConfig
from .odometry import OdometryNoise
from .simulation import SimConfig


class ParamError(MrsError):
    """A bad node parameter: `sim_bridge: ~name: problem`."""

    def __init__(self, name, problem):
        super().__init__(f"sim_bridge: ~{name}: {problem}")
        self.name = name


@dataclass(frozen=True)
class BridgeConfig:
    scenario: str
    map: str = ""                 # overrides the scenario's map
    real_time_factor: float = 0.0  # 0: as fast as possible
    duration: float = 0.0         # [s] of simulated time, then exit; 0: run until shut down
    queue_size: int = 0           # 0: publish synchronously (fastest)
    wait_for: tuple = ()          # topics that need a subscriber before time starts
    wait_for_node: str = ""       # when set, the subscriber must be this node
    sim: SimConfig = SimConfig()


# ~name -> (config part, field)
SIM_FIELDS = {name: ("sim", name) for name in
              ("physics_rate", "clock_rate", "odom_rate", "ground_truth_rate", "scan_rate",
               "sensor_rate", "scenario_rate", "seed", "gui")}
LASER_FIELDS = {f"scan_{f.name}": ("laser", f.name) for f in fields(LaserConfig)}
NOISE_FIELDS = {f"odom_{f.name}": ("odom_noise", f.name) for f in fields(OdometryNoise)}
BRIDGE_FIELDS = ("scenario", "map", "real_time_factor", "duration", "queue_size", "wait_for",
                 "wait_for_node")
KNOWN = set(SIM_FIELDS) | set(LASER_FIELDS) | set(NOISE_FIELDS) | set(BRIDGE_FIELDS)


def _convert(name, value, default):
    """`value` as the type of `default`, or ParamError."""
    if isinstance(default, bool):
        if isinstance(value, bool):
            return value
        raise ParamError(name, f"must be true or false, got {value!r}")
    if isinstance(default, int):
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        raise ParamError(name, f"must be an integer, got {value!r}")
    if isinstance(default, float):
        if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
            return float(value)
        raise ParamError(name, f"must be a number, got {value!r}")
    if isinstance(default, str):
        if isinstance(value, str):
            return value
        raise ParamError(name, f"must be a string, got {value!r}")
    raise AssertionError(f"no conversion for ~{name}")


def read_params(params):
    """(BridgeConfig, unknown parameter names) from the private parameters `params`."""
    params = dict(params or {})
    unknown = sorted(k for k in params if k not in KNOWN)
    scenario = params.get("scenario", "")
    if not isinstance(scenario, str) or not scenario:
        raise ParamError("scenario", "required: the path of a *.scenario.yaml file")
    parts = {"sim": {}, "laser": {}, "odom_noise": {}}
    defaults = {"sim": SimConfig(), "laser": LaserConfig(), "odom_noise": OdometryNoise()}
    for table in (SIM_FIELDS, LASER_FIELDS, NOISE_FIELDS):
        for name, (part, field) in table.items():
            if name in params:
                default = getattr(defaults[part], field)
                parts[part][field] = _convert(name, params[name], default)
    bridge = {}
    for name in BRIDGE_FIELDS[1:5]:
        if name in params:
            bridge[name] = _convert(name, params[name], getattr(BridgeConfig, name))
    wait_for = params.get("wait_for", [])
    if isinstance(wait_for, str):
        wait_for = [wait_for] if wait_for else []
    if not (isinstance(wait_for, list) and all(isinstance(t, str) and t for t in wait_for)):
        raise ParamError("wait_for", f"must be a list of topic names, got {wait_for!r}")
    if "wait_for_node" in params:
        bridge["wait_for_node"] = _convert("wait_for_node", params["wait_for_node"], "")
    for name in ("real_time_factor", "duration"):
        if bridge.get(name, 0.0) < 0:
            raise ParamError(name, f"must be >= 0, got {bridge[name]}")
    if bridge.get("queue_size", 0) < 0:
        raise ParamError("queue_size", f"must be >= 0, got {bridge['queue_size']}")
    sim = SimConfig(**parts["sim"], laser=LaserConfig(**parts["laser"]),
                    odom_noise=OdometryNoise(**parts["odom_noise"]))
    try:
        sim.check()
    except ValueError as exc:
        raise ParamError(_param_of(str(exc)), str(exc)) from None
    return BridgeConfig(scenario, sim=sim, wait_for=tuple(wait_for), **bridge), unknown


def _param_of(message):
    """The ~name a config check message is about (its first word)."""
    word = message.split()[0]
    for table in (LASER_FIELDS, NOISE_FIELDS):
        for name, (_, field) in table.items():
            if field == word:
                return name
    return word
