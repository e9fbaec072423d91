"""The report of a recorded mission (analysis, summary, files) on a hand-made recording of
test/data/mission/tiny.mrs: waste appears next to R1 at 10 s, R1 picks it up; R2 says
Ready at 20 s and R1 goes to the gate."""

import json
import os

import pytest
from mission_automata import write_automaton

from mrs_mission import analysis, report
from mrs_mission.records import Event, NavGoal, Pose, Props, Recording, Status

DATA = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "data", "mission"))
REGIONS = ["Yard", "Gate", "Outside", "Postbox", "Dustbin"]


def r1_state(i, region, waste, ready, pick, succ):
    return {"id": i, "inputs": {"Waste": waste, "R2.Ready": ready}, "outputs": {"Pick": pick},
            "region": region, "goal": 0, "successors": succ}


R1 = {"robot": "R1", "inputs": ["Waste", "R2.Ready"], "outputs": ["Pick"], "auxiliary": [],
      "regions": REGIONS, "initial": [0],
      "states": [r1_state(0, "Yard", False, False, False, [0, 1, 2]),
                 r1_state(1, "Yard", True, False, True, [0, 1]),
                 r1_state(2, "Gate", False, True, False, [2])]}
R2 = {"robot": "R2", "inputs": [], "outputs": ["Ready"], "auxiliary": [], "regions": [],
      "initial": [0],
      "states": [{"id": 0, "inputs": {}, "outputs": {"Ready": False}, "region": None,
                  "goal": 0, "successors": [1]},
                 {"id": 1, "inputs": {}, "outputs": {"Ready": True}, "region": None,
                  "goal": 0, "successors": [0]}]}


def st(t, robot, frm, to, trigger, inputs):
    return Status(t, robot, 0, to, 0, "", frm, to, trigger, inputs)


@pytest.fixture
def rec(tmp_path):
    paths = {}
    for name, data in (("R1", R1), ("R2", R2)):
        paths[name] = write_automaton(tmp_path / f"{name}.automaton.json", data)
    r = Recording(info={"spec": os.path.join(DATA, "tiny.mrs"),
                        "scenario": os.path.join(DATA, "tiny.scenario.yaml"),
                        "automata": paths, "robots": ["R1", "R2"], "bag": "x.bag"})
    no = {"Waste": False, "R2.Ready": False}
    for rec_ in (Props(0.0, "R1", {"Waste": False}, "Yard"), Props(10.05, "R1", {"Waste": True}, "Yard"),
                 Props(10.6, "R1", {"Waste": False}, "Yard")):
        r.add("sensors", rec_)
    for s in (st(0.1, "R1", -1, 0, "initial state (start)", no),
              st(0.6, "R1", -1, 0, "initial state (start)", no),            # re-published
              st(10.3, "R1", 0, 1, "input Waste=true", {"Waste": True, "R2.Ready": False}),
              st(10.8, "R1", 1, 0, "input Waste=false", no),
              st(20.4, "R1", 0, 2, "input R2.Ready=true", {"Waste": False, "R2.Ready": True}),
              st(0.1, "R2", -1, 0, "initial state (start)", {}),
              st(20.0, "R2", 0, 1, "steady rate", {})):
        r.add("status", s)
    for p in (Props(0.0, "R1", {"Pick": False}, "", -1), Props(0.1, "R1", {"Pick": False}, "Yard", 0),
              Props(10.3, "R1", {"Pick": True}, "Yard", 1), Props(10.8, "R1", {"Pick": False}, "Yard", 0),
              Props(20.4, "R1", {"Pick": False}, "Gate", 2),
              Props(0.1, "R2", {"Ready": False}, "", 0), Props(20.0, "R2", {"Ready": True}, "", 1)):
        r.add("props", p)
    for e in (Event(1.0, "appeared", "ball", "ball", "", "Outside", 12.0, 3.0, "appeared"),
              Event(10.0, "appeared", "w1", "waste", "", "Yard", 4.6, 3.0, "appeared"),
              Event(10.55, "picked", "w1", "waste", "R1", "Yard", 4.0, 3.0,
                    "R1.Pick (effects[0]): R1 holds it")):
        r.add("events", e)
    for t, x, y in ((0.0, 4.0, 3.0), (10.0, 4.0, 3.0), (20.0, 4.0, 3.0), (20.4, 8.0, 5.0)):
        r.add("truth", Pose(t, "R1", x, y))
        r.add("localized", Pose(t, "R1", x + 0.1, y))
        r.add("truth", Pose(t, "R2", 12.0, 7.5))
    r.add("navigation", NavGoal(20.4, "R1", "Gate"))
    r.add("navigation", NavGoal(25.0, "R1", "", "BLOCKED", "in the way"))
    r.topics = {"/R1/props": 5, "/R1/status": 5}
    r.sort()
    return r


def test_transitions_edges_and_reactions(rec):
    trans = analysis.transitions(rec.status["R1"])
    assert [(x.t, x.to_state) for x in trans] == [(0.1, 0), (10.3, 1), (10.8, 0), (20.4, 2)]
    assert [(e.t, e.value) for e in analysis.edges(rec.sensors["R1"])] == \
        [(0.0, False), (10.05, True), (10.6, False)]
    world = report.load_world(rec.info)
    sensed = analysis.sensed_reactions(rec, world.scenario, {"R1": trans})
    assert list(sensed) == [1]                   # w1 appeared; the fall after picking is R1's
    (x,) = sensed[1]
    assert (x.robot, x.input, x.value, x.changed, x.reacted, x.state) == \
        ("R1", "Waste", True, 10.05, 10.3, 1)
    assert x.latency == pytest.approx(0.3)
    readers = analysis.readers_of(world.automata)
    assert readers == {"R2": {"Ready": ["R1"]}}
    (call,) = analysis.calls(rec, readers, {"R1": trans})
    assert (call.caller, call.prop, call.value, call.t) == ("R2", "Ready", True, 20.0)
    assert [(y.robot, y.reacted, y.state) for y in call.reactions] == [("R1", 20.4, 2)]
    assert call.reactions[0].latency == pytest.approx(0.4)


def test_region_track_distance_and_localization_error(rec):
    world = report.load_world(rec.info)
    track = analysis.region_track(rec.truth["R1"], world.scenario.regions)
    assert track == [(0.0, 20.0, "Yard"), (20.4, 20.4, "Gate")]
    assert analysis.distance(rec.truth["R1"]) == pytest.approx(20 ** 0.5)
    assert analysis.localization_errors(rec.truth["R1"], rec.localized["R1"]) == \
        pytest.approx([0.1] * 4)


def test_summary(rec):
    s = report.summarize(rec, report.load_world(rec.info))
    assert [(e["number"], e["object"], e["kind"]) for e in s["events"]] == \
        [(1, "ball", "appeared"), (2, "w1", "appeared"), (3, "w1", "picked")]
    (x,) = s["events"][1]["reactions"]
    assert (x["robot"], x["input"], x["reacted_s"], x["latency_s"], x["via"]) == \
        ("R1", "Waste", 10.3, 0.3, "")
    assert s["events"][0]["reactions"] == []
    assert [(o["id"], o["handled_s"], o["holder"]) for o in s["objects"]] == \
        [("w1", None, "R1"), ("ball", 1.0, "")]
    assert [(c["caller"], c["prop"], c["reactions"][0]["latency_s"]) for c in s["calls"]] == \
        [("R2", "Ready", 0.4)]
    r1 = s["robot_summaries"]["R1"]
    assert (r1["transitions"], r1["halted"], r1["final_state"], r1["regions_visited"],
            r1["navigation_goals"]) == (4, False, 2, ["Yard", "Gate"], 1)
    assert r1["distance_m"] == 4.47
    assert r1["localization_error_m"] == {"mean": 0.1, "max": 0.1}
    assert r1["navigation_failures"] == [{"t": 25.0, "outcome": "BLOCKED", "message": "in the way"}]
    checks = s["checks"]["R1"]
    assert (checks["steps"], checks["gaps"]) == (4, 0)
    verdicts = {c["text"]: (c["verdict"], c["role"]) for c in checks["formulas"]}
    assert verdicts["G(X Waste -> X Pick)"] == ("held", "guarantee")
    assert verdicts["GF Gate"] == ("held", "guarantee")
    assert verdicts["!Waste"] == ("held", "assumption")
    assert s["checks"]["R2"]["steps"] == 2
    # on the recorded steps every guarantee holds; on ground truth R1's pick came 0.25 s
    # after the waste, later than a same-step reaction (continuous.WINDOW): a violation
    where = s["continuous"]["robots"]["R1"][3]["location"]
    assert where.endswith("tiny.mrs:12:5"), where
    assert (s["ok"], s["halted"], s["violated_guarantees"]) == \
        (False, [], [f"R1: {where} (ground truth)"])
    ground = {f["text"]: f for f in s["continuous"]["robots"]["R1"]}
    late = ground["G(X Waste -> X Pick)"]
    assert (late["verdict"], late["shape"], late["violation_count"], late["intervals"]) == \
        ("violated", "step", 1, [{"start_s": 10.05, "duration_s": 0.25, "kind": "violation",
                                 "cause": "input Waste"}]), late
    assert {t: f["verdict"] for t, f in ground.items() if t != "G(X Waste -> X Pick)"} == \
        {"Yard": "held", "!Pick": "held", "G(Pick -> Yard)": "held", "GF Gate": "held",
         "!Waste": "held", "GF !Waste": "held", "G(!Yard -> X !Waste)": "held"}
    totals = s["continuous"]["totals"]
    assert (totals["guarantee_violations"], totals["guarantee_violation_s"]) == (1, 0.25)
    assert [(x["input"], x["latency_s"]) for x in s["continuous"]["reactions"]] == \
        [("Waste", 0.25), ("Waste", 0.2), ("R2.Ready", 0.4)]


def test_a_halt_and_a_violation_make_the_verdict(rec):
    rec.status["R1"].append(Status(30.0, "R1", 4, 2, 0, "Gate", 0, 2, "x", {}, (),
                                   "invalid input: no successor", "!Waste", "tiny.mrs:7:9"))
    rec.props["R1"].append(Props(31.0, "R1", {"Pick": True}, "Gate", 1))   # Pick in the Gate
    s = report.summarize(rec, report.load_world(rec.info))
    assert s["halted"] == ["R1"]
    assert s["robot_summaries"]["R1"]["assumption_location"] == "tiny.mrs:7:9"
    bad = [c for c in s["checks"]["R1"]["formulas"] if c["verdict"] == "violated"]
    assert [(c["text"], c["violations"][0]["t"]) for c in bad][0] == ("G(Pick -> Yard)", 31.0)
    assert s["checks"]["R1"]["gaps"] == 1          # 2 -> 1 is no transition
    assert not s["ok"]


def test_write_report_writes_pictures_json_and_markdown(rec, tmp_path):
    out = tmp_path / "report"
    files = report.write_report(rec, str(out))
    assert [os.path.basename(f) for f in files] == ["map.png", "timeline.png", "report.json",
                                                     "report.md"]
    for png in files[:2]:
        with open(png, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
        assert os.path.getsize(png) > 10000
    with open(files[2]) as f:
        data = json.load(f)
    assert data["events"][1]["reactions"][0]["latency_s"] == 0.3
    text = open(files[3]).read()
    assert "| 2 | 10.0 | w1 appeared | Yard | R1 after 0.30 s (Waste) |" in text
    assert "| 20.0 | R2 | Ready=true | R1 after 0.40 s (R2.Ready) |" in text
    assert "- verdict: **problems** (violated: R1: " in text
    assert "Guarantee violations: **1**, 0.25 s in all." in text
    assert "| 10.05 | R1 | Waste=true | 0.25 | no |" in text
    assert "4 recorded steps, 0 gaps" in text


def test_event_labels_never_overlap_each_other_or_a_marker():
    from mrs_mission.plots import _overlap, place_labels
    anchors = [(100.0, 100.0)] * 6 + [(104.0, 101.0), (300.0, 50.0)]
    labels = ["8", "26", "3", "14", "15", "1", "27", "2"]
    offsets = place_labels(anchors, labels, size=8)
    boxes = []
    for (x, y), text, (dx, dy) in zip(anchors, labels, offsets):
        w, h = 0.62 * 8 * len(text) + 2.0, 1.2 * 8
        boxes.append((x + dx - w / 2, y + dy - h / 2, x + dx + w / 2, y + dy + h / 2))
    markers = [(x - 5, y - 5, x + 5, y + 5) for x, y in anchors]
    for i, a in enumerate(boxes):
        assert not any(_overlap(a, m) for m in markers), (labels[i], a)
        assert not any(_overlap(a, b) for b in boxes[i + 1:]), (labels[i], a)
    assert offsets[-1] == pytest.approx((14 * 0.7071, 14 * 0.7071), abs=0.01)  # alone: the
    # first ring whose box clears its own marker, up and to the right


def test_events_are_numbered_without_gaps_as_the_table_shows_them():
    from mrs_mission.records import Event
    events = [Event(1.0, "appeared", "w", "waste"), Event(2.0, "moved", "w", "waste"),
              Event(3.0, "picked", "w", "waste", "R1")]
    assert report.event_numbers(events) == [1, None, 2]
