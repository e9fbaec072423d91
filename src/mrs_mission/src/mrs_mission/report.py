"""The mission report: two pictures and a Markdown + JSON summary of a `Recording`.

`summarize(rec, world)` computes the summary (a JSON-able dict): the simulator's events
and, for each event no robot caused, which robots reacted and after how long
(`analysis.sensed_reactions`); each scenario object from its appearance to when it was
handled (`progress`); each call between robots and its answer (`analysis.calls`); per
robot its transitions, halt, distance, regions visited, navigation failures and
localization error; for every guarantee and assumption of every robot whether a
recorded step violated it (`runcheck`), and the same formulas on ground truth at every
instant (`continuous`: violation intervals, reactions, response counts), with how long
each robot took to read each change of its inputs. `write_report(rec, out_dir)` loads what the
recording names (spec, scenario, automata), writes map.png, timeline.png, report.json
and report.md, and returns their paths.
"""

from __future__ import annotations

import json
import os
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from . import analysis, continuous, plots, runcheck
from .progress import ObjectTracker

if TYPE_CHECKING:
    from mrs_executor.automaton import Automaton
    from mrs_sim_bridge.scenario import Scenario
    from mrs_synthesis.game import Game
    from mrs_synthesis.spec import MrsSpec

    from .records import Event, Recording

MAX_VIOLATIONS = 5       # violations listed per formula (all are counted)
Json = dict[str, Any]    # a part of the summary (JSON-able: its values are of any JSON type)


@dataclass
class World:
    """What the recording refers to: scenario, the robots' games and automata, the spec."""
    scenario: Scenario
    games: dict[str, Game]              # robot -> its game
    automata: dict[str, Automaton]      # robot -> its checked automaton
    spec: MrsSpec | None = None         # its robots' formulas as written


def load_world(info: Mapping[str, Any]) -> World:
    """The `World` of a recording's /mission/info (the semantics it ran under; an older
    bag without one ran synchronous automata)."""
    from mrs_executor.automaton import load_automaton
    from mrs_sim_bridge.scenario import load_scenario
    from mrs_synthesis.spec import load_mrs
    scenario = load_scenario(info["scenario"])
    spec = load_mrs(info["spec"], semantics=info.get("semantics", "sync"))
    games = {g.name: g for g in spec.games}
    automata: dict[str, Automaton] = {}
    for robot, path in info.get("automata", {}).items():
        if os.path.isfile(path):
            automata[robot] = load_automaton(path, robot=robot)   # checked: FileError
    return World(scenario, games, automata, spec)


def _short(location: str) -> str:
    """`path:line:col` with the path relative to the working directory when inside it."""
    path, sep, rest = location.partition(":")
    if not sep or not os.path.isabs(path):
        return location
    rel = os.path.relpath(path)
    return f"{rel}:{rest}" if not rel.startswith("..") else location


def _r(x: float | None, nd: int = 2) -> float | None:
    return None if x is None else round(x, nd)


CALL_WINDOW = 1.0        # [s] a call made this soon after a reaction is part of it


def _reaction(x: analysis.Reaction, since: float | None = None, via: str = "") -> Json:
    latency = x.latency if since is None or x.reacted is None else x.reacted - since
    return {"robot": x.robot, "input": x.input, "value": x.value, "changed_s": _r(x.changed),
            "reacted_s": _r(x.reacted), "latency_s": _r(latency), "state": x.state, "via": via}


def _event_reactions(event: Event, sensed: Sequence[analysis.Reaction],
                     all_calls: Sequence[analysis.Call]) -> list[Json]:
    """The robots that sensed `event`, then those their reactions called (one hop)."""
    out = [_reaction(x) for x in sensed]
    for x in sensed:
        if x.reacted is None:
            continue
        for c in all_calls:
            if c.caller == x.robot and x.reacted - analysis.EPS <= c.t <= x.reacted + CALL_WINDOW:
                out += [_reaction(y, event.t, f"{c.caller}.{c.prop}") for y in c.reactions]
    return out


def summarize(rec: Recording, world: World) -> Json:
    trans = {r: analysis.transitions(rec.status.get(r, [])) for r in rec.robots()}
    sensed = analysis.sensed_reactions(rec, world.scenario, trans)
    all_calls = sorted(analysis.calls(rec, analysis.readers_of(world.automata), trans),
                       key=lambda c: c.t)
    events: list[Json] = []
    numbers = event_numbers(rec.events)
    for k, e in enumerate(rec.events):
        events.append({"number": numbers[k], "t": _r(e.t), "kind": e.kind, "object": e.object,
                       "type": e.object_type, "robot": e.robot, "region": e.region,
                       "x": _r(e.x), "y": _r(e.y), "detail": e.detail,
                       "reactions": _event_reactions(e, sensed.get(k, []), all_calls)})
    tracker = ObjectTracker(world.scenario)
    for e in rec.events:
        tracker.on_event(e)
    objects = [{"id": o.id, "type": o.type, "appeared_s": _r(o.appeared),
                "handled_s": _r(o.handled), "holder": o.holder, "tag": o.tag,
                "history": [{"t": _r(t), "kind": k, "robot": r} for t, k, r in o.history]}
               for o in tracker.objects.values()]
    calls = [{"caller": c.caller, "prop": c.prop, "value": c.value, "t": _r(c.t),
              "reactions": [_reaction(x) for x in c.reactions]}
             for c in all_calls]
    robots: dict[str, Json] = {}
    checks: dict[str, Json] = {}
    for robot in rec.robots():
        robots[robot] = _robot_summary(rec, robot, trans.get(robot, []), world)
        checks[robot] = _robot_checks(rec, robot, world)
    ground = _continuous(rec, world)
    halted = [r for r, s in robots.items() if s["halted"]]
    violated = [f"{r}: {v['location']}" for r, c in checks.items() for v in c["formulas"]
                if v["role"] == "guarantee" and v["verdict"] == "violated"]
    violated += [f"{r}: {v['location']} (ground truth)" for r, c in ground["robots"].items()
                 for v in c if v["role"] == "guarantee" and v["verdict"] == "violated"]
    return {"format": "mrs-mission-report/1", "spec": rec.info.get("spec"),
            "scenario": rec.info.get("scenario"), "bag": rec.info.get("bag"),
            "duration_s": _r(rec.end_time), "robots": list(rec.robots()), "events": events,
            "semantics": rec.info.get("semantics", "sync"),
            "objects": objects, "calls": calls, "robot_summaries": robots, "checks": checks,
            "continuous": ground,
            "topics": dict(sorted(rec.topics.items())),
            "halted": halted, "violated_guarantees": violated,
            "ok": not halted and not violated}


def _robot_summary(rec: Recording, robot: str, trans: Sequence[analysis.Transition],
                   world: World) -> Json:
    statuses = rec.status.get(robot, [])
    last = statuses[-1] if statuses else None
    halt = next((s for s in statuses if s.halted), None)
    truth = rec.truth.get(robot, [])
    regions = world.scenario.regions
    visited: list[str] = []
    if regions is not None:
        for _, _, name in analysis.region_track(truth, regions):
            if name and name not in visited:
                visited.append(name)
    errors = analysis.localization_errors(truth, rec.localized.get(robot, []))
    nav = rec.navigation.get(robot, [])
    failures = [{"t": _r(g.t), "outcome": g.outcome, "message": g.message} for g in nav
                if g.outcome and g.outcome not in ("SUCCEEDED", "PREEMPTED")]
    return {"transitions": len(trans), "halted": halt is not None,
            "error": halt.error if halt else "",
            "assumption": halt.assumption if halt else "",
            "assumption_location": halt.assumption_location if halt else "",
            "final_state": last.state if last else -1,
            "final_phase": last.phase_name if last else "",
            "distance_m": _r(analysis.distance(truth)), "regions_visited": visited,
            "navigation_goals": sum(1 for g in nav if not g.outcome),
            "navigation_failures": failures,
            "localization_error_m": {"mean": _r(statistics.fmean(errors), 3) if errors else None,
                                     "max": _r(max(errors), 3) if errors else None}}


def _robot_checks(rec: Recording, robot: str, world: World) -> Json:
    game = world.games.get(robot)
    automaton = world.automata.get(robot)
    if game is None or automaton is None:
        return {"steps": 0, "gaps": 0, "formulas": []}
    run = runcheck.steps(rec.props.get(robot, []), automaton, game, rec.truth.get(robot, []),
                         world.scenario.regions)
    out: list[Json] = []
    for v in runcheck.check(robot, game, run):
        out.append({"location": _short(v.location), "text": v.text, "role": v.role, "kinds": v.kinds,
                    "verdict": v.verdict, "steps": len(run), "checked": v.checked,
                    "justice_held": v.justice_held, "violation_count": len(v.violations),
                    "violations": [{"t": _r(t), "conjunct": f}
                                   for t, f in v.violations[:MAX_VIOLATIONS]]})
    return {"steps": len(run), "gaps": runcheck.gaps(run), "formulas": out}


def _continuous(rec: Recording, world: World) -> Json:
    """The continuous check (`continuous`) and the input reactions, as JSON."""
    if world.spec is None:
        return {"robots": {}, "reactions": [], "totals": {}}
    regions = world.scenario.regions
    robots: dict[str, list[Json]] = {}
    for robot, checks in continuous.check_recording(rec, world.spec, regions).items():
        robots[robot] = [_formula_json(c) for c in checks]
    reacts = continuous.reactions(rec, world.spec)
    return {"window_s": continuous.WINDOW, "robots": robots,
            "reactions": [{"robot": x.robot, "input": x.input, "value": x.value,
                           "t": _r(x.t), "latency_s": _r(x.latency, 3), "moving": x.moving}
                          for x in reacts],
            "totals": _totals(robots, reacts)}


def _formula_json(c: continuous.FormulaCheck) -> Json:
    return {"location": _short(c.location), "text": c.text, "role": c.role, "shape": c.shape,
            "verdict": c.verdict, "checked": c.checked, "held": c.held,
            "violation_count": len(c.violations), "violation_s": _r(c.violation_time, 3),
            "intervals": [{"start_s": _r(i.start), "duration_s": _r(i.duration, 3),
                           "kind": i.kind, "cause": i.cause}
                          for i in c.intervals[:MAX_VIOLATIONS * 4]],
            "triggered": c.triggered, "answered": c.answered, "pending": c.pending,
            "longest_wait_s": _r(c.longest_wait)}


def _totals(robots: Mapping[str, Sequence[Json]],
            reacts: Sequence[continuous.InputReaction]) -> Json:
    """Violation time of the guarantees and reaction latencies (all and while moving)."""
    guarantees = [f for checks in robots.values() for f in checks if f["role"] == "guarantee"]
    lat = [x.latency for x in reacts if x.latency is not None]
    moving = [x.latency for x in reacts if x.latency is not None and x.moving]
    return {"guarantee_violations": sum(f["violation_count"] for f in guarantees),
            "guarantee_violation_s": _r(sum(f["violation_s"] or 0 for f in guarantees), 3),
            "reactions": len(reacts), "unread": sum(1 for x in reacts if x.latency is None),
            "latency_median_s": _r(statistics.median(lat), 3) if lat else None,
            "latency_max_s": _r(max(lat), 3) if lat else None,
            "moving_reactions": len(moving),
            "moving_latency_median_s": _r(statistics.median(moving), 3) if moving else None,
            "moving_latency_max_s": _r(max(moving), 3) if moving else None}


# -- files -----------------------------------------------------------------------------------

def event_numbers(events: Iterable[Event]) -> list[int | None]:
    """The number of each event as the report's table, map and timeline show it: 1, 2, ...
    in time order over the events that are not `moved` (a move across a region border
    is in report.json, unnumbered: None)."""
    out: list[int | None] = []
    n = 0
    for e in events:
        if e.kind == "moved":
            out.append(None)
        else:
            n += 1
            out.append(n)
    return out


def write_report(rec: Recording, out_dir: str) -> list[str]:
    """Write map.png, timeline.png, report.json and report.md to `out_dir`; their paths."""
    world = load_world(rec.info)
    summary = summarize(rec, world)
    os.makedirs(out_dir, exist_ok=True)
    paths = [os.path.join(out_dir, n) for n in ("map.png", "timeline.png", "report.json",
                                                 "report.md")]
    scenario = world.scenario
    numbered = [(n, e) for n, e in zip(event_numbers(rec.events), rec.events) if n is not None]
    # a loaded scenario (`load_world`, `load_scenario`) always has its map
    plots.draw_trajectories(paths[0], scenario.occupancy, scenario.regions, rec.truth,  # type: ignore[arg-type]
                            rec.localized, numbered,
                            title=f"{os.path.basename(rec.info.get('spec', ''))}: trajectories")
    _timeline(paths[1], rec, world, numbered)
    with open(paths[2], "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1)
        f.write("\n")
    from .report_md import markdown
    with open(paths[3], "w", encoding="utf-8") as f:
        f.write(markdown(summary))
    return paths


def _timeline(path: str, rec: Recording, world: World,
              numbered: Sequence[tuple[int, Event]]) -> None:
    regions = world.scenario.regions
    names = regions.names if regions is not None else []
    robots = rec.robots()
    tracks = {r: analysis.region_track(rec.truth.get(r, []), regions) if regions else []
              for r in robots}
    rows: dict[str, list[tuple[str, plots.Spans]]] = {}
    for r in robots:
        props = rec.props.get(r, [])
        sensors = rec.sensors.get(r, [])
        acts = list(props[-1].values) if props else []
        sens = list(sensors[-1].values) if sensors else []
        rows[r] = [(n, plots.true_spans(props, n, rec.end_time)) for n in acts] + \
                  [(f"{n} (sensor)", plots.true_spans(sensors, n, rec.end_time)) for n in sens]
    plots.draw_timeline(path, robots, names, tracks, rows,
                        [(k, e.t) for k, e in numbered], rec.end_time)
