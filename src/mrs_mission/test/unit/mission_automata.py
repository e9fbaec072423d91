"""Hand-made automaton files for the mission's tests: `complete` adds the keys the checked
reader (`mrs_executor.automaton.load_automaton`) requires to a test's short dict."""

from __future__ import annotations

import json
import os

from mrs_executor.automaton import Automaton, parse_automaton
from mrs_synthesis.automaton import FORMAT


def complete(doc: dict) -> dict:
    """`doc` with the keys it leaves out: format, sync semantics, a spec, no assumptions,
    no names, and (without states) one state that stays in the first region."""
    regions = list(doc.get("regions", []))
    out = {"format": FORMAT, "semantics": "sync", "spec": {"path": "t.mrs", "sha256": "0"},
           "inputs": [], "outputs": [], "auxiliary": [], "regions": regions,
           "initial": [0], "assumptions": [],
           "states": [{"id": 0, "inputs": {}, "outputs": {}, "region": regions[0] if regions
                       else None, "goal": 0, "successors": [0]}]}
    out.update(doc)
    return out


def write_automaton(path: str | os.PathLike, doc: dict) -> str:
    """Write `complete(doc)` to `path`; returns the path as a string."""
    with open(path, "w", encoding="utf-8") as f:
        json.dump(complete(doc), f)
    return str(path)


def parsed(doc: dict) -> Automaton:
    """`complete(doc)` as the checked reader returns it."""
    return parse_automaton(complete(doc))
