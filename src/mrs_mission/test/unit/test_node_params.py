"""Each node's known ~params: the runner passes none they do not know, the localizer's
amcl parameters that are accepted but not implemented are the README's table (no roscore:
the node modules are imported, never run)."""

import os
import re

import pytest

from mrs_executor import ros_executor, ros_localizer, ros_navigator
from mrs_executor.navigation.mcl import AMCL_UNIMPLEMENTED
from mrs_mission import plan
from mrs_sim_bridge.params import KNOWN as BRIDGE_KNOWN
from mrs_synthesis.node_edge import param_names, parameter_warnings

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
ROBOT = plan.RobotPlan("R1", (4.0, 3.0, 0.0), "Yard", 0.2, "/tmp/R1.automaton.json", True,
                       ("Waste",))
CONFIG = plan.MissionConfig("s.scenario.yaml", "r.regions.yaml", (ROBOT,), "m.bag")

KNOWN = {
    "bridge": BRIDGE_KNOWN,
    "localizer": ros_localizer.known_parameters(),
    "navigator": ros_navigator.known_parameters(),
    "executor": param_names(ros_executor.Config),
}


def private_params(argv):
    return {a[1:].split(":=", 1)[0] for a in argv if re.match(r"_[a-z]", a)}


@pytest.mark.parametrize("planned", plan.plan_nodes(CONFIG), ids=lambda p: p.spec.name)
def test_the_runner_gives_each_node_only_parameters_it_knows(planned):
    given = private_params(planned.spec.argv)
    assert given, planned.spec.argv
    got = parameter_warnings(planned.spec.stage, given, KNOWN[planned.spec.stage],
                             AMCL_UNIMPLEMENTED if planned.spec.stage == "localizer" else None)
    assert got == [], got


def test_amcl_parameters_the_localizer_reads_are_not_listed_as_unimplemented():
    both = set(AMCL_UNIMPLEMENTED) & ros_localizer.known_parameters()
    assert both == set(), both
    for name in ("laser_sigma_hit", "odom_alpha4", "update_min_a", "transform_tolerance",
                 "global_frame_id", "odom_frame_id", "base_frame_id", "tf_broadcast"):
        assert name in ros_localizer.known_parameters(), name


def test_a_misspelt_navigator_parameter_names_the_nearest():
    got = parameter_warnings("navigator", {"max_vel": 0.4, "robot_radius": 0.2},
                             ros_navigator.known_parameters())
    assert got == ["navigator: unknown parameter ~max_vel (ignored); the nearest known one is "
                   "~max_vel_x"], got


def test_the_readme_table_lists_every_unimplemented_amcl_parameter():
    text = open(os.path.join(ROOT, "docs", "navigation.md"), encoding="utf-8").read()
    start = text.index("| amcl parameter | status |")
    rows = {}
    for row in text[start:].splitlines()[2:]:
        if not row.startswith("|"):
            break
        cells = [c.strip() for c in row.strip("|").split("|")]
        for name in re.findall(r"`~(\w+)`", cells[0]):
            rows[name] = cells[1]
    assert set(rows) == set(AMCL_UNIMPLEMENTED), set(rows) ^ set(AMCL_UNIMPLEMENTED)
