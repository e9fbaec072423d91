"""The continuous runtime check on a real recording: test/data/patrol_sync.bag, the guard of
specs/patrol.mrs run by today's synchronous executor (`run_mission --semantics sync`,
110 s of simulated time; only the guard's props, sensors, status, ground truth, navigation
and the events kept). The synchronous executor reads its sensor only when it arrives and
keeps a state's actions while it drives to the next state's region: the check must show
both, and find every interval an independent reading of the raw bag finds."""

import math
import os

import pytest

rosbag = pytest.importorskip("rosbag", reason="reading a bag needs python3-rosbag")

import sys  # noqa: E402

from mrs_mission import continuous  # noqa: E402
from mrs_mission.ros_report import read_bag  # noqa: E402
from mrs_synthesis.spec import load_mrs  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
BAG = os.path.join(HERE, "..", "data", "patrol_sync.bag")
SPEC = os.path.join(ROOT, "specs", "patrol.mrs")
REGIONS = os.path.join(ROOT, "maps", "office.regions.yaml")
sys.path.insert(0, os.path.join(HERE, ".."))
import independent  # noqa: E402  (test/independent.py)


@pytest.fixture(scope="module")
def checked():
    rec = read_bag(BAG)
    spec = load_mrs(SPEC)
    by_text = {c.text: c for c in continuous.check_recording(rec, spec, spec.regions)["Guard"]}
    return rec, spec, by_text


def test_the_late_alarm_of_the_synchronous_executor_is_found(checked):
    rec, spec, by_text = checked
    alarm = by_text["G(X Alarm <-> X Intruder)"]
    assert (alarm.shape, alarm.verdict) == ("step", "violated")
    # the intruders come into the middle corridor at 12 s and 70 s and leave at 32 s and
    # 90 s (specs/patrol.scenario.yaml); each change is answered only when the guard arrives
    starts = [round(i.start, 2) for i in alarm.violations]
    assert starts == [12.0, 32.0, 70.0, 90.0], starts
    assert all(i.cause == "input Intruder" for i in alarm.violations)
    assert all(i.duration > 1.0 for i in alarm.violations), alarm.violations
    assert alarm.violation_time > 30.0, alarm.violation_time


def test_the_report_that_outlives_the_reception_is_found_as_the_raw_bag_shows(checked):
    rec, spec, by_text = checked
    report = by_text["G(Report -> Reception)"]
    assert (report.shape, report.verdict) == ("invariant", "violated")
    raw = independent.outside(BAG, REGIONS, "Guard", "Report", "Reception")
    assert len(raw) == len(report.violations) >= 1, (raw, report.violations)
    for (a, b), i in zip(raw, report.violations):
        # the check sees every change; the raw reading samples ground truth at 10 Hz
        assert i.start - 0.11 <= a <= i.start + 0.11 and abs(b - i.end) <= 0.11, (a, b, i)
        assert "region Reception" in i.cause, i.cause
    assert 0.5 < report.violation_time < 3.0, report.violation_time


def test_what_held_holds_and_the_counts(checked):
    rec, spec, by_text = checked
    assert by_text["GF CorridorWest"].verdict == by_text["GF CorridorEast"].verdict == "held"
    response = by_text["G(Alarm -> F(Reception && Report))"]
    assert (response.shape, response.triggered, response.answered) == ("response", 2, 1)
    assert by_text["CorridorWest"].verdict == "held"


def test_the_reaction_table_shows_the_sensor_read_late_while_moving(checked):
    rec, spec, _ = checked
    table = continuous.reactions(rec, spec)
    rising = [x for x in table if x.input == "Intruder" and x.value]
    assert [round(x.t, 2) for x in rising] == [12.0, 70.0]
    late = [x for x in rising if x.moving]
    assert late and all(x.latency > 1.0 for x in late), rising


def test_reactions_within_the_window_are_not_violations():
    """An invariant false from an input change until the robot's answer 50 ms later is a
    reaction; the same gap after the robot's own move is a violation."""
    from mrs_mission.continuous import FormulaCheck, Point, check_formula
    from mrs_synthesis.spec import parse_formula
    body = parse_formula("Alarm <-> Intruder")
    points = [Point(0.0, {"Alarm": False, "Intruder": False}, (("input", "Intruder"),)),
              Point(1.0, {"Alarm": False, "Intruder": True}, (("input", "Intruder"),)),
              Point(1.05, {"Alarm": True, "Intruder": True}, (("output", "Alarm"),)),
              Point(2.0, {"Alarm": True, "Intruder": False}, (("input", "Intruder"),)),
              Point(2.5, {"Alarm": False, "Intruder": False}, (("output", "Alarm"),))]
    fc = check_formula(FormulaCheck("G", "x", "G(Alarm <-> Intruder)", "guarantee", "invariant"),
                       "invariant", body, points, 3.0)
    kinds = [(i.kind, i.start, round(i.duration, 2)) for i in fc.intervals]
    assert kinds == [("reaction", 1.0, 0.05), ("violation", 2.0, 0.5)], kinds
    assert fc.verdict == "violated" and math.isclose(fc.violation_time, 0.5)
