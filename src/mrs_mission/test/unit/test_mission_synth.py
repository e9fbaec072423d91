"""Synthesis for a mission: automata written, reused while a robot's game is unchanged,
solved again when it changes, and unrealizable robots refused with no automaton left.
Needs the solver (`mrs_synthesis.solver`)."""

import json
import os

import pytest

pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")

from mrs_mission.synth import STAMP, file_sha256, fingerprint, synthesize  # noqa: E402
from mrs_synthesis.spec import load_mrs  # noqa: E402

DATA = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "data", "mission"))
MAP = os.path.abspath(os.path.join(DATA, "..", "..", "..", "..", "..", "maps", "home.yaml"))


def tiny(tmp_path, edit=lambda s: s, name="tiny.mrs"):
    """A copy of tiny.mrs (map path made absolute) with `edit` applied."""
    text = open(os.path.join(DATA, "tiny.mrs")).read()
    text = text.replace('"../../../../../maps/home.yaml"', f'"{MAP}"')
    path = tmp_path / name
    path.write_text(edit(text))
    return str(path)


def test_synthesize_writes_automata_then_reuses_them(tmp_path):
    spec = tiny(tmp_path)
    out = str(tmp_path / "automata")
    first = synthesize(spec, out)
    assert [(r.robot, r.realizable, r.reused) for r in first.robots] == \
        [("R1", True, False), ("R2", True, False)]
    assert first.realizable
    assert first.automata() == {"R1": os.path.join(out, "R1.automaton.json"),
                                "R2": os.path.join(out, "R2.automaton.json")}
    with open(first.automata()["R1"]) as f:
        data = json.load(f)
    assert data["robot"] == "R1" and data["inputs"] == ["Waste", "R2.Ready"]
    assert first.robots[0].states == len(data["states"]) > 0
    second = synthesize(spec, out)
    assert [r.reused for r in second.robots] == [True, True]
    assert [r.states for r in second.robots] == [r.states for r in first.robots]
    assert second.lines()[0] == f"R1: REALIZABLE (reused, {first.robots[0].states} states)"
    assert [r.reused for r in synthesize(spec, out, force=True).robots] == [False, False]
    stamp = json.load(open(os.path.join(out, STAMP)))
    assert set(stamp["robots"]) == {"R1", "R2"} and stamp["init"] == "robotics"


def test_only_the_robot_whose_game_changed_is_solved_again(tmp_path):
    out = str(tmp_path / "automata")
    synthesize(tiny(tmp_path), out)
    changed = tiny(tmp_path, lambda s: s.replace("gar { !Ready; GF Ready; }",
                                                 "gar { !Ready; GF !Ready; }"))
    again = synthesize(changed, out)
    assert [(r.robot, r.reused) for r in again.robots] == [("R1", True), ("R2", False)]
    # other initial semantics: a different game
    assert [r.reused for r in synthesize(changed, out, init="default").robots] == [False, False]


def test_fingerprint_follows_positions_and_formulas(tmp_path):
    a = load_mrs(tiny(tmp_path, name="a.mrs")).games[0]
    moved = load_mrs(tiny(tmp_path, lambda s: "// a new first line\n" + s, "a.mrs")).games[0]
    same = load_mrs(tiny(tmp_path, name="a.mrs")).games[0]
    assert fingerprint(a, "robotics") == fingerprint(same, "robotics")
    assert fingerprint(a, "robotics") != fingerprint(moved, "robotics")
    assert fingerprint(a, "robotics") != fingerprint(a, "default")


def test_an_unrealizable_robot_is_reported_and_leaves_no_automaton(tmp_path):
    out = str(tmp_path / "automata")
    synthesize(tiny(tmp_path), out)
    assert os.path.exists(os.path.join(out, "R1.automaton.json"))
    broken = tiny(tmp_path, lambda s: s.replace("GF !Waste;", ""))
    result = synthesize(broken, out)
    r1, r2 = result.robots
    assert (r1.realizable, r1.automaton, r2.realizable, r2.reused) == (False, "", True, True)
    assert not result.realizable
    assert result.automata() == {"R2": os.path.join(out, "R2.automaton.json")}
    assert not os.path.exists(os.path.join(out, "R1.automaton.json"))
    assert "R1" in r1.diagnosis and r1.diagnosis.strip()
    assert result.lines()[0] == "R1: UNREALIZABLE"
    # fixed again: R1 is solved, not "reused" from the unrealizable entry
    fixed = synthesize(tiny(tmp_path), out)
    assert [(r.robot, r.realizable, r.reused) for r in fixed.robots] == \
        [("R1", True, False), ("R2", True, True)]


@pytest.mark.parametrize("damage, why", [
    (lambda text: text[: len(text) // 2], "is not the file that was written"),
    (lambda text: text.replace('"goal": 0', '"goal": 1', 1), "is not the file that was written"),
    (lambda text: "", "is not the file that was written"),
])
def test_a_damaged_cached_automaton_is_synthesized_again(tmp_path, damage, why):
    spec, out = tiny(tmp_path), str(tmp_path / "automata")
    first = synthesize(spec, out)
    path = first.automata()["R2"]
    good = open(path).read()
    with open(path, "w") as f:
        f.write(damage(good))
    lines = []
    again = synthesize(spec, out, log=lines.append)
    assert [(r.robot, r.reused) for r in again.robots] == [("R1", True), ("R2", False)]
    assert lines == [f"R2: the cached automaton {path} {why}; synthesizing again"]
    assert open(path).read() == good           # the same strategy, written again


def test_a_cached_automaton_that_matches_its_stamp_but_is_bad_is_synthesized_again(tmp_path):
    spec, out = tiny(tmp_path), str(tmp_path / "automata")
    path = synthesize(spec, out).automata()["R2"]
    with open(path, "w") as f:
        f.write('{"format": "mrs-automaton/1"}')
    stamp_path = os.path.join(out, STAMP)
    stamp = json.load(open(stamp_path))
    stamp["robots"]["R2"]["sha256"] = file_sha256(path)       # the stamp agrees with it
    json.dump(stamp, open(stamp_path, "w"))
    lines = []
    again = synthesize(spec, out, log=lines.append)
    assert [r.reused for r in again.robots] == [True, False]
    assert lines == [f"R2: the cached automaton is bad ({path}: error: missing top-level key(s): "
                     "robot, spec, inputs, outputs, auxiliary, regions, initial, states, "
                     "assumptions); synthesizing again"]


@pytest.mark.parametrize("stamp", ["", "[]", '{"robots": []}', '{"robots": {"R1": 3}}',
                                   "9" * 5000, "\xff", '{"robots": {"R1": {"fingerprint": [1]}}}'])
def test_an_unreadable_stamp_counts_as_no_cache(tmp_path, stamp):
    spec, out = tiny(tmp_path), str(tmp_path / "automata")
    synthesize(spec, out)
    with open(os.path.join(out, STAMP), "w", encoding="utf-8", errors="surrogateescape") as f:
        f.write(stamp)
    again = synthesize(spec, out)
    assert [r.reused for r in again.robots] == [False, False]
    assert synthesize(spec, out).robots[0].reused       # and the stamp is good again
