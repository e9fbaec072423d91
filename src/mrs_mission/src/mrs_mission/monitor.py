"""The runner's view of a mission under way: one line per event, halts, the end.

`MissionMonitor` is fed the records of `records` as they arrive (`feed`) and answers with
the lines to print: each transition of an executor (simulated time, robot, state, region,
the state's actions, what triggered it), each navigation goal and failed navigation, a
robot waiting for inputs or halted, and each simulator event. It also knows when the
mission is over: the simulated `duration` has passed, or (`until_done`) every scenario
object is handled (`progress.ObjectTracker`), and which robots halted.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

from mrs_executor.automaton import load_automaton

from .records import HALTED, PHASES, Event, NavGoal, Record, Status

if TYPE_CHECKING:
    from .progress import ObjectTracker

WIDTH_ROBOT = 8


@dataclass(frozen=True)
class StateInfo:
    actions: tuple[str, ...]    # names of the actions true in the state
    region: str


HOLD = 0.5                 # [s] of simulated time a line waits for earlier ones (feed_batch)
Fed = tuple[str, Record | float]   # (kind, record) as `feed` takes it: a "clock" record is the time [s]


def automaton_table(path: str) -> dict[int, StateInfo]:
    """state id -> `StateInfo` of the automaton file at `path`, read by the executor's
    checked reader (`FileError` naming the file); actions are the outputs but the
    auxiliary ones."""
    automaton = load_automaton(path)
    return {sid: StateInfo(tuple(n for n, v in automaton.action_values(q).items() if v),
                           q.region or "")
            for sid, q in automaton.states.items()}


def line(t: float, who: str, text: str) -> str:
    """One event line: simulated time [s], who, what."""
    return f"{t:9.2f}  {who:<{WIDTH_ROBOT}} {text}"


def transition_text(status: Status, info: StateInfo | None) -> str:
    acts = ", ".join(info.actions) if info and info.actions else "-"
    region = (info.region if info else status.region) or "-"
    return f"state {status.to_state:<5} {region:<12} {acts:<24} {status.trigger}"


def event_text(event: Event) -> str:
    by = f" by {event.robot}" if event.robot else ""
    where = f" in {event.region}" if event.region else ""
    return f"{event.object} ({event.object_type}) {event.kind}{by}{where}"


class MissionMonitor:
    """Lines and end conditions of a running mission.

    `tables`: robot -> {state id: StateInfo}; `tracker`: an ObjectTracker or None;
    `duration` [s] of simulated time (0: no limit); `until_done`: stop when every scenario
    object is handled.
    """

    def __init__(self, robots: Iterable[str], tables: dict[str, dict[int, StateInfo]] | None = None,
                 tracker: ObjectTracker | None = None, duration: float = 0.0,
                 until_done: bool = False) -> None:
        self.robots = tuple(robots)
        self.tables = tables or {}
        self.tracker = tracker
        self.duration = duration
        self.until_done = until_done
        self.time = 0.0                  # [s] the latest simulated time seen
        self.halted: dict[str, Status] = {}     # robot -> the Status that halted it
        # robot -> (from, to, trigger) of the last transition
        self._last: dict[str, tuple[int, int, str]] = {}
        self._phase: dict[str, int] = {}
        self._waiting: dict[str, tuple[str, ...]] = {}
        self.done_at: float | None = None       # [s] when every object was handled
        self._held: list[tuple[float, int, str]] = []   # (t, seq, line) not yet printed (feed_batch)
        self._seq = 0
        self._events_seen: set[Event] = set()

    def feed(self, kind: str, record: Record | float) -> list[str]:
        """Take one record ("status", "event", "goal", "result", "clock"); return lines."""
        self.time = max(self.time, _stamp(kind, record))
        if kind == "clock":
            return []
        handler = getattr(self, f"_on_{kind}")
        return handler(record)

    def _on_status(self, s: Status) -> list[str]:
        out = []
        key = (s.from_state, s.to_state, s.trigger)
        if s.to_state >= 0 and self._last.get(s.robot) != key:
            self._last[s.robot] = key
            info = self.tables.get(s.robot, {}).get(s.to_state)
            out.append(line(s.t, s.robot, transition_text(s, info)))
        waiting = tuple(s.waiting_for) if s.phase_name == "WAITING" else ()
        if waiting and self._waiting.get(s.robot) != waiting:
            out.append(line(s.t, s.robot, "waiting for " + ", ".join(waiting)))
        self._waiting[s.robot] = waiting
        if s.phase == HALTED and s.robot not in self.halted:
            self.halted[s.robot] = s
            where = f" ({s.assumption_location})" if s.assumption_location else ""
            out.append(line(s.t, s.robot, f"HALTED: {s.error or 'no reason given'}{where}"))
        self._phase[s.robot] = s.phase
        return out

    def _on_goal(self, g: NavGoal) -> list[str]:
        return [line(g.t, g.robot, f"-> {g.region} (navigating)")]

    def _on_result(self, g: NavGoal) -> list[str]:
        if g.outcome in ("SUCCEEDED", "PREEMPTED"):
            return []
        return [line(g.t, g.robot, f"navigation failed: {g.outcome} {g.message}".rstrip())]

    def _on_event(self, e: Event) -> list[str]:
        out = [line(e.t, "sim", event_text(e))]
        if self.tracker is not None:
            done = self.tracker.on_event(e)
            if done is not None:
                out.append(line(e.t, "sim", f"{done.id} handled"))
                if self.tracker.done() and self.done_at is None:
                    self.done_at = e.t
                    out.append(line(e.t, "mission", "every scenario object is handled"))
        return out

    def feed_batch(self, records: Iterable[Fed]) -> list[str]:
        """Feed `records` [(kind, record)] (one drain of the subscriptions); return the lines
        whose time is at least HOLD [s] behind the latest time seen, in time order. Lines
        wait that long because the topics arrive on their own connections: a status
        stamped before an event already printed may come after it. An event delivered
        twice gives its lines once. `flush()` returns the lines still held."""
        for kind, record in sorted(records, key=lambda kr: _stamp(*kr)):
            if kind == "event":
                if record in self._events_seen:
                    continue
                self._events_seen.add(cast(Event, record))    # the "event" kind holds Events
            t = self.time if kind == "clock" else _stamp(kind, record)
            for text in self.feed(kind, record):
                self._held.append((t, self._seq, text))
                self._seq += 1
        return self._release(self.time - HOLD)

    def flush(self) -> list[str]:
        """Every line still held, in time order."""
        return self._release(float("inf"))

    def _release(self, until: float) -> list[str]:
        self._held.sort()
        out = [text for t, _, text in self._held if t <= until]
        self._held = [h for h in self._held if h[0] > until]
        return out

    def phase(self, robot: str) -> str:
        p = self._phase.get(robot)
        return PHASES[p] if p is not None else "-"

    def finished(self) -> str:
        """Why the mission is over ("" while it goes on)."""
        if self.duration and self.time >= self.duration:
            return f"{self.duration:g} s of simulated time have passed"
        if self.until_done and (self.tracker is None or self.tracker.done()):
            return "every scenario object is handled"
        return ""


def _stamp(kind: str, record: Record | float) -> float:
    """The simulated time [s] of a record fed to the monitor: a "clock" record is the time
    itself, every other kind a `records.Record` with its `t`."""
    return cast(float, record) if kind == "clock" else cast(Record, record).t
