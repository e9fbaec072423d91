"""The automaton file (``<robot>.automaton.json``): writing it and reading it back.

The format is the README's "The automaton file": top-level keys ``format``
(``"mrs-automaton/2"``), ``robot``, ``semantics`` (``sync`` or ``fastslow``), ``spec``,
``inputs``, ``outputs``, ``auxiliary``, ``regions``, ``initial``, ``states`` and
``assumptions``; under fast/slow semantics each state also has ``inside`` and ``goto``.
Files of format ``mrs-automaton/1`` (before the semantics existed) read as ``sync``. `write_automaton`
puts one state per line so large files stay readable and diffable; `read_automaton`
checks every field an independent reader relies on and reports the first problem as a
`FileError` (one line naming the file), never a traceback. Optional top-level keys:
``recovery`` (transitions for inputs the environment's safety forbids,
`analysis.recovery`) and ``cooperative`` (true in a cooperative strategy's file,
`analysis.cooperative`), written after the others when present.

Both also handle the compact form of the same automaton, ``<robot>.automaton.npz``
(columns, `mrs_synthesis.compact`), chosen by the file's extension.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import FileError
from .files import load_json, shown
from .game import INSIDE  # noqa: F401 (the input behind a fast/slow state's `inside`)

if TYPE_CHECKING:
    from .compact import AutomatonColumns
    from .game import Game

FORMAT = "mrs-automaton/2"
FORMAT_V1 = "mrs-automaton/1"      # without `semantics` (then sync) and fast/slow states
KEYS = ("format", "robot", "semantics", "spec", "inputs", "outputs", "auxiliary", "regions",
        "initial", "states", "assumptions")
SEMANTICS = ("sync", "fastslow")
STATE_KEYS = ("id", "inputs", "outputs", "region", "goal", "successors")
FASTSLOW_STATE_KEYS = ("inside", "goto")
OPTIONAL_KEYS = ("cooperative", "recovery")
RECOVERY_KEYS = ("state", "inputs", "successor")


def location_fields(game: Game) -> list[tuple[str, Any]]:
    """The state fields of the automaton file that hold the robot's location, as
    ``(key, variable)``: an `IntVar` (the field is a region name) or a Boolean variable.

    Synchronous semantics: ``region``, the robot's region (an output). Fast/slow
    semantics: ``region``, the region it is sensed in, ``inside``, whether it is inside it
    now (both inputs), and ``goto``, the region it is commanded to (an output). None for a
    robot that does not move.
    """
    sensed = game.sensed_var()
    region = game.region_var()
    if sensed is not None:
        return [("region", sensed), ("inside", INSIDE), ("goto", region)]
    if region is not None:
        return [("region", region)]
    return []


def location_bits(game: Game, states: Sequence[dict[str, Any]]) -> dict[str, np.ndarray]:
    """{bit: bool array} of the location variables from file states (the inverse of
    `location_columns`); raises KeyError or ValueError on a malformed field."""
    n = len(states)
    out: dict[str, np.ndarray] = {}
    for key, var in location_fields(game):
        if isinstance(var, str):
            out[var] = np.fromiter((bool(s[key]) for s in states), bool, n)
            continue
        index = {r: k for k, r in enumerate(var.values)}
        code = np.fromiter((index[s[key]] for s in states), np.int64, n)
        for i, bit in enumerate(var.bits):
            out[bit] = (code >> i & 1).astype(bool)
    return out


COMPACT_EXTENSION = ".npz"


def automaton_path(directory: str, robot: str, compact: bool = False) -> str:
    """``DIR/<robot>.automaton.json`` (``.npz`` when `compact`)."""
    return os.path.join(directory, f"{robot}.automaton" + (COMPACT_EXTENSION if compact else ".json"))


def is_compact(path: str | os.PathLike[str]) -> bool:
    """Whether `path` names a compact automaton file (``.npz``)."""
    return os.fspath(path).endswith(COMPACT_EXTENSION)


def write_automaton(automaton: dict[str, Any] | AutomatonColumns, path: str) -> None:
    """Write `automaton` (a dict in the file format) to `path`, atomically.

    A ``.npz`` path gets the compact form (`compact.write_compact`, which also takes an
    `AutomatonColumns`).
    """
    if is_compact(path):
        from .compact import write_compact
        write_compact(automaton, path)
        return
    if not isinstance(automaton, dict):
        automaton = automaton.to_dict()             # an AutomatonColumns
    head = {k: automaton[k] for k in KEYS + OPTIONAL_KEYS
            if k in automaton and k not in ("states", "assumptions", "recovery")}
    lists = [k for k in ("states", "assumptions", "recovery") if k in automaton]
    lines = ["{"]
    for k, v in head.items():
        lines.append(f"  {json.dumps(k)}: {json.dumps(v)},")
    enc = json.JSONEncoder(separators=(", ", ": ")).encode
    for n, key in enumerate(lists):
        items = automaton[key]
        lines.append(f'  "{key}": [')
        lines += ["    " + enc(x) + ("," if i + 1 < len(items) else "") for i, x in enumerate(items)]
        lines.append("  ]" + ("," if n + 1 < len(lists) else ""))
    lines.append("}")
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(tmp, path)
    except OSError as exc:
        raise FileError(path, f"cannot write the automaton: {exc.strerror or exc}") from None


def read_automaton(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The automaton dict of the file at `path`, checked; a `FileError` names what is wrong.

    A ``.npz`` file is read as the compact form and returned as the same dict.
    """
    if is_compact(path):
        from .compact import read_compact
        data = read_compact(path).to_dict()
        problem = check_automaton(data)
        if problem:
            raise FileError(os.fspath(path), problem)
        return data
    data = load_json(path, limit=None)      # automata of millions of transitions are large
    problem = check_automaton(data)
    if problem:
        raise FileError(path, problem)
    return data


def check_automaton(data: Any) -> str | None:
    """The first structural problem of an automaton dict, or None."""
    if not isinstance(data, dict):
        return "not an automaton (the top level is not an object)"
    if data.get("format") == FORMAT_V1 and "semantics" not in data:
        data["semantics"] = "sync"
    missing = [k for k in KEYS if k not in data]
    if missing:
        return "missing key(s) " + ", ".join(missing)
    if data["format"] not in (FORMAT, FORMAT_V1):
        return f"format is {shown(data['format'])}, expected {FORMAT!r}"
    if data["semantics"] not in SEMANTICS:
        return f"semantics is {shown(data['semantics'])}; expected one of {', '.join(SEMANTICS)}"
    for key in ("inputs", "outputs", "auxiliary", "regions", "initial", "states", "assumptions"):
        if not isinstance(data[key], list):
            return f"`{key}` is not a list"
    for key in ("inputs", "outputs", "auxiliary", "regions"):
        if not all(isinstance(n, str) for n in data[key]):
            return f"`{key}` must list names (strings)"
    n = len(data["states"])
    if any(not isinstance(i, int) or not 0 <= i < n for i in data["initial"]):
        return "`initial` lists an id that is not a state"
    for k, state in enumerate(data["states"]):
        problem = _check_state(k, state, data, n)
        if problem:
            return f"state {k}: {problem}"
    if "cooperative" in data and not isinstance(data["cooperative"], bool):
        return "`cooperative` must be true or false"
    return _check_recovery(data, n) if "recovery" in data else None


def _check_recovery(data: dict[str, Any], n: int) -> str | None:
    """The first structural problem of the optional ``recovery`` list, or None."""
    if not isinstance(data["recovery"], list):
        return "`recovery` is not a list"
    for k, entry in enumerate(data["recovery"]):
        if not isinstance(entry, dict) or set(entry) != set(RECOVERY_KEYS):
            return f"recovery entry {k}: must have exactly the keys " + ", ".join(RECOVERY_KEYS)
        s, t = entry["state"], entry["successor"]
        if any(not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < n for i in (s, t)):
            return f"recovery entry {k}: state and successor must be state ids"
        values = entry["inputs"]
        if not isinstance(values, dict) or set(values) != set(data["inputs"]) or \
                any(not isinstance(v, bool) for v in values.values()):
            return f"recovery entry {k}: `inputs` must give true or false to exactly the top-level inputs"
        if values != data["states"][t]["inputs"]:
            return f"recovery entry {k}: `inputs` differ from the inputs of its successor {t}"
    return None


def _check_state(k: int, state: Any, data: dict[str, Any], n: int) -> str | None:
    if not isinstance(state, dict):
        return "not an object"
    sensed = data["semantics"] == "fastslow" and data["regions"]
    keys = STATE_KEYS + (FASTSLOW_STATE_KEYS if sensed else ())
    missing = [key for key in keys if key not in state]
    if missing:
        return "missing " + ", ".join(missing)
    if state["id"] != k:
        return f"id is {shown(state['id'])}; ids must be 0, 1, 2, ... in order"
    for key in ("inputs", "outputs"):
        values = state[key]
        if not isinstance(values, dict) or set(values) != set(data[key]):
            return f"`{key}` must give a value to exactly the names of the top-level `{key}`"
        if any(not isinstance(v, bool) for v in values.values()):
            return f"`{key}` values must be true or false"
    region = state["region"]
    if data["regions"] and region not in data["regions"]:
        return f"region {shown(region)} is not one of the regions"
    if not data["regions"] and region is not None:
        return "region must be null for a robot without regions"
    if sensed:
        if not isinstance(state["inside"], bool):
            return "inside must be true or false"
        if state["goto"] not in data["regions"]:
            return f"goto {state['goto']!r} is not one of the regions"
    if not isinstance(state["goal"], int) or state["goal"] < 0:
        return "goal must be a non-negative integer"
    succ = state["successors"]
    if not isinstance(succ, list) or any(not isinstance(t, int) or not 0 <= t < n for t in succ):
        return "successors must be state ids"
    return None
