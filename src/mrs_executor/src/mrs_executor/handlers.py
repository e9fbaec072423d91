"""How the executor's actions reach the robot: the action-handler interface.

By default an action is a proposition: the executor publishes every action's value on the
latched `/R/props` (mrs_msgs/Propositions), and whatever performs the action (the
simulator's effects, another robot's executor, a driver) reads it there. A robot whose
actuator is a ROS service or topic binds the action to it with the executor's `~actions`
parameter; `/R/props` still carries the value (other robots read it), and the executor
enters the next state only once every bound action has answered:

    rosrun mrs_executor executor _robot:=R1 _automaton:=out/R1.automaton.json \\
        _actions:='{Pick: {service: /R1/gripper/set, timeout: 3.0},
                    Alarm: {topic: /R1/alarm}}'

- ``service``: a std_srvs/SetBool service, called with ``data`` = the action's new value
  each time it changes (and once at the first state); a response with ``success: false``,
  or no response within ``timeout`` seconds (default 5), halts the robot with the message.
- ``topic``: a std_msgs/Bool topic (latched), published each time the value changes.

To write a handler of another kind, subclass `ActionBinding` (ROS-free; the ROS ones are in
`ros_handlers`): `set(value, done)` starts turning the action on or off and calls
``done(ok, message)`` exactly once, from any thread, when it has finished. The node
`action_switch` (C++, src/mrs_executor/cpp/) is the robot side of a ``service`` binding.
"""

from __future__ import annotations

import abc
import threading
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass
from typing import Any

from mrs_synthesis.errors import MrsError

KINDS = ("service", "topic")
DEFAULT_TIMEOUT = 5.0   # [s]

Done = Callable[[bool, str], object]     # done(ok, message)


class BindingError(MrsError):
    """A malformed `~actions` parameter; the message names the action and the problem."""


@dataclass(frozen=True)
class BindingSpec:
    action: str
    kind: str          # "service" or "topic"
    target: str        # the service or topic name
    timeout: float     # [s], services only


class ActionBinding(abc.ABC):
    """One action bound to something that performs it."""

    def __init__(self, spec: BindingSpec) -> None:
        self.spec = spec

    @abc.abstractmethod
    def set(self, value: bool, done: Done) -> None:
        """Start setting the action to `value` (bool); call ``done(ok, message)`` once."""


def parse_bindings(doc: Any, actions: Collection[str]) -> dict[str, BindingSpec]:
    """Check the `~actions` parameter (a dict, or None) against the robot's `actions`.

    Returns {action: BindingSpec}; raises BindingError naming the offender.
    """
    if doc in (None, "", {}):
        return {}
    if not isinstance(doc, dict):
        raise BindingError(f"~actions must map action names to {{service: NAME}} or "
                           f"{{topic: NAME}}, got {doc!r}")
    specs: dict[str, BindingSpec] = {}
    for action, item in doc.items():
        if action not in actions:
            raise BindingError(f"~actions: {action!r} is not an action of the robot; "
                               f"actions: {', '.join(actions) or 'none'}")
        if not isinstance(item, dict):
            raise BindingError(f"~actions: {action}: expected {{service: NAME}} or "
                               f"{{topic: NAME}}, got {item!r}")
        kinds = [k for k in KINDS if k in item]
        unknown = sorted(set(item) - set(KINDS) - {"timeout"})
        if unknown or len(kinds) != 1:
            raise BindingError(f"~actions: {action}: give exactly one of service, topic "
                               f"(and timeout for a service); got {', '.join(sorted(item))}")
        kind = kinds[0]
        target = item[kind]
        if not isinstance(target, str) or not target:
            raise BindingError(f"~actions: {action}: {kind} must be a ROS name, got {target!r}")
        timeout = item.get("timeout", DEFAULT_TIMEOUT)
        if kind == "topic" and "timeout" in item:
            raise BindingError(f"~actions: {action}: timeout applies to services only")
        if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or timeout <= 0:
            raise BindingError(f"~actions: {action}: timeout must be seconds > 0, got {timeout!r}")
        specs[action] = BindingSpec(action, kind, target, float(timeout))
    return specs


class Dispatcher:
    """Executes the changed actions of a state through their bindings.

    `execute(changed, done)` calls the binding of every changed action that has one (the
    others are propositions only) and calls ``done(ok, message)`` once, when the last has
    answered: ok when all succeeded, else the messages of those that failed.
    """

    def __init__(self, bindings: Mapping[str, ActionBinding]) -> None:
        self.bindings = dict(bindings)   # {action: ActionBinding}

    def waits_for(self, changed: Mapping[str, bool]) -> bool:
        """Whether `execute(changed, ...)` calls a binding, which answers later; without
        one it calls `done` at once."""
        return any(n in self.bindings for n in changed)

    def execute(self, changed: Mapping[str, bool], done: Done) -> None:
        calls = [(self.bindings[n], v) for n, v in changed.items() if n in self.bindings]
        if not calls:
            done(True, "")
            return
        lock = threading.Lock()
        left = [len(calls)]
        failures: list[str] = []

        answered: set[str] = set()

        def one_done(name: str, ok: bool, message: str) -> None:
            with lock:
                if name in answered:    # a binding answering twice counts once
                    return
                answered.add(name)
                if not ok:
                    failures.append(f"{name}: {message}")
                left[0] -= 1
                last = left[0] == 0
            if last:
                done(not failures, "; ".join(failures))

        for binding, value in calls:
            name = binding.spec.action
            try:   # (mypy cannot infer the type of a lambda with a default argument)
                binding.set(value, lambda ok, message, name=name: one_done(name, ok, message))  # type: ignore[misc]
            except Exception as exc:   # a handler's bug must not take the executor down
                one_done(name, False, f"{type(exc).__name__}: {exc}")
