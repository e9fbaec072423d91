"""Algorithms 1 and 2 as a state machine: runs, navigation, the policies, waiting."""

import json
from pathlib import Path

import pytest

from mrs_executor.automaton import load_automaton, parse_automaton
from mrs_executor.runtime import Execute, Navigate, Phase, Runtime, Stop

YARD = Path(__file__).resolve().parent.parent / "data" / "yard.automaton.json"


def runtime(**kwargs):
    kwargs.setdefault("region", "Gate")
    return Runtime(load_automaton(YARD), **kwargs)


def see(rt, now, **values):
    for name, value in values.items():
        rt.observe(name, value, now)
    return rt.step(now, "input " + ", ".join(f"{n}={v}" for n, v in values.items()))


def started(**kwargs):
    """A runtime in state 0 (Gate, no waste)."""
    rt = runtime(**kwargs)
    assert see(rt, 0.0, Waste=False, Thief=False) == [Execute(0, {"Pick": False}, {"Pick": False})]
    assert rt.actions_done(True, "", 0.0) == []
    return rt


def in_yard(**kwargs):
    """A runtime in state 1 (Yard, picking)."""
    rt = started(**kwargs)
    assert see(rt, 1.0, Waste=True) == [Navigate("Yard")]
    assert rt.navigation_done(True, "", 2.0) == [Execute(1, {"Pick": True}, {"Pick": True})]
    assert rt.actions_done(True, "", 2.0) == [Execute(1, {"Pick": True}, {})]
    assert rt.actions_done(True, "", 2.0) == []
    return rt


def test_missing_inputs_keep_the_robot_waiting():
    rt = runtime()
    assert rt.step(0.0, "steady rate") == []
    st = rt.status()
    assert (st.phase, st.state, st.waiting_for) == (Phase.WAITING, -1, ("Waste", "Thief")), st
    rt.observe("Waste", False, 0.0)
    assert rt.step(0.0, "input") == []
    assert rt.status().waiting_for == ("Thief",), rt.status()
    assert rt.props()[:3] == ({"Pick": False}, "Gate", -1)


def test_a_run_navigates_before_acting():
    rt = started()
    st = rt.status()
    assert (st.phase, st.state, st.goal, st.region) == (Phase.IDLE, 0, 0, "Gate"), st
    assert (st.from_state, st.to_state) == (-1, 0), st
    assert st.trigger.startswith("initial state"), st.trigger
    assert see(rt, 1.0, Waste=True) == [Navigate("Yard")]
    assert rt.status().phase == Phase.NAVIGATING
    assert rt.props()[:3] == ({"Pick": False}, "Gate", 0)     # still in state 0 while moving
    assert see(rt, 1.5, Waste=False) == []                 # Algorithm 2 is under way
    rt.observe("Waste", True, 1.6)
    assert rt.navigation_done(True, "", 2.0) == [Execute(1, {"Pick": True}, {"Pick": True})]
    assert rt.status().phase == Phase.ACTING
    assert rt.actions_done(True, "", 2.0) == [Execute(1, {"Pick": True}, {})]   # steps again
    assert rt.props()[:3] == ({"Pick": True}, "Yard", 1)
    st = rt.status()
    assert (st.from_state, st.to_state, st.trigger) == (0, 1, "input Waste=True"), st
    assert rt.actions_done(True, "", 2.0) == []
    assert see(rt, 3.0, Waste=False) == [Navigate("Gate")]
    assert rt.navigation_done(True, "", 4.0) == [Execute(2, {"Pick": False}, {"Pick": False})]
    assert rt.actions_done(True, "", 4.0) == [Execute(2, {"Pick": False}, {})]
    assert rt.actions_done(True, "", 4.0) == []
    assert rt.status().inputs == (("Waste", False), ("Thief", False)), rt.status()
    assert rt.props()[:3] == ({"Pick": False}, "Gate", 2)


def test_scan_and_index_give_the_same_run():
    runs = {}
    for lookup in ("indexed", "scan"):
        rt = runtime(lookup=lookup)
        trace = []
        for t, values in enumerate([(0, 0), (1, 0), (0, 0), (0, 1), (1, 0), (0, 0), (0, 1)]):
            rt.observe("Waste", bool(values[0]), t)
            rt.observe("Thief", bool(values[1]), t)
            cmds = rt.step(t, "t")
            while cmds:
                cmd = cmds[0]
                cmds = (rt.navigation_done(True, "", t) if isinstance(cmd, Navigate)
                        else rt.actions_done(True, "", t))
            trace.append(rt.props()[2])
        runs[lookup] = trace
    assert runs["indexed"] == [0, 1, 2, 3, 1, 2, 3], runs
    assert runs["scan"] == runs["indexed"], runs


def test_start_region_selects_the_initial_state_and_unknown_region_navigates():
    rt = runtime(region=None)
    assert see(rt, 0.0, Waste=False, Thief=False) == [Navigate("Gate")]
    assert rt.navigation_done(True, "", 1.0) == [Execute(0, {"Pick": False}, {"Pick": False})]
    rt = runtime(region="Yard")     # no initial state lies in the Yard
    assert see(rt, 0.0, Waste=False, Thief=False) == [Stop(rt.status().error)]
    st = rt.status()
    assert st.phase == Phase.HALTED, st
    assert "no initial state has inputs Waste=false, Thief=false and region Yard" in st.error, st
    with pytest.raises(ValueError, match="start region 'Attic' is not one of Yard, Gate"):
        runtime(region="Attic")


def test_halt_names_the_initial_assumption_broken_at_start():
    rt = runtime()
    cmds = see(rt, 0.0, Waste=False, Thief=True)
    st = rt.status()
    assert cmds == [Stop(st.error)], cmds
    assert (st.phase, st.assumption, st.assumption_location) == (
        Phase.HALTED, "!Thief", "yard.mrs:5:9"), st


def test_halt_policy_stops_for_good_naming_the_first_broken_assumption():
    rt = in_yard()
    cmds = see(rt, 5.0, Thief=True)              # Waste and Thief together, while picking
    st = rt.status()
    assert cmds == [Stop(st.error)], cmds
    assert st.phase == Phase.HALTED, st
    assert (st.assumption, st.assumption_location) == ("G(!(X Waste && X Thief))", "yard.mrs:6:9")
    assert st.error == ("invalid input: no successor of state 1 has inputs Waste=true, Thief=true;"
                        " they break the assumption G(!(X Waste && X Thief)) at yard.mrs:6:9 "
                        "(and 1 more: yard.mrs:7:9)"), st.error
    assert st.inputs == (("Waste", True), ("Thief", True)), st
    assert see(rt, 6.0, Thief=False) == []        # halted: valid inputs do not resume
    assert rt.status().phase == Phase.HALTED


def test_wait_policy_resumes_when_inputs_are_valid_again():
    rt = in_yard(policy="wait")
    cmds = see(rt, 5.0, Waste=False, Thief=True)
    st = rt.status()
    assert cmds == [Stop(st.error)] and st.phase == Phase.WAITING, (cmds, st)
    assert (st.assumption, st.assumption_location) == ("G(Pick -> X !Thief)", "yard.mrs:7:9"), st
    assert rt.tick(5.5) == []                     # still invalid: stays stopped, no new Stop
    assert rt.status().phase == Phase.WAITING
    assert see(rt, 6.0, Thief=False) == [Navigate("Gate")]
    assert rt.status().error == "", rt.status()
    assert rt.navigation_done(True, "", 7.0) == [Execute(2, {"Pick": False}, {"Pick": False})]
    rt.actions_done(True, "", 7.0)
    st = rt.status()
    assert (st.from_state, st.to_state) == (1, 2), st
    assert st.trigger == "inputs valid again (input Thief=False)", st.trigger


def test_resync_policy_moves_to_a_state_consistent_with_the_inputs():
    rt = in_yard(policy="resync")
    cmds = see(rt, 5.0, Waste=False, Thief=True)
    assert cmds == [Navigate("Gate")], cmds       # state 3 is the only one with these inputs
    st = rt.status()
    assert st.phase == Phase.NAVIGATING and st.assumption_location == "yard.mrs:7:9", st
    assert rt.navigation_done(True, "", 6.0) == [Execute(3, {"Pick": False}, {"Pick": False})]
    assert rt.actions_done(True, "", 6.0) == [Execute(3, {"Pick": False}, {})]
    assert rt.actions_done(True, "", 6.0) == []
    st = rt.status()
    assert (st.state, st.from_state, st.to_state) == (3, 1, 3), st
    assert st.trigger.startswith("resync to state 3"), st.trigger
    assert st.error == "", st                     # a successor of 3 matched: resolved


def test_resync_prefers_same_region_and_outputs_then_waits_when_nothing_matches():
    doc = json.loads(YARD.read_text())
    doc["states"].append({"id": 4, "inputs": {"Waste": False, "Thief": True},
                          "outputs": {"Pick": True}, "region": "Yard", "goal": 0,
                          "successors": [2]})
    a = parse_automaton(doc, "y.json")
    rt = Runtime(a, policy="resync", region="Gate")
    see(rt, 0.0, Waste=False, Thief=False)
    rt.actions_done(True, "", 0.0)
    see(rt, 1.0, Waste=True)
    rt.navigation_done(True, "", 1.0)
    rt.actions_done(True, "", 1.0)
    rt.actions_done(True, "", 1.0)
    assert see(rt, 2.0, Waste=False, Thief=True) == [Execute(4, {"Pick": True}, {})]
    doc["states"][3]["inputs"]["Thief"] = False   # no state has Thief=true any more
    doc["states"].pop()
    doc["states"][3]["successors"] = [2, 1]
    doc["states"][0]["successors"] = [0, 1]
    doc["states"][2]["successors"] = [2, 1]
    rt = Runtime(parse_automaton(doc, "y.json"), policy="resync", region="Gate")
    see(rt, 0.0, Waste=False, Thief=False)
    rt.actions_done(True, "", 0.0)
    cmds = see(rt, 1.0, Thief=True)
    assert cmds == [Stop(rt.status().error)] and rt.status().phase == Phase.WAITING, cmds
    assert "they break no environment assumption" in rt.status().error, rt.status().error
    assert see(rt, 2.0, Thief=False) == [Execute(0, {"Pick": False}, {})]


def test_stale_inputs_stop_and_resume_a_navigation():
    rt = started(stale_timeout=1.0)
    assert see(rt, 1.0, Waste=True, Thief=False) == [Navigate("Yard")]
    assert rt.tick(1.5) == []
    cmds = rt.tick(2.5)                           # no message for 1.5 s
    assert len(cmds) == 1 and isinstance(cmds[0], Stop), cmds
    st = rt.status()
    assert (st.phase, st.waiting_for) == (Phase.WAITING, ("Waste", "Thief")), st
    assert rt.navigation_done(False, "PREEMPTED", 2.6) == []    # our own cancel
    rt.observe("Waste", True, 3.0)
    assert rt.step(3.0, "input") == []
    assert rt.status().waiting_for == ("Thief",)
    rt.observe("Thief", False, 3.1)
    assert rt.step(3.1, "input") == [Navigate("Yard")]
    assert rt.navigation_done(True, "", 4.0) == [Execute(1, {"Pick": True}, {"Pick": True})]


def test_failed_navigation_is_retried_then_halts():
    rt = started(nav_retries=1)
    assert see(rt, 1.0, Waste=True) == [Navigate("Yard")]
    assert rt.navigation_done(False, "NO_PATH: wall", 2.0) == [Navigate("Yard")]
    cmds = rt.navigation_done(False, "NO_PATH: wall", 3.0)
    st = rt.status()
    assert cmds == [Stop(st.error)] and st.phase == Phase.HALTED, (cmds, st)
    assert st.error == "navigation to Yard for state 1 failed: NO_PATH: wall", st.error


def test_failed_actions_halt():
    rt = runtime()
    see(rt, 0.0, Waste=False, Thief=False)
    cmds = rt.actions_done(False, "Pick: gripper jammed", 0.0)
    st = rt.status()
    assert cmds == [Stop(st.error)] and st.phase == Phase.HALTED, (cmds, st)
    assert st.error == "actions of state 0 failed: Pick: gripper jammed"
    assert rt.props()[:3] == ({"Pick": False}, "Gate", -1)


def test_bad_policy_and_lookup_are_rejected():
    a = load_automaton(YARD)
    with pytest.raises(ValueError, match="unknown policy 'stop'; valid: halt, wait, resync"):
        Runtime(a, policy="stop")
    with pytest.raises(ValueError, match="unknown lookup 'hash'; valid: indexed, scan"):
        Runtime(a, lookup="hash")


def test_forgotten_input_is_missing_again():
    rt = started()
    rt.forget("Thief")
    cmds = rt.step(1.0, "bad message")
    assert len(cmds) == 1 and isinstance(cmds[0], Stop), cmds
    assert rt.status().waiting_for == ("Thief",), rt.status()


def test_inputs_that_change_while_acting_are_stepped_on_when_done():
    rt = runtime()
    assert see(rt, 0.0, Waste=False, Thief=False) == [Execute(0, {"Pick": False}, {"Pick": False})]
    assert see(rt, 0.1, Thief=True) == []         # acting (a slow service, say)
    assert rt.actions_done(True, "", 0.2) == [Execute(3, {"Pick": False}, {})]
    assert rt.actions_done(True, "", 0.2) == []
    st = rt.status()
    assert (st.from_state, st.to_state, st.trigger) == (0, 3, "inputs changed while acting"), st


def test_message_problems_name_what_is_wrong():
    from mrs_executor.runtime import message_problem
    assert message_problem(["Waste", "Thief"], [True, False], "R1", "R1") is None
    assert message_problem(["Waste"], [True], "", "R1") is None        # no robot named
    assert message_problem(["Waste", "Thief"], [True], "R1", "R1") == "2 names but 1 values"
    assert message_problem(["Waste", "Waste"], [True, False], "R1") == "'Waste' named twice"
    assert message_problem(["Waste"], [True], "R2", "R1") == "robot 'R2' on the topic of R1"
    assert message_problem(["Waste"], [True], "R" * 500, "R1").startswith("robot 'RRR")
