"""Reading compact automaton files (.npz): the same automaton as its JSON file, and every check."""

import json
from pathlib import Path

import numpy as np
import pytest

from mrs_executor.automaton import load_automaton
from mrs_executor.compact import CompactAutomaton
from mrs_synthesis.compact import write_compact
from mrs_synthesis.errors import FileError

DATA = Path(__file__).resolve().parent.parent / "data"
YARD = DATA / "yard.automaton.json"


@pytest.fixture
def yard_npz(tmp_path):
    path = tmp_path / "yard.automaton.npz"
    write_compact(json.loads(YARD.read_text()), path)
    return path


def test_compact_file_loads_as_its_json_file(yard_npz):
    a, b = load_automaton(YARD, robot="R1"), load_automaton(yard_npz, robot="R1")
    assert isinstance(b, CompactAutomaton) and len(b.states) == len(a.states) == 4
    assert (b.robot, b.inputs, b.outputs, b.regions, b.initial) == (a.robot, a.inputs, a.outputs, a.regions,
                                                                   a.initial)
    assert [x.text for x in b.assumptions] == [x.text for x in a.assumptions]
    for sid in a.states:
        sa, sb = a.states[sid], b.states[sid]
        assert (sa.inputs, sa.outputs, sa.region, sa.goal, sa.key) == (sb.inputs, sb.outputs, sb.region,
                                                                      sb.goal, sb.key), sid
        assert sorted(sa.successors) == list(sb.successors), sid
        for key in range(4):
            hit, want = b.successor(sb, key), a.successor(sa, key)
            assert (hit and hit.id) == (want and want.id), (sid, key)
            assert hit is b.scan_successor(sb, (bool(key & 1), bool(key & 2))), (sid, key)
    assert [s.id for s in b.states_with_inputs(0)] == [s.id for s in a.states_with_inputs(0)] == [0, 2]
    assert [s.id for s in b.initial_states(0, "Gate")] == [0]
    assert b.states[1] is b.states[1] and 4 not in b.states


def _rewrite(path, header=None, **members):
    with np.load(path) as npz:
        arrays = {name: npz[name] for name in npz.files}
    if header is not None:
        doc = json.loads(arrays["header"].tobytes())
        header(doc)
        arrays["header"] = np.frombuffer(json.dumps(doc).encode(), dtype=np.uint8)
    arrays.update({k.replace("__", "."): v for k, v in members.items()})
    np.savez(path, **arrays)


def _set_column(name, encoding):
    return lambda h: h["columns"].append({"field": name, "encoding": encoding})


@pytest.mark.parametrize("header, members, fragment", [
    (lambda h: h.__setitem__("format", "x/1"), {}, "unknown format 'x/1'"),
    (lambda h: h.__setitem__("container", "y/2"), {}, "unknown container 'y/2'"),
    (lambda h: h.pop("regions"), {}, "missing top-level key(s): regions"),
    (lambda h: h.__setitem__("robot", "R2"), {}, "the automaton is for robot R2, not R1"),
    (lambda h: h["inputs"].append("R1.Pick"), {}, "input R1.Pick is R1's own proposition"),
    (None, {"state__region": np.array([0, 5, 1, 1], dtype=np.int8)}, "not one of 'regions'"),
    (None, {"state__region": np.array([0, -1, 1, 1], dtype=np.int8)}, "state 1: region null is not one of"),
    (None, {"state__goal": np.array([0, -1, 0, 0], dtype=np.int8)},
     "state 1: 'goal' must be an integer >= 0"),
    (None, {"state__inputs": np.zeros((4, 2), dtype=np.uint8)}, "column 'inputs' must hold 2 bits per state"),
    (None, {"successors__delta": np.array([0, 1, 2, 1, 1, 1, 1, 1, 1, 1, 9], dtype=np.uint8)},
     "state 3: successor 11 is not a state"),
    (None, {"successors__delta": np.array([0, 1, 2], dtype=np.uint8)}, "add up to 11, but 3"),
    (None, {"initial": np.array([7])}, "initial state(s) 7 not among the states"),
    (None, {"initial": np.array([], dtype=np.int64)}, "'initial' is empty"),
    (_set_column("inside", "bool"), {"state__inside": np.zeros(4, dtype=np.uint8)},
     "states: unknown key(s) inside"),
    (lambda h: [c.__setitem__("names", ["a"]) for c in h["columns"] if c["field"] == "inputs"],
     {}, "column 'inputs' must give the values of the top-level 'inputs'"),
])
def test_malformed_compact_file_is_one_line_naming_it(yard_npz, header, members, fragment):
    _rewrite(yard_npz, header, **members)
    with pytest.raises(FileError) as info:
        load_automaton(yard_npz, robot="R1")
    text = str(info.value)
    assert text.startswith(f"{yard_npz}: error: ") and "\n" not in text and fragment in text, text


def test_successors_with_equal_inputs_are_refused(tmp_path):
    doc = json.loads(YARD.read_text())
    doc["states"][0]["successors"] = [0, 2]          # states 0 and 2 both have inputs 00
    path = tmp_path / "dup.automaton.npz"
    write_compact(doc, path)
    with pytest.raises(FileError, match="state 0: successors 0 and 2 have equal inputs"):
        load_automaton(path)


GUARD = """map "{root}/maps/home.yaml";
main G {{
  env {{ Intruder; }}
  sys {{ Alarm; }}
  asm {{ !Intruder; GF !Intruder; }}
  gar {{ Yard; !Alarm; G(X Alarm <-> X Intruder); GF Yard; GF Gate; }}
}}
"""


def test_fast_slow_automaton_reads_the_same_from_both_forms(tmp_path):
    """Under fast/slow semantics the sensed region, `inside` and `goto` are columns, and the
    sensed location is part of each state's input key, as in the JSON reader."""
    pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    from mrs_synthesis.automaton import write_automaton
    from mrs_synthesis.solver import solve
    from mrs_synthesis.spec import load_mrs
    from mrs_synthesis.strategy import SymbolicStrategy, automaton_columns, explicit_graph, minimize
    from mrs_synthesis.strategy.explicit import columns_dict
    root = Path(__file__).resolve().parents[4]
    spec_path = tmp_path / "guard.mrs"
    spec_path.write_text(GUARD.format(root=root))
    game = load_mrs(str(spec_path), semantics="fastslow").games[0]
    solution = solve(game, init="robotics")
    columns = automaton_columns(minimize(explicit_graph(SymbolicStrategy(solution))), game)
    write_automaton(columns_dict(columns), tmp_path / "G.automaton.json")
    write_automaton(columns, tmp_path / "G.automaton.npz")
    a = load_automaton(tmp_path / "G.automaton.json", robot="G")
    b = load_automaton(tmp_path / "G.automaton.npz", robot="G")
    assert a.semantics == b.semantics == "fastslow" and b.sensed
    assert len(a.states) == len(b.states) > 4
    assert {s.inside for s in a.states.values()} == {True, False}
    assert {s.goto for s in a.states.values()} == {"Yard", "Gate"}
    for sid in a.states:
        sa, sb = a.states[sid], b.states[sid]
        assert (sa.inputs, sa.outputs, sa.region, sa.inside, sa.goto, sa.goal, sa.key) == \
            (sb.inputs, sb.outputs, sb.region, sb.inside, sb.goto, sb.goal, sb.key), sid
        for t in sa.successors:
            assert b.successor(sb, a.states[t].key).id == t
