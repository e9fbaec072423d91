"""Which scenario objects have been dealt with, followed from the simulator's events.

An object is *handled* once it is gone (an effect removed it, or it disappeared) or once
no effect of the scenario can act on it any more: no effect's selector matches it on the
conditions that do not depend on where things are (type, id, tag, held). A waste item
that R1 picked up is not handled yet (R1's Drop selects waste R1 holds); once dropped in
the dustbin (removed) it is. Mail tagged `fetched` and held by R1 is handled, since no
effect selects fetched mail. `run_mission --until-done` stops when every object of the
scenario is handled.

Events are applied as the simulator applied them (`mrs_sim_bridge.rules`): the effect of
an event is found from the `(effects[i])` key in its detail, else from its robot and kind.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from mrs_sim_bridge.scenario import EffectSpec, Scenario, Selector

    from .records import Event

KEY_RE = re.compile(r"\((effects\[\d+\])\)")


@dataclass
class Tracked:
    id: str
    type: str
    tag: str = ""
    holder: str = ""
    appeared: float | None = None  # [s] simulated time, None before
    gone: float | None = None      # [s]
    handled: float | None = None   # [s]
    history: list[tuple[float, str, str]] = field(default_factory=list)   # [(t, kind, robot)]


def _static_match(sel: Selector | None, obj: Tracked, robot: str) -> bool:
    """Selector `sel` on the conditions that do not depend on positions."""
    if sel is None:
        return True
    if sel.types is not None and obj.type not in sel.types:
        return False
    if sel.ids is not None and obj.id not in sel.ids:
        return False
    if sel.tag is not None and obj.tag != sel.tag:
        return False
    held = obj.holder
    if sel.held is True and not held:
        return False
    if sel.held is False and held:
        return False
    if sel.held == "self" and held != robot:
        return False
    return not (sel.held == "other" and held in ("", robot))


class ObjectTracker:
    """The objects of a `mrs_sim_bridge.scenario.Scenario`, updated with `on_event`."""

    def __init__(self, scenario: Scenario | None) -> None:
        """`scenario` None: a mission without the simulator, which has no objects."""
        self.effects = tuple(scenario.effects) if scenario is not None else ()
        self.by_key = {e.key: e for e in self.effects if e.key}
        self.objects = ({o.id: Tracked(o.id, o.type, o.tag) for o in scenario.objects}
                        if scenario is not None else {})

    def actionable(self, obj: Tracked) -> bool:
        """Whether some effect could still act on `obj` (see the module docstring)."""
        for e in self.effects:
            if e.do == "drop" and obj.holder != e.robot:
                continue
            if e.do == "pick" and obj.holder == e.robot:
                continue
            if _static_match(e.select, obj, e.robot):
                return True
        return False

    def _effect_of(self, event: Event) -> EffectSpec | None:
        m = KEY_RE.search(event.detail or "")
        if m and m.group(1) in self.by_key:
            return self.by_key[m.group(1)]
        for e in self.effects:
            if e.robot == event.robot and e.event == event.kind:
                return e
        return None

    def on_event(self, event: Event) -> Tracked | None:
        """Apply one `records.Event`; returns the object's `Tracked` when it just became
        handled, else None."""
        obj = self.objects.get(event.object)
        if obj is None:
            return None
        obj.history.append((event.t, event.kind, event.robot))
        if event.kind == "appeared":
            obj.appeared = event.t
        elif event.kind == "disappeared":
            obj.gone = event.t
        elif event.kind != "moved":
            effect = self._effect_of(event)
            if effect is not None:
                self._apply(effect, obj, event.t)
        if obj.handled is None and obj.appeared is not None and \
                (obj.gone is not None or not self.actionable(obj)):
            obj.handled = event.t
            return obj
        return None

    @staticmethod
    def _apply(effect: EffectSpec, obj: Tracked, t: float) -> None:
        if effect.do == "pick":
            obj.holder = effect.robot
        elif effect.do in ("drop", "place"):
            obj.holder = ""
        elif effect.do == "remove":
            obj.gone = t
        if effect.set_tag is not None:
            obj.tag = effect.set_tag

    def pending(self) -> list[Tracked]:
        """Objects not handled yet (not appeared yet included), in scenario order."""
        return [o for o in self.objects.values() if o.handled is None]

    def done(self) -> bool:
        return not self.pending()
