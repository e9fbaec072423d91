"""The automaton file (``<robot>.automaton.json``): writing it and reading it back.

The format is the README's "The automaton file" (../shared/DESIGN.md): top-level keys
``format`` (``"mrs-automaton/1"``), ``robot``, ``spec``, ``inputs``, ``outputs``,
``auxiliary``, ``regions``, ``initial``, ``states`` and ``assumptions``. `write_automaton`
puts one state per line so large files stay readable and diffable; `read_automaton`
checks every field an independent reader relies on and reports the first problem as a
`FileError` (one line naming the file), never a traceback.

Both also handle the compact form of the same automaton, ``<robot>.automaton.npz``
(columns, `mrs_synthesis.compact`), chosen by the file's extension.
"""

import json
import os

from .errors import FileError

FORMAT = "mrs-automaton/1"
KEYS = ("format", "robot", "spec", "inputs", "outputs", "auxiliary", "regions", "initial", "states",
        "assumptions")
STATE_KEYS = ("id", "inputs", "outputs", "region", "goal", "successors")


COMPACT_EXTENSION = ".npz"


def automaton_path(directory, robot, compact=False):
    """``DIR/<robot>.automaton.json`` (``.npz`` when `compact`)."""
    return os.path.join(directory, f"{robot}.automaton" + (COMPACT_EXTENSION if compact else ".json"))


def is_compact(path):
    """Whether `path` names a compact automaton file (``.npz``)."""
    return os.fspath(path).endswith(COMPACT_EXTENSION)


def write_automaton(automaton, path):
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
    head = {k: automaton[k] for k in KEYS if k not in ("states", "assumptions")}
    lines = ["{"]
    for k, v in head.items():
        lines.append(f"  {json.dumps(k)}: {json.dumps(v)},")
    enc = json.JSONEncoder(separators=(", ", ": ")).encode
    for key, end in (("states", "  ],"), ("assumptions", "  ]")):
        items = automaton[key]
        lines.append(f'  "{key}": [')
        lines += ["    " + enc(x) + ("," if i + 1 < len(items) else "") for i, x in enumerate(items)]
        lines.append(end)
    lines.append("}")
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(tmp, path)
    except OSError as exc:
        raise FileError(path, f"cannot write the automaton: {exc.strerror or exc}") from None


def read_automaton(path):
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
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except FileNotFoundError:
        raise FileError(path, "no such file") from None
    except json.JSONDecodeError as exc:
        raise FileError(path, f"not JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise FileError(path, f"cannot read: {exc}") from None
    problem = check_automaton(data)
    if problem:
        raise FileError(path, problem)
    return data


def check_automaton(data):
    """The first structural problem of an automaton dict, or None."""
    if not isinstance(data, dict):
        return "not an automaton (the top level is not an object)"
    missing = [k for k in KEYS if k not in data]
    if missing:
        return "missing key(s) " + ", ".join(missing)
    if data["format"] != FORMAT:
        return f"format is {data['format']!r}, expected {FORMAT!r}"
    for key in ("inputs", "outputs", "auxiliary", "regions", "initial", "states", "assumptions"):
        if not isinstance(data[key], list):
            return f"`{key}` is not a list"
    n = len(data["states"])
    if any(not isinstance(i, int) or not 0 <= i < n for i in data["initial"]):
        return "`initial` lists an id that is not a state"
    for k, state in enumerate(data["states"]):
        problem = _check_state(k, state, data, n)
        if problem:
            return f"state {k}: {problem}"
    return None


def _check_state(k, state, data, n):
    if not isinstance(state, dict):
        return "not an object"
    missing = [key for key in STATE_KEYS if key not in state]
    if missing:
        return "missing " + ", ".join(missing)
    if state["id"] != k:
        return f"id is {state['id']!r}; ids must be 0, 1, 2, ... in order"
    for key in ("inputs", "outputs"):
        values = state[key]
        if not isinstance(values, dict) or set(values) != set(data[key]):
            return f"`{key}` must give a value to exactly the names of the top-level `{key}`"
        if any(not isinstance(v, bool) for v in values.values()):
            return f"`{key}` values must be true or false"
    region = state["region"]
    if data["regions"] and region not in data["regions"]:
        return f"region {region!r} is not one of the regions"
    if not data["regions"] and region is not None:
        return "region must be null for a robot without regions"
    if not isinstance(state["goal"], int) or state["goal"] < 0:
        return "goal must be a non-negative integer"
    succ = state["successors"]
    if not isinstance(succ, list) or any(not isinstance(t, int) or not 0 <= t < n for t in succ):
        return "successors must be state ids"
    return None
