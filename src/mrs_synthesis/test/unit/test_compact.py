"""The compact automaton file (.npz): the same automaton as the JSON file, column by column."""

import json
import zipfile

import numpy as np
import pytest
from solver_helpers import DATA

from mrs_synthesis.automaton import automaton_path, read_automaton, write_automaton
from mrs_synthesis.compact import AutomatonColumns, Column, columns_from_dict, read_compact, write_compact
from mrs_synthesis.errors import FileError
from mrs_synthesis.slugsin import load_slugsin
from mrs_synthesis.solver import solve
from mrs_synthesis.strategy import SymbolicStrategy, automaton_dict, explicit_graph, explicit_strategy
from mrs_synthesis.strategy.explicit import automaton_columns


def _follow():
    return explicit_strategy(solve(load_slugsin(DATA / "memory.slugsin")))


def test_compact_file_reads_back_as_the_json_dict(tmp_path):
    automaton = _follow()
    path = automaton_path(tmp_path, "memory", compact=True)
    assert path.endswith("memory.automaton.npz"), path
    write_automaton(automaton, path)
    assert read_automaton(path) == automaton
    with np.load(path) as npz:                    # an ordinary .npz: numpy opens it
        header = json.loads(npz["header"].tobytes())
        assert header["container"] == "mrs-columns/1" and header["state_count"] == len(automaton["states"])
        assert [c["field"] for c in header["columns"]] == ["inputs", "outputs", "region", "goal"]
        assert len(npz["successors.delta"]) == sum(len(s["successors"]) for s in automaton["states"])


def test_columns_of_the_graph_give_the_same_automaton(tmp_path):
    solution = solve(load_slugsin(DATA / "toggle.slugsin"))
    graph = explicit_graph(SymbolicStrategy(solution))
    columns = automaton_columns(graph, solution.game)
    write_compact(columns, tmp_path / "t.automaton.npz")
    assert read_automaton(tmp_path / "t.automaton.npz") == automaton_dict(graph, solution.game)


def test_successor_lists_survive_delta_coding():
    ptr = np.array([0, 3, 3, 5, 6])
    succ = np.array([0, 2, 7, 1, 9, 4])
    columns = AutomatonColumns({}, [0], {}, ptr, succ)
    got = columns_from_dict(columns.to_dict())
    assert got.succ.tolist() == succ.tolist() and got.succ_ptr.tolist() == ptr.tolist()


def test_any_per_state_field_is_a_column(tmp_path):
    """Fields the format does not know yet (here a fast/slow robot's inside and goto) round-trip."""
    automaton = _follow()
    automaton["regions"] = ["A", "B"]
    for k, state in enumerate(automaton["states"]):
        state["region"] = "AB"[k % 2]
        state["inside"] = k % 3 == 0
        state["goto"] = None if k % 2 else "B"
    automaton["semantics"] = "fastslow"
    path = tmp_path / "fs.automaton.npz"
    write_compact(automaton, path)
    back = read_compact(path)
    assert [(f, c.encoding) for f, c in back.columns.items()] == [
        ("inputs", "bits"), ("outputs", "bits"), ("region", "name"), ("goal", "int"), ("inside", "bool"),
        ("goto", "name")]
    assert back.to_dict() == automaton


def _break(path, member, array=None, header=None):
    """Rewrite member `member` of the .npz at `path` (a new array, or an edited header)."""
    with np.load(path) as npz:
        arrays = {name: npz[name] for name in npz.files}
    if header is not None:
        doc = json.loads(arrays["header"].tobytes())
        header(doc)
        arrays["header"] = np.frombuffer(json.dumps(doc).encode(), dtype=np.uint8)
    elif array is None:
        del arrays[member]
    else:
        arrays[member] = array
    np.savez(path, **arrays)


@pytest.mark.parametrize("member, array, header, fragment", [
    ("header", None, None, "no `header` array"),
    ("header", None, lambda h: h.__setitem__("container", "x/1"), "does not name the container"),
    ("successors.count", np.array([1], dtype=np.uint8), None, "one entry per state"),
    ("successors.delta", np.array([0], dtype=np.uint8), None, "add up to"),
    ("state.goal", np.array([0], dtype=np.uint8), None, "column `goal` must have one row per state"),
    ("state.inputs", None, None, "column `inputs` must have one row per state"),
    ("initial", np.array([99]), None, "`initial` lists an id that is not a state"),
])
def test_malformed_compact_files(tmp_path, member, array, header, fragment):
    path = tmp_path / "bad.automaton.npz"
    write_automaton(_follow(), str(path))
    _break(path, member, array, header)
    with pytest.raises(FileError) as info:
        read_automaton(path)
    assert str(info.value).startswith(f"{path}: error: ") and fragment in str(info.value), str(info.value)


def test_not_a_compact_file(tmp_path):
    path = tmp_path / "x.automaton.npz"
    path.write_text("{}")
    with pytest.raises(FileError, match="not a compact automaton"):
        read_automaton(path)
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("header.npy", b"garbage")
    with pytest.raises(FileError, match="not a compact automaton"):
        read_automaton(path)


def test_unknown_encodings_are_refused():
    with pytest.raises(ValueError, match="unknown column encoding `float`; the encodings are bits"):
        Column("float", np.zeros(1))
