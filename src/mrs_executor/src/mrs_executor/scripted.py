"""A scripted proposition source: timed valuations of named propositions.

Stands in for a robot's sensors (or another robot's executor) in tests and demos. A script
is a list of steps ``{t: seconds, values: {name: bool}}``; at time t the named propositions
take the given values and keep them until a later step changes them. The first step must
give every proposition a value (times count from the start of the script).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from mrs_synthesis.errors import MrsError


class ScriptError(MrsError):
    """A malformed script; the message names the step and the problem."""


@dataclass(frozen=True)
class Step:
    time: float      # [s] from the start of the script
    values: tuple[tuple[str, bool], ...]    # ((name, bool), ...) set at `time`


def parse_script(doc: Any) -> list[Step]:
    """Validate a script given as Python data (from YAML or a ROS param); return its steps."""
    if not isinstance(doc, list) or not doc:
        raise ScriptError("a script is a non-empty list of steps {t: seconds, values: {name: bool}}")
    steps: list[Step] = []
    last = -1.0
    names: list[str] | None = None
    for i, item in enumerate(doc):
        where = f"step {i + 1}"
        if not isinstance(item, dict) or set(item) - {"t", "values"} or "values" not in item:
            raise ScriptError(f"{where}: expected the keys t and values, got {item!r}")
        t = item.get("t", 0.0)
        if isinstance(t, bool) or not isinstance(t, (int, float)) or t < 0:
            raise ScriptError(f"{where}: t must be a number of seconds >= 0, got {t!r}")
        if t < last:
            raise ScriptError(f"{where}: t={t} is earlier than the step before (t={last})")
        values = item["values"]
        if not isinstance(values, dict) or not values:
            raise ScriptError(f"{where}: values must map proposition names to true/false")
        for name, value in values.items():
            if not isinstance(name, str) or not isinstance(value, bool):
                raise ScriptError(f"{where}: {name!r}: {value!r} is not a name: true/false pair")
        if names is None:
            names = list(values)
        else:
            unknown = sorted(set(values) - set(names))
            if unknown:
                raise ScriptError(f"{where}: {', '.join(unknown)} not given a value in step 1; "
                                  f"known: {', '.join(names)}")
        steps.append(Step(float(t), tuple(values.items())))
        last = t
    return steps


class ScriptPlayer:
    """Plays a script: `advance(t)` returns the valuation at time t [s] since the start."""

    def __init__(self, steps: Iterable[Step]) -> None:
        self.steps = list(steps)
        self.names = [name for name, _ in self.steps[0].values]
        self._next = 0
        self._values: dict[str, bool] = {}

    def advance(self, t: float) -> tuple[dict[str, bool], bool]:
        """Apply every step due at or before `t`; return (values as a dict, changed?)."""
        changed = False
        while self._next < len(self.steps) and self.steps[self._next].time <= t:
            for name, value in self.steps[self._next].values:
                if self._values.get(name) != value:
                    self._values[name] = value
                    changed = True
            self._next += 1
        return dict(self._values), changed

    @property
    def finished(self) -> bool:
        return self._next >= len(self.steps)
