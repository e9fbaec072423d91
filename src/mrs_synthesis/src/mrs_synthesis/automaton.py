"""The automaton file (``<robot>.automaton.json``): writing it and reading it back.

The format is the README's "The automaton file" (../shared/DESIGN.md): top-level keys
``format`` (``"mrs-automaton/1"``), ``robot``, ``spec``, ``inputs``, ``outputs``,
``auxiliary``, ``regions``, ``initial``, ``states`` and ``assumptions``. `write_automaton`
puts one state per line so large files stay readable and diffable; `read_automaton`
checks every field an independent reader relies on and reports the first problem as a
`FileError` (one line naming the file), never a traceback. Optional top-level keys:
``recovery`` (transitions for inputs the environment's safety forbids,
`analysis.recovery`) and ``cooperative`` (true in a cooperative strategy's file,
`analysis.cooperative`), written after the others when present.
"""

import json
import os

from .errors import FileError

FORMAT = "mrs-automaton/1"
KEYS = ("format", "robot", "spec", "inputs", "outputs", "auxiliary", "regions", "initial", "states",
        "assumptions")
STATE_KEYS = ("id", "inputs", "outputs", "region", "goal", "successors")
OPTIONAL_KEYS = ("cooperative", "recovery")
RECOVERY_KEYS = ("state", "inputs", "successor")


def automaton_path(directory, robot):
    """``DIR/<robot>.automaton.json``."""
    return os.path.join(directory, f"{robot}.automaton.json")


def write_automaton(automaton, path):
    """Write `automaton` (a dict in the file format) to `path`, atomically."""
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


def read_automaton(path):
    """The automaton dict of the file at `path`, checked; a `FileError` names what is wrong."""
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
    if "cooperative" in data and not isinstance(data["cooperative"], bool):
        return "`cooperative` must be true or false"
    return _check_recovery(data, n) if "recovery" in data else None


def _check_recovery(data, n):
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
