"""Reading and checking a compact automaton file (``<robot>.automaton.npz``).

The same automaton as ``<robot>.automaton.json`` (docs/automaton.md, "The automaton file", its compact
form): NumPy's ``.npz`` layout, a ``header`` array holding the top-level keys as UTF-8 JSON
(with ``container`` ``"mrs-columns/1"``, ``state_count`` and ``columns``), ``initial``,
one ``state.<field>`` array per per-state field and the successor lists as
``successors.count`` and ``successors.delta`` (each state's ascending ids, first id then
differences). Like `automaton.load_automaton` this reader is independent of the writer and
checks everything the JSON reader checks (the names and assumptions with the same
functions), but over whole columns at once, so a file of hundreds of thousands of states
loads in well under a second.

The result is a `CompactAutomaton`, an `Automaton` whose states are built when first
looked up (`LazyStates`) and whose successor lookup searches the state's successor ids in
the arrays, so the executor's calls (`successor`, `scan_successor`, `initial_states`,
`states_with_inputs`, `action_values`) behave as on the JSON form.
"""

from __future__ import annotations

import json
import os
import re
import zipfile
from collections.abc import Collection, Iterator, Mapping
from typing import Any, NoReturn

import numpy as np
import numpy.typing as npt

from mrs_synthesis.compact import CONTAINER
from mrs_synthesis.errors import FileError

from . import automaton as _json_reader
from .automaton import (
    FASTSLOW_STATE_KEYS,
    FORMAT,
    FORMAT_V1,
    IDENT,
    SEMANTICS,
    STATE_KEYS,
    TOP_KEYS,
    Automaton,
    Fail,
    State,
)

REQUIRED_COLUMNS = ("inputs", "outputs", "region", "goal")
ENCODINGS = {"inputs": "bits", "outputs": "bits", "region": "name", "goal": "int",
             "inside": "bool", "goto": "name"}
Array = npt.NDArray[Any]    # a column of any dtype (the input keys: int64, or object past 62 inputs)
Index = npt.NDArray[np.int64]     # row starts (`ptr`) and successor ids (`succ`)
Arrays = dict[str, Array]   # {name: array}


class LazyStates(Mapping[int, State]):
    """{id: State} over the columns of a compact file; a State is built on first access."""

    def __init__(self, owner: CompactAutomaton) -> None:
        self._owner = owner
        self._built: dict[int, State] = {}

    def __getitem__(self, sid: int) -> State:
        state = self._built.get(sid)
        if state is None:
            if type(sid) is not int or not 0 <= sid < len(self):
                raise KeyError(sid)
            state = self._built[sid] = self._owner._make_state(sid)
        return state

    def __len__(self) -> int:
        return self._owner.state_count

    def __iter__(self) -> Iterator[int]:
        return iter(range(len(self)))

    def __contains__(self, sid: object) -> bool:
        return type(sid) is int and 0 <= sid < len(self)


class CompactAutomaton(Automaton):
    """An `Automaton` read from a compact file: the per-state data stay in arrays."""

    def __init__(self, path: str, header: dict[str, Any], initial: tuple[int, ...],
                 arrays: Arrays) -> None:
        self.state_count = len(arrays["goal"])
        # inputs, outputs (bool matrices), region, goal, keys, ptr, succ, extra (other columns)
        self._arrays = arrays
        super().__init__(path, header["robot"], dict(header["spec"]), tuple(header["inputs"]),
                         tuple(header["outputs"]), frozenset(header["auxiliary"]),
                         tuple(header["regions"]), initial, LazyStates(self), header["_assumptions"],
                         header["semantics"])
        self.header = {k: v for k, v in header.items() if not k.startswith("_")}

    def _make_state(self, sid: int) -> State:
        a = self._arrays
        region = int(a["region"][sid])
        succ = tuple(a["succ"][a["ptr"][sid]:a["ptr"][sid + 1]].tolist())
        inside, goto = True, None
        if "inside" in a:
            inside, goto = bool(a["inside"][sid]), self.regions[int(a["goto"][sid])]
        return State(sid, tuple(a["inputs"][sid].tolist()), tuple(a["outputs"][sid].tolist()),
                     self.regions[region] if region >= 0 else None, int(a["goal"][sid]), succ,
                     int(a["keys"][sid]), inside, goto)

    def successor(self, state: State, key: int) -> State | None:
        """The successor of `state` whose inputs have `key`, or None (search of its ids)."""
        a = self._arrays
        row = a["succ"][a["ptr"][state.id]:a["ptr"][state.id + 1]]
        hit = np.flatnonzero(a["keys"][row] == key)
        return self.states[int(row[hit[0]])] if len(hit) else None

    def states_with_inputs(self, key: int) -> list[State]:
        """Every state whose inputs have `key`, by id."""
        return [self.states[int(k)] for k in np.flatnonzero(self._arrays["keys"] == key)]


def load_compact_automaton(path: str | os.PathLike[str], robot: str | None = None,
                           robots: Collection[str] | None = None,
                           sensors: Collection[str] | None = None) -> CompactAutomaton:
    """Read and check the compact automaton file at `path` (see `automaton.load_automaton`)."""
    path = str(path)

    def fail(problem: str) -> NoReturn:
        raise FileError(path, problem)

    arrays = _load(path, fail)
    header = _header(arrays, fail)
    name = _top_level(header, robot, robots, sensors, fail)
    n = header["state_count"]
    sensed = header["semantics"] == "fastslow" and bool(header["regions"])
    columns = _columns(header, arrays, n, sensed, fail)
    ptr, succ = _successors(arrays, n, fail)
    keys = _input_keys(columns["inputs"])
    if sensed:          # the sensed region and `inside` follow the propositions (input_key)
        location = columns["region"] << 1 | columns["inside"]
        keys = keys + (location << columns["inputs"].shape[1]) if keys.dtype != object else \
            np.array([int(k) + (int(c) << columns["inputs"].shape[1]) for k, c in zip(keys, location)],
                     dtype=object)
    _check_distinct_inputs(keys, ptr, succ, fail)
    initial = arrays.get("initial")
    if initial is None or initial.ndim != 1 or initial.dtype.kind not in "iu":
        fail("'initial' must be a list of state ids")
    if not len(initial):
        fail("'initial' is empty: the automaton has no initial state")
    unknown = sorted({int(i) for i in initial if not 0 <= i < n})
    if unknown:
        fail(f"initial state(s) {', '.join(map(str, unknown))} not among the states")
    data = dict(columns, keys=keys, ptr=ptr, succ=succ)
    header["robot"] = name
    return CompactAutomaton(path, header, tuple(dict.fromkeys(initial.tolist())), data)


def _load(path: str, fail: Fail) -> Arrays:
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {name: npz[name] for name in npz.files}
    except FileNotFoundError:
        raise FileError(path, "no such file") from None
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        fail(f"not a compact automaton (.npz): {exc}")
    odd = sorted(name for name, value in arrays.items() if not isinstance(value, np.ndarray))
    if odd:
        fail(f"not a compact automaton (.npz): {', '.join(odd)} not .npy arrays")
    return arrays


def _header(arrays: Arrays, fail: Fail) -> dict[str, Any]:
    raw = arrays.get("header")
    if raw is None or raw.dtype != np.uint8 or raw.ndim != 1:
        fail("not a compact automaton: no 'header' array")
    try:
        header = json.loads(raw.tobytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        fail(f"the header is not JSON: {exc}")
    if not isinstance(header, dict):
        fail("the header must be a JSON object")
    if header.get("container") != CONTAINER:
        fail(f"unknown container {header.get('container')!r}; this executor reads {CONTAINER!r}")
    if "format" not in header:
        fail(f"no 'format' key; expected \"format\": \"{FORMAT}\"")
    if header["format"] == FORMAT_V1 and "semantics" not in header:
        header["semantics"] = "sync"           # written before fast/slow semantics existed
    elif header["format"] != FORMAT:
        fail(f"unknown format {_json_reader._short(header['format'])}; this executor reads {FORMAT!r}")
    missing = [k for k in TOP_KEYS if k not in header and k not in ("states", "initial")]
    if missing:
        fail(f"missing top-level key(s): {', '.join(missing)}")
    n = header.get("state_count")
    if type(n) is not int or n <= 0:
        fail("'states' must be a non-empty list ('state_count' must be a positive integer)")
    return header


def _top_level(header: dict[str, Any], robot: str | None, robots: Collection[str] | None,
               sensors: Collection[str] | None, fail: Fail) -> str:
    """The checks of the JSON reader on names, robot, spec and assumptions; the robot name."""
    name = header["robot"]
    if not isinstance(name, str) or not re.fullmatch(IDENT, name):
        fail(f"'robot' must be a robot name, got {_json_reader._short(name)}")
    if robot is not None and name != robot:
        fail(f"the automaton is for robot {name}, not {robot}")
    spec = header["spec"]
    if not isinstance(spec, dict) or not all(isinstance(spec.get(k), str) for k in ("path", "sha256")):
        fail("'spec' must be {\"path\": str, \"sha256\": str}")
    names = {key: _json_reader._names(header, key, fail)
             for key in ("inputs", "outputs", "auxiliary", "regions")}
    _json_reader._check_names(name, names["inputs"], names["outputs"], names["auxiliary"],
                              names["regions"], robots, sensors, fail)
    if header["semantics"] not in SEMANTICS:
        fail(f"'semantics' must be one of {', '.join(SEMANTICS)}, "
             f"got {_json_reader._short(header['semantics'])}")
    known = set(names["inputs"]) | set(names["outputs"]) | set(names["regions"])
    if header["semantics"] == "fastslow" and names["regions"]:
        known |= {f"{r}@{v}" for r in names["regions"] for v in ("loc", "goto")} | {"loc@inside"}
    header["_assumptions"] = _json_reader._assumptions(header["assumptions"], known, fail)
    return name


def _columns(header: dict[str, Any], arrays: Arrays, n: int, sensed: bool, fail: Fail) -> Arrays:
    """{field: array}: inputs/outputs as bool matrices, region (index, -1 null), goal, extras."""
    entries = header.get("columns")
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        fail("'columns' must be a list of {\"field\", \"encoding\"}")
    fields = [e.get("field") for e in entries]
    keys = STATE_KEYS | set(FASTSLOW_STATE_KEYS) if sensed else STATE_KEYS
    lacking = [f for f in REQUIRED_COLUMNS + (FASTSLOW_STATE_KEYS if sensed else ()) if f not in fields]
    unknown = sorted(str(f) for f in fields if f not in keys or f in ("id", "successors"))
    if lacking or unknown:
        fail("states: " + "; ".join(([f"missing {', '.join(lacking)}"] if lacking else [])
                                    + ([f"unknown key(s) {', '.join(unknown)}"] if unknown else [])))
    out: Arrays = {}
    for entry in entries:
        field, encoding = entry["field"], entry.get("encoding")
        if field in ENCODINGS and encoding != ENCODINGS[field]:
            fail(f"column '{field}' must have encoding {ENCODINGS[field]!r}, not {encoding!r}")
        values = arrays.get(f"state.{field}")
        if values is None or len(values) != n:
            fail(f"column '{field}' must have one row per state ({n})")
        out[field] = _decode(field, encoding, entry, values, header, fail)
    regions = header["regions"]
    region = out["region"]
    if regions and np.any(region < 0):
        sid = int(np.flatnonzero(region < 0)[0])
        fail(f"state {sid}: region null is not one of {', '.join(regions)}")
    if not regions and np.any(region >= 0):
        sid = int(np.flatnonzero(region >= 0)[0])
        fail(f"state {sid}: a region but the robot has no regions (expected null)")
    if sensed and np.any(out["goto"] < 0):
        fail(f"state {int(np.flatnonzero(out['goto'] < 0)[0])}: goto null is not one of {', '.join(regions)}")
    if np.any(out["goal"] < 0):
        fail(f"state {int(np.flatnonzero(out['goal'] < 0)[0])}: 'goal' must be an integer >= 0")
    return out


def _decode(field: str, encoding: object, entry: dict[str, Any], values: Array,
            header: dict[str, Any], fail: Fail) -> Array:
    if encoding == "bits":
        names = _named_list(header, entry)
        if entry.get("names") != field or not isinstance(names, list):
            fail(f"column '{field}' must give the values of the top-level '{field}'")
        if values.dtype != np.uint8 or values.ndim != 2 or values.shape[1] != (len(names) + 7) // 8:
            fail(f"column '{field}' must hold {len(names)} bits per state")
        return np.unpackbits(values, axis=1, count=len(names), bitorder="little").astype(bool)
    if values.ndim != 1 or values.dtype.kind not in "iub":
        fail(f"column '{field}' must be one integer per state")
    values = values.astype(np.int64)
    if encoding == "name":
        names = _named_list(header, entry)
        if not isinstance(names, list) or (len(values) and (values.min() < -1 or values.max() >= len(names))):
            fail(f"column '{field}' holds an index that is not one of '{entry.get('names')}'")
    elif encoding == "bool" and len(values) and (values.min() < 0 or values.max() > 1):
        fail(f"column '{field}' must be true or false")
    elif encoding not in ("int", "bool", "name"):
        fail(f"column '{field}': unknown encoding {encoding!r}")
    return values


def _named_list(header: dict[str, Any], entry: dict[str, Any]) -> Any:
    """The value of the top-level key that a column's "names" names; None when it names
    none (a "names" that is not a string, such as a list, is no key: not a TypeError)."""
    key = entry.get("names")
    return header.get(key) if isinstance(key, str) else None


def _successors(arrays: Arrays, n: int, fail: Fail) -> tuple[Index, Index]:
    counts, delta = arrays.get("successors.count"), arrays.get("successors.delta")
    if counts is None or delta is None or counts.ndim != 1 or delta.ndim != 1 or len(counts) != n \
            or counts.dtype.kind not in "iu" or delta.dtype.kind not in "iu":
        fail("'successors' must be a list of state ids per state (successors.count, successors.delta)")
    ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=ptr[1:])
    if (len(counts) and counts.min() < 0) or ptr[-1] != len(delta):
        fail(f"the successor counts add up to {ptr[-1]}, but {len(delta)} successors are stored")
    total = np.cumsum(delta.astype(np.int64))
    before = np.where(ptr[:-1] > 0, total[np.maximum(ptr[:-1] - 1, 0)], 0) if len(total) else ptr[:-1]
    succ = total - np.repeat(before, np.diff(ptr))
    bad = (succ < 0) | (succ >= n)
    if np.any(bad):
        at = int(np.flatnonzero(bad)[0])
        sid = int(np.searchsorted(ptr, at, side="right") - 1)
        fail(f"state {sid}: successor {int(succ[at])} is not a state")
    return ptr, succ


def _input_keys(bits: npt.NDArray[np.bool_]) -> Array:
    """Each state's input valuation as an int (bit i = input i), as `Automaton.input_key`."""
    n, k = bits.shape
    if k <= 62:
        weights = np.left_shift(np.int64(1), np.arange(k, dtype=np.int64))
        return bits.astype(np.int64) @ weights if k else np.zeros(n, dtype=np.int64)
    return np.array([sum(1 << i for i in np.flatnonzero(row).tolist()) for row in bits], dtype=object)


def _check_distinct_inputs(keys: Array, ptr: Index, succ: Index, fail: Fail) -> None:
    """Successors of a state must have pairwise different inputs (a repeated id is allowed)."""
    if not len(succ):
        return
    if keys.dtype == object:                      # more than 62 inputs: Python ints
        for sid in range(len(ptr) - 1):
            row = succ[ptr[sid]:ptr[sid + 1]].tolist()
            if len({keys[t] for t in row}) != len(set(row)):
                fail(f"state {sid}: two successors have equal inputs")
        return
    rows = np.repeat(np.arange(len(ptr) - 1, dtype=np.int64), np.diff(ptr))
    succ_keys = keys[succ]
    width = int(keys.max()) + 1
    if width * (len(ptr) - 1) < 2 ** 62:           # one sort of (state, input key) pairs
        pairs = np.sort(rows * width + succ_keys)
        if not np.any(pairs[1:] == pairs[:-1]):
            return
    order = np.lexsort((succ, succ_keys, rows))      # equal pairs (or huge keys): which ids?
    r, k, s = rows[order], succ_keys[order], succ[order]
    clash = (r[1:] == r[:-1]) & (k[1:] == k[:-1]) & (s[1:] != s[:-1])
    if np.any(clash):
        at = int(np.flatnonzero(clash)[0])
        fail(f"state {int(r[at])}: successors {int(s[at])} and {int(s[at + 1])} have equal inputs")
