"""The node's parameters: defaults, conversions, and errors naming the parameter."""

import pytest

from mrs_sim_bridge.params import ParamError, read_params


def test_defaults():
    config, unknown = read_params({"scenario": "s.yaml"})
    assert unknown == []
    assert (config.scenario, config.map, config.real_time_factor, config.queue_size) == (
        "s.yaml", "", 0.0, 0)
    sim = config.sim
    assert (sim.physics_rate, sim.odom_rate, sim.scan_rate, sim.clock_rate) == (100, 50, 10, 100)
    assert (sim.laser.beams, sim.laser.range_max, sim.odom_noise.yaw_drift) == (360, 8.0, 0.005)


def test_values_reach_their_configs():
    config, unknown = read_params({
        "scenario": "s.yaml", "map": "m.yaml", "real_time_factor": 2, "scan_beams": 720,
        "scan_noise": 0.0, "odom_sigma_trans": 0.1, "odom_rate": 25, "gui": True, "seed": 4,
        "wait_for": "/R1/odom", "colour": "red"})
    assert unknown == ["colour"]
    assert config.map == "m.yaml" and config.real_time_factor == 2.0
    assert config.wait_for == ("/R1/odom",) and config.wait_for_node == ""
    sim = config.sim
    assert (sim.laser.beams, sim.laser.noise, sim.odom_noise.sigma_trans) == (720, 0.0, 0.1)
    assert (sim.odom_rate, sim.gui, sim.seed) == (25.0, True, 4)
    config, unknown = read_params({"scenario": "s", "wait_for": ["/tf"], "wait_for_node": "/rec"})
    assert (config.wait_for, config.wait_for_node, unknown) == (("/tf",), "/rec", [])


@pytest.mark.parametrize("params,message", [
    ({}, "sim_bridge: ~scenario: required"),
    ({"scenario": "s", "scan_beams": 36.5}, "sim_bridge: ~scan_beams: must be an integer"),
    ({"scenario": "s", "scan_beams": 0}, "sim_bridge: ~scan_beams: beams must be an integer in 1..16384"),
    ({"scenario": "s", "gui": "yes"}, "sim_bridge: ~gui: must be true or false"),
    ({"scenario": "s", "real_time_factor": -1}, "sim_bridge: ~real_time_factor: must be >= 0"),
    ({"scenario": "s", "odom_rate": 1000},
     "sim_bridge: ~odom_rate: odom_rate must be in (0, physics_rate=100]"),
    ({"scenario": "s", "scan_range_max": 0.05}, "sim_bridge: ~scan_range_min: range_min and range_max"),
    ({"scenario": "s", "odom_sigma_rot": -0.1}, "sim_bridge: ~odom_sigma_rot: sigma_rot must be >= 0"),
    ({"scenario": "s", "wait_for": [3]}, "sim_bridge: ~wait_for: must be a list of topic names"),
])
def test_bad_parameters(params, message):
    with pytest.raises(ParamError) as info:
        read_params(params)
    assert str(info.value).startswith(message), str(info.value)
