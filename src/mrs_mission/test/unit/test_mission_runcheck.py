"""Runtime check of recorded steps against a robot's game (mrs_mission.runcheck)."""

import os

import pytest
from mission_automata import parsed

from mrs_mission import runcheck
from mrs_mission.records import Pose, Props
from mrs_synthesis.spec import load_mrs

DATA = os.path.join(os.path.dirname(__file__), "..", "data", "mission")
REGIONS = ["Yard", "Gate", "Outside", "Postbox", "Dustbin"]
POINT = {"Yard": (4.0, 3.0), "Gate": (8.0, 5.0), "Outside": (12.0, 3.0)}


def state(i, region, waste, ready, pick, succ):
    return {"id": i, "inputs": {"Waste": waste, "R2.Ready": ready}, "outputs": {"Pick": pick},
            "region": region, "goal": 0, "successors": succ}


# A hand-made automaton for R1 of tiny.mrs; state 3 picks in the Gate, which the spec's
# G(Pick -> Yard) forbids; 4 is no successor of 0.
DOC = {"robot": "R1", "inputs": ["Waste", "R2.Ready"], "outputs": ["Pick"],
             "auxiliary": [], "regions": REGIONS, "initial": [0], "states": [
                 state(0, "Yard", False, False, False, [0, 1, 2]),
                 state(1, "Yard", True, False, True, [0, 1]),
                 state(2, "Gate", False, True, False, [0, 3]),
                 state(3, "Gate", True, False, True, [0]),
                 state(4, "Gate", False, False, False, [0])]}
AUTOMATON = parsed(DOC)


@pytest.fixture(scope="module")
def game():
    return load_mrs(os.path.join(DATA, "tiny.mrs")).games[0]


@pytest.fixture(scope="module")
def regions():
    from mrs_synthesis.maps.regions import load_regions
    return load_regions(os.path.join(DATA, "..", "..", "..", "..", "..", "maps",
                                     "home.regions.yaml"))


def props(*entries):
    """Props records (t, state) as an executor publishes them, with state -1 first."""
    by = {s["id"]: s for s in DOC["states"]}
    out = [Props(-0.5, "R1", {"Pick": False}, "", -1)]
    for t, q in entries:
        out.append(Props(t, "R1", dict(by[q]["outputs"]), by[q]["region"], q))
        out.append(Props(t + 0.2, "R1", dict(by[q]["outputs"]), by[q]["region"], q))   # re-published
    return out


def truth_at(*entries):
    return [Pose(t, "R1", *POINT[region]) for t, region in entries]


def verdicts(game, run):
    return {v.text: v for v in runcheck.check("R1", game, run)}


def test_steps_take_inputs_outputs_and_the_region_bits_of_each_new_state(game, regions):
    run = runcheck.steps(props((0.0, 0), (10.0, 1), (11.0, 0)), AUTOMATON, game, (), regions)
    assert [(s.t, s.state, s.region, s.follows) for s in run] == \
        [(0.0, 0, "Yard", True), (10.0, 1, "Yard", True), (11.0, 0, "Yard", True)]
    v = run[1].values
    assert (v["Waste"], v["R2.Ready"], v["Pick"], v["Yard"], v["Gate"]) == (True, False, True, True, False)
    assert (v["loc@0"], v["loc@1"], v["loc@2"]) == (False, False, False)   # Yard is value 0
    gate = runcheck.steps(props((0.0, 2)), AUTOMATON, game, (), regions)[0].values
    assert (gate["loc@0"], gate["loc@1"], gate["loc@2"], gate["Gate"]) == (True, False, False, True)


def test_a_run_of_the_spec_holds_everything(game, regions):
    run = runcheck.steps(props((0.0, 0), (10.0, 1), (11.0, 0), (20.0, 2), (30.0, 0)),
                         AUTOMATON, game, truth_at((0, "Yard"), (20.0, "Gate"), (30.0, "Yard")),
                         regions)
    got = verdicts(game, run)
    assert {t: v.verdict for t, v in got.items()} == {
        "Yard": "held", "!Pick": "held", "G(Pick -> Yard)": "held",
        "G(X Waste -> X Pick)": "held", "GF Gate": "held", "!Waste": "held", "GF !Waste": "held",
        "G(!Yard -> X !Waste)": "held",
        "R1 is in one of its 5 regions": "held",
        "R1 moves from Yard only to Gate or stays": "held",
        "R1 moves from Gate only to Yard, Outside or stays": "held",
        "R1 moves from Outside only to Gate, Postbox, Dustbin or stays": "held",
        "R1 moves from Postbox only to Outside or stays": "held",
        "R1 moves from Dustbin only to Outside or stays": "held"}
    assert got["GF Gate"].justice_held == 1
    assert got["G(Pick -> Yard)"].checked == 5
    assert got["G(X Waste -> X Pick)"].checked == 4
    assert got["Yard"].checked == 1
    assert got["!Waste"].role == "assumption"
    assert [v.role for v in runcheck.check("R1", game, run)][-1] == "assumption"


def test_a_violated_guarantee_names_the_step_and_its_location(game, regions):
    run = runcheck.steps(props((0.0, 0), (20.0, 2), (25.0, 3)), AUTOMATON, game, (), regions)
    got = verdicts(game, run)
    v = got["G(Pick -> Yard)"]
    assert (v.verdict, v.violations) == ("violated", [(25.0, "Pick -> Yard")])
    assert v.location.endswith("tiny.mrs:11:5"), v.location
    assert got["G(X Waste -> X Pick)"].verdict == "held"
    assert runcheck.first_violation(got.values()) == (25.0, v)


def test_justice_that_never_held_is_reported(game, regions):
    run = runcheck.steps(props((0.0, 0), (10.0, 1), (11.0, 0)), AUTOMATON, game, (), regions)
    v = verdicts(game, run)["GF Gate"]
    assert (v.verdict, v.justice_held) == ("never held", 0)


def test_a_state_that_is_no_successor_is_a_gap_not_a_violation(game, regions):
    run = runcheck.steps(props((0.0, 0), (5.0, 4), (6.0, 0)), AUTOMATON, game, (), regions)
    assert [s.follows for s in run] == [True, False, True]
    assert runcheck.gaps(run) == 1
    assert verdicts(game, run)["G(X Waste -> X Pick)"].checked == 1


def test_ground_truth_decides_the_region(game, regions):
    """The state says Yard, but the robot was Outside: the topology is broken."""
    run = runcheck.steps(props((0.0, 0), (10.0, 1), (11.0, 0)), AUTOMATON, game,
                         truth_at((0.0, "Yard"), (10.9, "Outside")), regions)
    assert [(s.region, s.state_region) for s in run] == \
        [("Yard", "Yard"), ("Yard", "Yard"), ("Outside", "Yard")]
    got = verdicts(game, run)
    assert got["R1 moves from Yard only to Gate or stays"].violations == \
        [(11.0, "Yard -> X Yard || X Gate")]
    assert got["G(Pick -> Yard)"].verdict == "held"


def test_no_steps_checks_nothing(game):
    v = verdicts(game, [])
    assert v["G(Pick -> Yard)"].verdict == "not checked"
    assert v["GF Gate"].verdict == "not checked"
