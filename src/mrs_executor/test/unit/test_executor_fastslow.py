"""The executor under fast/slow semantics: the sensed region (mrs_executor.location) and the
runtime stepping on every input change while the robot drives, actions before motion."""

import math
import os

import pytest

from mrs_executor.automaton import parse_automaton
from mrs_executor.location import RegionSensor, SensorConfig, depth_in
from mrs_executor.runtime import Execute, Navigate, Phase, Runtime, Stop
from mrs_synthesis.maps.regions import Region

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))

# --- the sensed region ----------------------------------------------------------------------

ROOMS = [Region("West", [(0, 0), (4, 0), (4, 2), (0, 2)]),
         Region("East", [(4, 0), (8, 0), (8, 2), (4, 2)])]


def test_depth_is_the_distance_to_the_border_negative_outside():
    square = ROOMS[0].polygon
    assert depth_in(square, 1.0, 1.0) == pytest.approx(1.0)
    assert depth_in(square, 3.9, 1.0) == pytest.approx(0.1)
    assert depth_in(square, 4.5, 1.0) == pytest.approx(-0.5)


def test_inside_needs_the_margin_plus_the_uncertainty_with_hysteresis():
    s = RegionSensor(ROOMS, SensorConfig(enter_margin=0.2, exit_margin=0.1, sigmas=2.0))
    assert s.update(2.0, 1.0, 0.05) == ("West", True)
    assert s.update(3.75, 1.0, 0.05) == ("West", True)     # 0.25 deep > 0.1 + 0.1
    assert s.update(3.85, 1.0, 0.05) == ("West", False)    # 0.15 deep < 0.2: leaving
    assert s.update(3.75, 1.0, 0.05) == ("West", False)    # back, but not 0.3 deep
    assert s.update(4.2, 1.0, 0.05) == ("West", False)     # in East, not deep enough
    assert s.update(4.35, 1.0, 0.05) == ("East", True)     # 0.35 > 0.2 + 0.1
    assert s.update(4.35, 1.0, 0.2) == ("East", False)     # the localization got worse
    assert s.update(math.nan, 1.0, 0.05) == ("East", False)   # a non-finite pose changes nothing


def test_a_robot_placed_near_a_border_starts_inside():
    s = RegionSensor(ROOMS, SensorConfig(enter_margin=0.2, exit_margin=0.05, sigmas=0.0))
    assert s.update(3.9, 1.0, 0.0) == ("West", True)       # 0.1 deep: only the exit depth
    t = RegionSensor(ROOMS, SensorConfig(enter_margin=0.2, exit_margin=0.05, sigmas=0.0))
    assert t.update(4.0, 1.0, 0.0) == (None, False)        # on the border: nowhere yet


def test_margins_are_checked():
    with pytest.raises(ValueError, match="exit_margin .* must not exceed enter_margin"):
        SensorConfig(enter_margin=0.1, exit_margin=0.2)
    with pytest.raises(ValueError, match="sigmas must be a number >= 0"):
        SensorConfig(sigmas=-1.0)


# --- the runtime ----------------------------------------------------------------------------

GUARD = f"""map "{ROOT}/maps/home.yaml";
main G {{
  env {{ Intruder; }}
  sys {{ Alarm; Report; }}
  asm {{ !Intruder; GF !Intruder; }}
  gar {{
    Yard; !Alarm; !Report;
    G(X Alarm <-> X Intruder);
    G(Report -> Yard);
    GF Yard; GF Gate;
  }}
}}
"""


@pytest.fixture(scope="module")
def automaton(tmp_path_factory):
    pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    from mrs_synthesis.solver import solve
    from mrs_synthesis.spec import load_mrs
    from mrs_synthesis.strategy import explicit_strategy
    path = tmp_path_factory.mktemp("guard") / "guard.mrs"
    path.write_text(GUARD)
    spec = load_mrs(str(path), semantics="fastslow")
    return parse_automaton(explicit_strategy(solve(spec.games[0], init="robotics")), "guard")


def acted(rt, cmds, now):
    """Answer the Execute of `cmds` (as the node does); return every command in order."""
    out = list(cmds)
    for cmd in cmds:
        if isinstance(cmd, Execute):
            out += acted(rt, rt.actions_done(True, "", now), now)
    return out


def at(rt, now, region, inside=True, **inputs):
    for name, value in inputs.items():
        rt.observe(name, value, now)
    rt.observe_location(region, inside, now)
    return acted(rt, rt.step(now, "input"), now)


def test_the_sensed_region_is_an_input(automaton):
    assert automaton.semantics == "fastslow" and automaton.sensed
    rt = Runtime(automaton, policy="wait")
    rt.observe("Intruder", False, 0.0)
    assert rt.step(0.0, "input") == [] and rt.status().waiting_for == ("region",)
    cmds = at(rt, 0.1, "Yard")
    assert cmds[0] == Execute(rt.current.id, {"Alarm": False, "Report": False},
                              {"Alarm": False, "Report": False})
    assert (rt.current.region, rt.current.inside) == ("Yard", True)
    assert rt.props().region == "Yard"


def drive_to_gate(automaton):
    """A runtime whose strategy has sent the robot from the yard towards the gate."""
    rt = Runtime(automaton)
    at(rt, 0.0, "Yard", Intruder=False)
    for k in range(1, 20):
        cmds = acted(rt, rt.tick(k * 0.5), k * 0.5)
        if any(isinstance(c, Navigate) for c in cmds):
            assert cmds[-1] == Navigate("Gate"), cmds
            return rt, k * 0.5
    raise AssertionError("the strategy never left the yard")


def test_a_sensor_change_while_driving_is_answered_at_once(automaton):
    rt, t = drive_to_gate(automaton)
    assert rt.status().phase == Phase.NAVIGATING and rt.props().goto == "Gate"
    cmds = at(rt, t + 1.0, "Yard", inside=False, Intruder=True)   # on its way, at the border
    assert cmds and isinstance(cmds[0], Execute) and cmds[0].actions["Alarm"] is True, cmds
    assert not any(isinstance(c, (Navigate, Stop)) for c in cmds), cmds   # the goal goes on
    assert rt.props().actions["Alarm"] and rt.status().phase == Phase.NAVIGATING
    cmds = at(rt, t + 2.0, "Gate", Intruder=False)                # arrived, the intruder gone
    assert rt.props().region == "Gate" and not rt.props().actions["Alarm"]


def test_an_action_tied_to_a_region_is_off_before_the_robot_moves(automaton):
    """Report is allowed only while in the yard and not leaving: every state that
    commands another region has it off, so it is off before Navigate is sent."""
    for s in automaton.states.values():
        if s.goto != s.region:
            assert not automaton.action_values(s)["Report"], s


def test_a_goal_reached_before_the_sensor_agrees_is_not_resent_before_a_tick(automaton):
    rt, t = drive_to_gate(automaton)
    cmds = acted(rt, rt.navigation_done(True, "inside Gate", t + 5.0), t + 5.0)
    assert not any(isinstance(c, Navigate) for c in cmds), cmds    # sensed still Yard
    assert rt.status().phase == Phase.IDLE
    cmds = acted(rt, rt.tick(t + 5.5), t + 5.5)
    assert cmds[-1] == Navigate("Gate"), cmds


def test_a_failed_navigation_is_retried_then_halts(automaton):
    rt, t = drive_to_gate(automaton)
    assert rt.navigation_done(False, "BLOCKED: stuck", t + 1) == [Navigate("Gate")]
    cmds = rt.navigation_done(False, "BLOCKED: stuck", t + 2)
    assert len(cmds) == 1 and isinstance(cmds[0], Stop), cmds
    st = rt.status()
    assert st.phase == Phase.HALTED and "navigation to Gate" in st.error, st


def test_a_move_to_a_region_not_commanded_breaks_the_motion_assumption(automaton):
    rt, t = drive_to_gate(automaton)
    cmds = at(rt, t + 1.0, "Dustbin")        # sensed somewhere it was not sent (and not adjacent)
    assert isinstance(cmds[-1], Stop), cmds
    st = rt.status()
    assert st.phase == Phase.HALTED and "leaves Yard only for the region it is commanded to" \
        in st.assumption, st


def test_the_sensors_point_test_is_the_maps_even_odd_rule():
    """location.point_in_polygon (one point, no numpy) answers as maps.regions'
    points_in_polygon on every region of the home map, at random points and on vertices."""
    import numpy as np

    from mrs_executor.location import point_in_polygon
    from mrs_synthesis.maps.regions import load_regions, points_in_polygon
    regions = load_regions(os.path.join(ROOT, "maps", "home.regions.yaml"))
    rng = np.random.default_rng(3)
    for r in regions.regions:
        poly = list(r.polygon)
        pts = np.vstack([rng.uniform(-1, 17, (300, 2)), np.array(poly, dtype=float)])
        want = points_in_polygon(pts, poly)
        got = [point_in_polygon(poly, float(x), float(y)) for x, y in pts]
        assert got == list(want), r.name


def test_the_sensor_measures_only_the_regions_that_contain_the_point():
    """`RegionSensor.containing` (what `update` reads) is every region of positive depth,
    at that depth, and no region of negative depth, on the home and office maps."""
    import numpy as np

    from mrs_synthesis.maps.regions import load_regions
    for name in ("home.regions.yaml", "office.regions.yaml"):
        regions = load_regions(os.path.join(ROOT, "maps", name)).regions
        sensor = RegionSensor(regions)
        rng = np.random.default_rng(5)
        for x, y in rng.uniform(-1, 21, (2000, 2)):
            full = {r.name: depth_in(list(r.polygon), x, y) for r in regions}
            got = sensor.containing(x, y)
            assert {n for n, d in full.items() if d > 0} <= set(got), (x, y)
            assert all(got[n] == full[n] and full[n] >= 0 for n in got), (x, y)
