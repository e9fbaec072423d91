"""The runner's monitor (event lines, halts, the end) and the scenario progress tracker."""

import json
import os

import pytest
from mission_automata import write_automaton

from mrs_mission.monitor import MissionMonitor, StateInfo, automaton_table, line
from mrs_mission.progress import ObjectTracker
from mrs_mission.records import Event, NavGoal, Status
from mrs_sim_bridge.scenario import load_scenario
from mrs_synthesis.errors import FileError

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
DATA = os.path.join(os.path.dirname(__file__), "..", "data", "mission")


@pytest.fixture(scope="module")
def home():
    return load_scenario(os.path.join(ROOT, "specs", "home.scenario.yaml"))


def effect_event(t, kind, obj, typ, robot, key, region=""):
    return Event(t, kind, obj, typ, robot, region, 0.0, 0.0, f"{robot}.X ({key}): done")


def key_of(scenario, robot, action):
    return next(e.key for e in scenario.effects if (e.robot, e.action) == (robot, action))


def test_home_objects_are_handled_when_no_effect_can_act_on_them(home):
    tr = ObjectTracker(home)
    assert [o.id for o in tr.pending()] == ["waste1", "mail1", "thief1", "waste2", "mail2"]
    assert tr.on_event(Event(15.0, "appeared", "waste1", "waste")) is None
    assert tr.on_event(effect_event(15.1, "picked", "waste1", "waste", "R1",
                                    key_of(home, "R1", "Pick"))) is None
    assert tr.objects["waste1"].holder == "R1"
    assert tr.on_event(Event(30.0, "moved", "waste1", "waste", "R1", "Gate")) is None
    done = tr.on_event(effect_event(48.0, "dropped", "waste1", "waste", "R1",
                                    key_of(home, "R1", "Drop")))
    assert (done.id, done.handled, done.gone) == ("waste1", 48.0, 48.0)
    tr.on_event(Event(30.0, "appeared", "mail1", "mail"))
    tr.on_event(effect_event(40.0, "delivered", "mail1", "mail", "R2", key_of(home, "R2", "Deliver")))
    assert (tr.objects["mail1"].tag, tr.objects["mail1"].handled) == ("delivered", None)
    done = tr.on_event(effect_event(95.0, "fetched", "mail1", "mail", "R1",
                                    key_of(home, "R1", "Fetch")))
    assert (done.id, done.tag, done.holder, done.handled) == ("mail1", "fetched", "R1", 95.0)
    tr.on_event(Event(100.0, "appeared", "thief1", "thief"))
    tr.on_event(Event(116.0, "moved", "thief1", "thief", "", "Gate"))
    done = tr.on_event(Event(116.5, "caught", "thief1", "thief", "R3", "Gate"))   # no key: by kind
    assert (done.id, done.handled) == ("thief1", 116.5)
    assert [o.id for o in tr.pending()] == ["waste2", "mail2"]
    assert not tr.done()
    assert tr.on_event(Event(1.0, "appeared", "nothing", "waste")) is None
    assert [h[1] for h in tr.objects["mail1"].history] == ["appeared", "delivered", "fetched"]


def test_an_object_no_effect_selects_is_handled_when_it_appears():
    tiny = load_scenario(os.path.join(DATA, "tiny.scenario.yaml"))
    tr = ObjectTracker(tiny)
    done = tr.on_event(Event(1.0, "appeared", "ball", "ball"))
    assert (done.id, done.handled) == ("ball", 1.0)
    tr.on_event(Event(10.0, "appeared", "w1", "waste"))
    tr.on_event(Event(10.5, "picked", "w1", "waste", "R1", "", 0, 0, "R1.Pick (effects[0]): R1 holds it"))
    assert tr.objects["w1"].handled is None          # effects[1] removes waste R1 holds
    tr.on_event(Event(20.0, "disappeared", "w1", "waste"))
    assert tr.done()


def status(t, robot, to, frm=-1, trigger="", phase=0, **kw):
    return Status(t, robot, phase, to, 0, "", frm, to, trigger, **kw)


def test_monitor_prints_each_transition_once_with_the_state_actions():
    tables = {"R1": {3: StateInfo(("Pick", "Patrol"), "Yard"), 4: StateInfo((), "Gate")}}
    m = MissionMonitor(["R1"], tables)
    got = m.feed("status", status(15.0, "R1", 3, 0, "input Waste=true"))
    assert got == [line(15.0, "R1", "state 3     Yard         Pick, Patrol             "
                                    "input Waste=true")]
    assert m.feed("status", status(15.5, "R1", 3, 0, "input Waste=true")) == []
    got = m.feed("status", status(16.0, "R1", 4, 3, "steady rate"))
    assert got[0].split() == ["16.00", "R1", "state", "4", "Gate", "-", "steady", "rate"]
    assert m.time == 16.0
    assert m.feed("goal", NavGoal(16.1, "R1", "Gate")) == [line(16.1, "R1", "-> Gate (navigating)")]
    assert m.feed("result", NavGoal(20.0, "R1", "", "SUCCEEDED")) == []
    assert m.feed("result", NavGoal(21.0, "R1", "", "BLOCKED", "no way")) == \
        [line(21.0, "R1", "navigation failed: BLOCKED no way")]
    assert line(1.0, "R2", "x") == "     1.00  R2       x"


def test_monitor_reports_waiting_and_halts_once():
    m = MissionMonitor(["R2"])
    w = status(0.0, "R2", -1, phase=3, waiting_for=("Mailbox", "R1.Fetch"))
    assert m.feed("status", w) == [line(0.0, "R2", "waiting for Mailbox, R1.Fetch")]
    assert m.feed("status", w) == []
    h = status(5.0, "R2", 2, 1, "input Mailbox=true", phase=4,
               error="invalid input: no successor of state 1", assumption="G(a -> X b)",
               assumption_location="specs/x.mrs:4:5")
    got = m.feed("status", h)
    assert got[-1] == line(5.0, "R2", "HALTED: invalid input: no successor of state 1 "
                                      "(specs/x.mrs:4:5)")
    assert list(m.halted) == ["R2"]
    assert m.feed("status", h) == []
    assert m.phase("R2") == "HALTED" and m.phase("R9") == "-"


def test_monitor_ends_after_the_duration_or_when_everything_is_handled(home):
    m = MissionMonitor(["R1"], duration=30.0)
    m.feed("clock", 29.9)
    assert m.finished() == ""
    m.feed("clock", 30.0)
    assert m.finished() == "30 s of simulated time have passed"
    tiny = load_scenario(os.path.join(DATA, "tiny.scenario.yaml"))
    m = MissionMonitor(["R1"], tracker=ObjectTracker(tiny), until_done=True)
    got = m.feed("event", Event(1.0, "appeared", "ball", "ball", region="Outside"))
    assert got == [line(1.0, "sim", "ball (ball) appeared in Outside"),
                   line(1.0, "sim", "ball handled")]
    assert m.finished() == ""
    m.feed("event", Event(10.0, "appeared", "w1", "waste"))
    got = m.feed("event", Event(12.0, "disappeared", "w1", "waste"))
    assert got[-1] == line(12.0, "mission", "every scenario object is handled")
    assert m.finished() == "every scenario object is handled"
    assert MissionMonitor(["R1"], until_done=True).finished() == "every scenario object is handled"


def test_automaton_table_lists_actions_without_auxiliary_outputs(tmp_path):
    data = {"robot": "R1", "outputs": ["Pick", "Drop", "pending@1"], "auxiliary": ["pending@1"],
            "regions": ["Yard", "Gate"], "initial": [0],
            "states": [{"id": 0, "inputs": {}, "goal": 0, "successors": [1],
                        "outputs": {"Pick": True, "Drop": False, "pending@1": True},
                        "region": "Yard"},
                       {"id": 1, "inputs": {}, "goal": 0, "successors": [0],
                        "outputs": {"Pick": False, "Drop": True, "pending@1": False},
                        "region": "Gate"}]}
    path = write_automaton(tmp_path / "R1.automaton.json", data)
    assert automaton_table(path) == {0: StateInfo(("Pick",), "Yard"),
                                     1: StateInfo(("Drop",), "Gate")}


def test_automaton_table_reads_through_the_checked_reader(tmp_path):
    path = tmp_path / "R1.automaton.json"
    path.write_text(json.dumps({"robot": "R1", "states": []}))
    with pytest.raises(FileError, match=r"R1.automaton.json: error: no 'format' key"):
        automaton_table(str(path))


def test_feed_batch_prints_lines_in_time_order_once_even_when_records_come_late():
    tables = {"R1": {3: StateInfo(("Pick",), "Yard")}}
    m = MissionMonitor(["R1"], tables)
    appeared = Event(20.0, "appeared", "waste1", "waste", "", "Yard")
    # the event arrives first, the status stamped before it later, the event again
    assert m.feed_batch([("event", appeared), ("clock", 20.1)]) == []
    got = m.feed_batch([("status", status(19.95, "R1", 3, 0, "input Waste=true")),
                        ("event", appeared), ("clock", 21.0)])
    assert [g.split()[0] for g in got] == ["19.95", "20.00"], got
    assert "appeared" in got[1] and len(got) == 2, got
    late = Event(20.9, "picked", "waste1", "waste", "R1", "Yard")
    assert m.feed_batch([("event", late)]) == []          # within HOLD of the latest time
    assert [g.split()[0] for g in m.flush()] == ["20.90"]
    assert m.flush() == []


def test_a_recording_keeps_its_events_in_time_order_without_repeats():
    from mrs_mission.records import Recording
    rec = Recording()
    a = Event(5.0, "appeared", "w", "waste")
    b = Event(4.0, "appeared", "m", "mail")
    for e in (a, b, a, Event(5.0, "picked", "w", "waste", "R1")):
        rec.add("events", e)
    rec.sort()
    assert [(e.t, e.kind, e.object) for e in rec.events] == [
        (4.0, "appeared", "m"), (5.0, "appeared", "w"), (5.0, "picked", "w")], rec.events
