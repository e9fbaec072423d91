"""Private parameters a node does not know, and the known name nearest to each (ROS-free).

A node reads its `~params` by name; a misspelt one (`~laser_sigma_hitt`) is never read, and
the node runs with the default without saying so. At start-up each node passes the names
it was given (the keys of `rospy.get_param("~", {})`) and the names it reads to
`parameter_warnings`, and logs each line it returns once: an unknown name with the known
name nearest to it (`difflib.get_close_matches`, the highest `SequenceMatcher` ratio), and
a name that is accepted for compatibility but does nothing, with what happens instead.

It lives in mrs_synthesis, the package every other one depends on, so that the nodes of
mrs_executor, mrs_sim_bridge and mrs_mission share it (docs/packaging.md "Packages").
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping


def nearest_name(name: str, known: Iterable[str]) -> str | None:
    """The name of `known` most similar to `name` (None when `known` is empty)."""
    matches = difflib.get_close_matches(name, sorted(known), n=1, cutoff=0.0)
    return matches[0] if matches else None


def unknown_parameters(given: Iterable[str], known: Iterable[str]) -> list[tuple[str, str | None]]:
    """[(name, nearest known name)] for every name of `given` not in `known`, sorted."""
    known = set(known)
    return [(name, nearest_name(name, known)) for name in sorted(given) if name not in known]


def parameter_warnings(node: str, given: Iterable[str], known: Iterable[str],
                       unimplemented: Mapping[str, str] | None = None) -> list[str]:
    """One line per name of `given` that the node `node` does not implement: an unknown
    one, naming the nearest known (or accepted) one, and one of `unimplemented` (name ->
    what the node does instead), which is accepted but has no effect."""
    unimplemented = dict(unimplemented or {})
    lines: list[str] = []
    for name, near in unknown_parameters(given, set(known) | set(unimplemented)):
        hint = f"; the nearest known one is ~{near}" if near else ""
        lines.append(f"{node}: unknown parameter ~{name} (ignored){hint}")
    for name in sorted(set(given) & set(unimplemented) - set(known)):
        lines.append(f"{node}: ~{name} is accepted but not implemented (ignored): "
                     f"{unimplemented[name]}")
    return lines
