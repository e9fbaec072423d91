"""Reading automaton files: a valid file, its index, and every kind of malformed file."""

import copy
import json
from pathlib import Path

import pytest

from mrs_executor.automaton import load_automaton, parse_automaton
from mrs_synthesis.errors import FileError

DATA = Path(__file__).resolve().parent.parent / "data"
YARD = DATA / "yard.automaton.json"   # written by hand; the robot of yard.mrs


def yard_doc():
    return json.loads(YARD.read_text())


def make_doc(inputs, outputs, states, regions=(), initial=(0,), robot="R1"):
    """An automaton document; states are (id, inputs, outputs, region, goal, successors)
    with inputs/outputs as strings of 0/1 in the order of `inputs`/`outputs`."""
    return {
        "format": "mrs-automaton/1", "robot": robot,
        "spec": {"path": "test.mrs", "sha256": "0" * 64},
        "inputs": list(inputs), "outputs": list(outputs), "auxiliary": [],
        "regions": list(regions), "initial": list(initial),
        "states": [{"id": sid, "inputs": {n: b == "1" for n, b in zip(inputs, ins)},
                    "outputs": {n: b == "1" for n, b in zip(outputs, outs)},
                    "region": region, "goal": goal, "successors": list(succ)}
                   for sid, ins, outs, region, goal, succ in states],
        "assumptions": [],
    }


def test_valid_file_loads_with_its_labels():
    a = load_automaton(YARD, robot="R1")
    assert (a.robot, a.inputs, a.outputs, a.regions) == ("R1", ("Waste", "Thief"), ("Pick",),
                                                        ("Yard", "Gate")), a
    assert a.initial == (0,), a.initial
    assert sorted(a.states) == [0, 1, 2, 3], sorted(a.states)
    s1 = a.states[1]
    assert (s1.inputs, s1.outputs, s1.region, s1.goal) == ((True, False), (True,), "Yard", 1)
    assert a.action_values(s1) == {"Pick": True}, a.action_values(s1)
    assert [x.kind for x in a.assumptions] == ["initial", "safety", "safety"]
    assert a.assumptions[1].location == "yard.mrs:6:9", a.assumptions[1]


def test_index_gives_the_successor_with_the_observed_inputs():
    a = parse_automaton(yard_doc(), "y.json")
    got = {}
    for sid, state in sorted(a.states.items()):
        for waste in (False, True):
            for thief in (False, True):
                values = {"Waste": waste, "Thief": thief}
                hit = a.successor(state, a.input_key(values))
                scan = a.scan_successor(state, (waste, thief))
                assert hit is scan, (sid, values, hit, scan)
                got[sid, waste, thief] = hit.id if hit else None
    assert got == {
        (0, False, False): 0, (0, True, False): 1, (0, False, True): 3, (0, True, True): None,
        (1, False, False): 2, (1, True, False): 1, (1, False, True): None, (1, True, True): None,
        (2, False, False): 2, (2, True, False): 1, (2, False, True): 3, (2, True, True): None,
        (3, False, False): 2, (3, True, False): 1, (3, False, True): 3, (3, True, True): None,
    }, got


def test_initial_states_match_inputs_and_region():
    a = parse_automaton(yard_doc(), "y.json")
    key = a.input_key({"Waste": False, "Thief": False})
    assert [s.id for s in a.initial_states(key)] == [0]
    assert [s.id for s in a.initial_states(key, "Gate")] == [0]
    assert a.initial_states(key, "Yard") == []
    assert [s.id for s in a.states_with_inputs(key)] == [0, 2]
    assert a.valuation(a.input_key({"Waste": True, "Thief": False})) == {"Waste": True,
                                                                        "Thief": False}


def _edit(change):
    doc = copy.deepcopy(yard_doc())
    doc["format"], doc["semantics"] = "mrs-automaton/2", "sync"
    change(doc)
    return doc


def _set(path, value):
    def change(doc):
        target = doc
        for k in path[:-1]:
            target = target[k]
        target[path[-1]] = value
    return change


def _delete(path):
    def change(doc):
        target = doc
        for k in path[:-1]:
            target = target[k]
        del target[path[-1]]
    return change


def _deep(leaf, depth):
    expr = leaf
    for _ in range(depth - 1):
        expr = ["!", expr]
    return expr


ERRORS = [
    (_set(["format"], "mrs-automaton/3"), "unknown format 'mrs-automaton/3'"),
    (_set(["semantics"], "fast"), "'semantics' must be one of sync, fastslow, got 'fast'"),
    (_delete(["format"]), "no 'format' key"),
    (_delete(["assumptions"]), "missing top-level key(s): assumptions"),
    (_set(["robot"], "R 1"), "'robot' must be a robot name"),
    (_set(["inputs"], ["Waste", "Waste"]), "'inputs' lists Waste more than once"),
    (_set(["states", 2, "id"], 1), "duplicate state id 1"),
    (_set(["states", 0, "id"], "0"), "states[0]: 'id' must be an integer"),
    (_delete(["states", 1, "goal"]), "states[1]: missing goal"),
    (_set(["states", 1, "colour"], "red"), "states[1]: unknown key(s) colour"),
    (_delete(["states", 1, "inputs", "Thief"]), "state 1: 'inputs': no value for Thief"),
    (_set(["states", 1, "outputs", "Drop"], True), "state 1: 'outputs': unknown name(s) Drop"),
    (_set(["states", 1, "outputs", "Pick"], 1), "state 1: 'outputs': Pick must be true or false"),
    (_set(["states", 1, "region"], "Attic"), "state 1: region 'Attic' is not one of Yard, Gate"),
    (_set(["states", 1, "goal"], -1), "state 1: 'goal' must be an integer >= 0"),
    (_set(["states", 1, "successors"], [1, 7]), "state 1: successor 7 is not a state"),
    (_set(["states", 0, "successors"], [0, 2]), "state 0: successors 0 and 2 have equal inputs"),
    (_set(["initial"], []), "'initial' is empty"),
    (_set(["initial"], [9]), "initial state(s) 9 not among the states"),
    (_set(["states"], []), "'states' must be a non-empty list"),
    (_set(["inputs"], ["Waste", "R1.Pick"]), "input R1.Pick is R1's own proposition"),
    (_set(["inputs"], ["Waste", "Yard"]), "input Yard is one of R1's regions"),
    (_set(["inputs"], ["Waste", "R2.a.b"]), "input 'R2.a.b' is neither a sensor name"),
    (_set(["outputs"], ["Pick", "Waste"]), "Waste listed as both input and output"),
    (_set(["auxiliary"], ["m@1"]), "auxiliary m@1 not among the outputs"),
    (_set(["assumptions", 1, "kind"], "justice"),
     "assumptions[1]: kind 'justice'; valid: initial, safety"),
    (_set(["assumptions", 1, "expr"], ["&&", "Waste", "Smoke"]),
     "assumptions[1] (yard.mrs:6:9): expr: unknown proposition 'Smoke'"),
    (_set(["assumptions", 1, "expr"], ["->", "Waste"]), "'->' takes 2 operand(s), got 1"),
    (_set(["assumptions", 1, "expr"], ["U", "Waste", "Thief"]), "unknown operator 'U'"),
    (_set(["assumptions", 0, "expr"], ["X", "Thief"]),
     "expr nests X 1 deep; initial assumptions allow 0"),
    (_delete(["assumptions", 2, "location"]), "assumptions[2]: missing location"),
    # hostile values (issue 14): unhashable where names are expected, deep expressions
    (_set(["states", 1, "region"], ["Yard"]), "state 1: region ['Yard'] is neither a region name nor null"),
    (_set(["states", 1, "region"], {"Yard": 1}), "state 1: region {'Yard': 1} is neither"),
    (_set(["inputs"], ["Waste", ["Thief"]]), "'inputs' must be a list of names, got ['Waste', ['Thief']]"),
    (_set(["assumptions", 1, "kind"], ["safety"]), "assumptions[1]: kind ['safety']; valid"),
    (_set(["assumptions", 1, "expr"], _deep("Waste", 250)),
     "assumptions[1] (yard.mrs:6:9): expr: nested more than 200 levels deep"),
    (_set(["states", 1, "id"], 10 ** 17), "state 0: successor 1 is not a state"),
]


@pytest.mark.parametrize("change,fragment", ERRORS, ids=[e[1][:40] for e in ERRORS])
def test_malformed_file_is_one_line_naming_it(change, fragment):
    with pytest.raises(FileError) as info:
        parse_automaton(_edit(change), "bad.automaton.json")
    text = str(info.value)
    assert text.startswith("bad.automaton.json: error: "), text
    assert fragment in text, text
    assert "\n" not in text, text


def test_robot_team_and_sensors_are_checked():
    doc = make_doc(["Waste", "R2.Mail"], ["Pick"], [(0, "00", "0", None, 0, [0])])
    parse_automaton(copy.deepcopy(doc), "a.json", robot="R1", robots={"R1", "R2"},
                    sensors={"Waste"})
    cases = [
        ({"robot": "R2"}, "the automaton is for robot R1, not R2"),
        ({"robots": {"R1", "R3"}}, "input R2.Mail: R1 cannot observe robot R2, not in the team"),
        ({"sensors": {"Smoke"}}, "input Waste: R1 has no sensor Waste (sensors: Smoke)"),
    ]
    for kwargs, fragment in cases:
        with pytest.raises(FileError) as info:
            parse_automaton(copy.deepcopy(doc), "a.json", **kwargs)
        assert fragment in str(info.value), (kwargs, str(info.value))


def test_unreadable_files(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "mrs-automaton/1",\n "robot": }')
    cases = [(tmp_path / "none.json", "no such file"), (bad, "not JSON: Expecting value at line 2")]
    for path, fragment in cases:
        with pytest.raises(FileError) as info:
            load_automaton(path)
        assert str(info.value).startswith(f"{path}: error: "), str(info.value)
        assert fragment in str(info.value), str(info.value)


def test_a_robot_without_regions_has_null_regions():
    doc = make_doc(["R2.act2"], ["act1"], [(0, "0", "0", "Gate", 0, [0])])
    with pytest.raises(FileError) as info:
        parse_automaton(doc, "a.json")
    assert "state 0: region 'Gate' but the robot has no regions" in str(info.value)


def test_yard_assumptions_are_those_of_its_spec():
    """The hand-written yard automaton names its spec's conjuncts with their positions."""
    from mrs_synthesis.spec import load_mrs

    game = load_mrs(DATA / "yard.mrs").games[0]
    want = [("initial", c.text, f"yard.mrs:{c.span.line}:{c.span.col}") for c in game.env_init]
    want += [("safety", c.text, f"yard.mrs:{c.span.line}:{c.span.col}") for c in game.env_safety]
    got = [(a.kind, a.text, a.location) for a in load_automaton(YARD).assumptions]
    assert got == want, got


@pytest.mark.parametrize("text, fragment", [
    ('{"format": "mrs-automaton/1", "robot": "R1", "initial": [' + "9" * 5000 + "]}",
     "a number of 5000 digits; at most 18 are read"),
    ("[" * 100000 + "]" * 100000, "nested too deeply"),
    ('{"format": NaN}', "NaN is not a JSON number"),
    ("\xff{}", "not UTF-8 text (byte 0xff)"),
])
def test_hostile_json_is_one_line_naming_the_file(tmp_path, text, fragment):
    path = tmp_path / "a.automaton.json"
    path.write_bytes(text.encode("latin-1"))
    with pytest.raises(FileError) as info:
        load_automaton(path)
    assert str(info.value).startswith(f"{path}") and fragment in str(info.value), str(info.value)
    assert "\n" not in str(info.value)


def test_a_deep_but_allowed_expr_loads_and_evaluates():
    from mrs_executor.assumption import evaluate
    doc = yard_doc()
    doc["assumptions"][1]["expr"] = _deep("Waste", 200)       # 199 negations, 200 levels
    a = parse_automaton(doc, "y.json")
    assert evaluate(a.assumptions[1].expr, {"Waste": True}, {}) is False
