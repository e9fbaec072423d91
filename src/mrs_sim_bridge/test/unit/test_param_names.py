"""Unknown private parameters and the nearest known name (no ROS)."""

from mrs_sim_bridge.params import KNOWN
from mrs_synthesis.node_edge import nearest_name, parameter_warnings, unknown_parameters

LOCALIZER = {"laser_sigma_hit", "laser_z_hit", "laser_z_rand", "odom_alpha1", "odom_alpha2",
             "update_min_d", "update_min_a", "initial_pose_x"}


def test_nearest_name_is_the_most_similar_known_one():
    cases = [("laser_sigma_hitt", "laser_sigma_hit"), ("update_mind", "update_min_d"),
             ("odom_alpha_1", "odom_alpha1"), ("initial_pose_X", "initial_pose_x"),
             ("laser_z_rnd", "laser_z_rand")]
    for name, want in cases:
        got = nearest_name(name, LOCALIZER)
        assert got == want, (name, got)
    assert nearest_name("anything", set()) is None


def test_unknown_parameters_are_listed_sorted_with_their_nearest():
    given = {"update_min_d": 0.1, "zzz": 1, "laser_sigma_hitt": 0.1, "odom_alpha1": 0.05}
    got = unknown_parameters(given, LOCALIZER)
    assert [name for name, _ in got] == ["laser_sigma_hitt", "zzz"], got
    assert got[0] == ("laser_sigma_hitt", "laser_sigma_hit"), got
    assert got[1][1] in LOCALIZER, got      # always some known name, however far
    assert unknown_parameters({"update_min_d": 1}, LOCALIZER) == []
    assert unknown_parameters({}, LOCALIZER) == []


def test_warnings_name_the_parameter_and_the_nearest_known_one():
    got = parameter_warnings("localizer", {"laser_sigma_hitt": 0.1, "update_min_d": 0.1},
                             LOCALIZER)
    assert got == ["localizer: unknown parameter ~laser_sigma_hitt (ignored); the nearest "
                   "known one is ~laser_sigma_hit"], got


def test_accepted_but_unimplemented_parameters_say_what_happens_instead():
    unimplemented = {"laser_model_type": "always likelihood_field",
                     "do_beamskip": "no beam skipping"}
    given = {"laser_model_type": "beam", "laser_model_typ": "beam", "laser_z_hit": 0.9}
    got = parameter_warnings("localizer", given, LOCALIZER, unimplemented)
    assert got == [
        "localizer: unknown parameter ~laser_model_typ (ignored); the nearest known one is "
        "~laser_model_type",
        "localizer: ~laser_model_type is accepted but not implemented (ignored): always "
        "likelihood_field",
    ], got
    assert parameter_warnings("localizer", {"laser_z_hit": 0.9}, LOCALIZER, unimplemented) == []


def test_the_bridge_names_its_own_parameters():
    got = parameter_warnings("sim_bridge", {"scenario": "x", "scan_beam": 90,
                                            "real_time_factor": 1.0}, KNOWN)
    assert got == ["sim_bridge: unknown parameter ~scan_beam (ignored); the nearest known "
                   "one is ~scan_beams"], got


def test_the_module_needs_no_ros(monkeypatch):
    import importlib
    import sys
    monkeypatch.setitem(sys.modules, "rospy", None)
    monkeypatch.delitem(sys.modules, "mrs_synthesis.node_edge")
    module = importlib.import_module("mrs_synthesis.node_edge")
    assert module.nearest_name("a", {"a"}) == "a"
