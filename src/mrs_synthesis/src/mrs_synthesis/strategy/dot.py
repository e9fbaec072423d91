"""Drawing small explicit automata: Graphviz DOT text, and PNG through the `dot` program.

A node shows its id, goal index, region and the outputs that are true; an edge shows the
inputs that are true in its target (the environment's move); initial states have a bold
border. Automata with more than `MAX_STATES` states are refused (a drawing would not be
readable).
"""

from __future__ import annotations

import shutil
import subprocess
from typing import Any

from ..errors import MrsError

MAX_STATES = 300


def automaton_dot(automaton: dict[str, Any]) -> str:
    """The DOT text of an automaton dict (the file format)."""
    states = automaton["states"]
    if len(states) > MAX_STATES:
        raise MrsError(f"{automaton['robot']}: {len(states)} states are too many to draw "
                       f"(at most {MAX_STATES})")
    initial = set(automaton["initial"])
    lines = [f"digraph {_quote(automaton['robot'])} {{", "  rankdir=LR;",
             '  node [shape=box, fontname="Helvetica", fontsize=10];',
             '  edge [fontname="Helvetica", fontsize=9];']
    for s in states:
        on = [n for n, v in s["outputs"].items() if v]
        label = [f"{s['id']} (goal {s['goal']})"]
        if s["region"] is not None:
            label.append(f"@ {s['region']}")
        label.append(", ".join(on) if on else "-")
        style = ", penwidth=2.5" if s["id"] in initial else ""
        lines.append(f"  s{s['id']} [label={_quote(chr(10).join(label))}{style}];")
    for s in states:
        for t in s["successors"]:
            true_inputs = [n for n, v in states[t]["inputs"].items() if v]
            lines.append(f"  s{s['id']} -> s{t} [label={_quote(', '.join(true_inputs) or '-')}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def write_dot(automaton: dict[str, Any], dot_path: str, png_path: str | None = None) -> list[str]:
    """Write the DOT file, and the PNG when `png_path` is given and `dot` is installed.

    Returns the list of files written.
    """
    text = automaton_dot(automaton)
    with open(dot_path, "w", encoding="utf-8") as f:
        f.write(text)
    written = [dot_path]
    if png_path is not None:
        exe = shutil.which("dot")
        if exe is None:
            raise MrsError("PNG output needs Graphviz's `dot` program, which is not on the PATH")
        proc = subprocess.run([exe, "-Tpng", "-o", png_path, dot_path], capture_output=True, text=True,
                              timeout=120)
        if proc.returncode != 0:
            raise MrsError(f"dot failed on {dot_path}: {proc.stderr.strip()}")
        written.append(png_path)
    return written


def _quote(text: object) -> str:
    return '"' + str(text).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
