"""The report's summary (`report.summarize`) as Markdown: what a reader looks at first."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

Json = Mapping[str, Any]      # a part of the summary (JSON: its values are arbitrary)


def _cell(x: object) -> str:
    return "-" if x is None or x == "" else str(x).replace("|", "\\|")


def _table(header: Sequence[str], rows: Iterable[Sequence[object]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return out


def _reactions(rs: Iterable[Json]) -> str:
    parts: list[str] = []
    for x in rs:
        via = f", called by {x['via'].split('.')[0]}" if x.get("via") else ""
        if x["reacted_s"] is None:
            parts.append(f"{x['robot']}: no reaction ({x['input']}{via})")
        else:
            parts.append(f"{x['robot']} after {x['latency_s']:.2f} s ({x['input']}{via})")
    return "; ".join(parts)


def _continuous(c: Json) -> list[str]:
    """The continuous check and the reaction table."""
    if not c.get("robots"):
        return []
    t = c["totals"]
    lines = ["## Specification checked on ground truth, at every instant", "",
             "Each formula as written, on the robots' true regions and every change of a "
             "proposition: an invariant `G p` at every instant, a formula with `X` on steps "
             f"(a change and the robot's output changes within {c['window_s']} s), `GF p` and "
             "`G(p -> F q)` as counts. A violation that starts at an input change and ends "
             f"within {c['window_s']} s by the robot's answer is its reaction, not a violation.",
             "", f"Guarantee violations: **{t['guarantee_violations']}**, "
             f"{t['guarantee_violation_s']} s in all. Inputs read after a change: median "
             f"{_cell(t['latency_median_s'])} s, max {_cell(t['latency_max_s'])} s "
             f"({t['reactions']} changes, {t['unread']} never read); while moving: median "
             f"{_cell(t['moving_latency_median_s'])} s, max {_cell(t['moving_latency_max_s'])} s "
             f"({t['moving_reactions']} changes).", ""]
    for robot, checks in c["robots"].items():
        rows: list[tuple[object, ...]] = []
        for f in checks:
            if f["shape"] == "response":
                detail = (f"{f['answered']} of {f['triggered']} answered, longest wait "
                          f"{f['longest_wait_s']} s, {f['pending']} pending")
            elif f["shape"] == "justice":
                detail = f"held on {f['held']} of {f['checked']} steps"
            else:
                detail = "; ".join(f"{i['kind']} at {i['start_s']} s for {i['duration_s']} s"
                                   f" ({i['cause']})" for i in f["intervals"][:5])
            rows.append((f["role"], f["location"], f"`{f['text']}`", f["shape"], f["verdict"],
                         f["violation_count"], f["violation_s"], detail))
        lines += [f"### {robot}", ""]
        lines += _table(["role", "where", "formula", "shape", "verdict", "violations",
                         "violated [s]", "details"], rows)
        lines.append("")
    late = [x for x in c["reactions"] if x["latency_s"] is None or x["latency_s"] > c["window_s"]]
    lines += ["### Input changes read later than the window", ""]
    lines += _table(["t [s]", "robot", "input", "read after [s]", "moving"],
                    [(x["t"], x["robot"], f"{x['input']}={'true' if x['value'] else 'false'}",
                      x["latency_s"] if x["latency_s"] is not None else "never",
                      "yes" if x["moving"] else "no") for x in late]) if late else ["none"]
    lines.append("")
    return lines


def markdown(s: Json) -> str:
    """The summary `s` as a Markdown document."""
    lines = [f"# Mission report: {_cell(s['spec'])}", "",
             f"- scenario: `{s['scenario']}`", f"- bag: `{s['bag']}`",
             f"- simulated time: {s['duration_s']} s; robots: {', '.join(s['robots'])}",
             f"- verdict: **{'ok' if s['ok'] else 'problems'}**"
             + (f" (halted: {', '.join(s['halted'])})" if s["halted"] else "")
             + (f" (violated: {', '.join(s['violated_guarantees'])})"
                if s["violated_guarantees"] else ""),
             "", "Pictures: `map.png` (trajectories, numbered events), `timeline.png`.", ""]
    lines += ["## Events", "",
              "Reactions: the robot's first transition that saw the change the event made, "
              "latency from the event [s of simulated time].", ""]
    lines += _table(["#", "t [s]", "event", "region", "reactions"],
                    [(e["number"], e["t"], f"{e['object']} {e['kind']}"
                      + (f" by {e['robot']}" if e["robot"] else ""), e["region"],
                      _reactions(e["reactions"])) for e in s["events"] if e["kind"] != "moved"
                     or e["reactions"]])
    lines += ["", "## Objects", ""]
    lines += _table(["object", "type", "appeared [s]", "handled [s]", "what happened"],
                    [(o["id"], o["type"], o["appeared_s"], o["handled_s"],
                      ", ".join(f"{h['kind']}{' by ' + h['robot'] if h['robot'] else ''} "
                                f"at {h['t']}" for h in o["history"] if h["kind"] != "moved"))
                     for o in s["objects"]])
    lines += ["", "## Calls between robots", ""]
    lines += _table(["t [s]", "caller", "proposition", "answers"],
                    [(c["t"], c["caller"], f"{c['prop']}={'true' if c['value'] else 'false'}",
                      _reactions(c["reactions"])) for c in s["calls"]])
    lines += ["", "## Robots", ""]
    lines += _table(["robot", "transitions", "final", "distance [m]", "regions visited",
                     "localization error mean/max [m]", "navigation failures", "halted"],
                    [(r, x["transitions"], f"{x['final_phase']} {x['final_state']}",
                      x["distance_m"], ", ".join(x["regions_visited"]),
                      f"{_cell(x['localization_error_m']['mean'])} / "
                      f"{_cell(x['localization_error_m']['max'])}",
                      len(x["navigation_failures"]),
                      f"{x['error']} ({x['assumption_location']})" if x["halted"] else "no")
                     for r, x in s["robot_summaries"].items()])
    lines += ["", "## Specification checked on the recorded steps", "",
              "Safety on every pair of consecutive steps, initial conditions on the first, "
              "justice: steps on which it held (at least one needed).", ""]
    for robot, check in s["checks"].items():
        checks = check["formulas"]
        if not checks:
            continue
        lines += [f"### {robot}", "", f"{check['steps']} recorded steps, {check['gaps']} gaps "
                  "(consecutive states that are no transition, not evaluated across).", ""]
        lines += _table(["role", "where", "formula", "verdict", "checked", "justice held",
                         "first violations"],
                        [(c["role"], c["location"], f"`{c['text']}`", c["verdict"],
                          c["checked"], c["justice_held"],
                          "; ".join(f"{v['t']} s" for v in c["violations"]))
                         for c in checks])
        lines.append("")
    lines += _continuous(s.get("continuous") or {})
    lines += ["## Topics in the bag", ""]
    lines += _table(["topic", "messages"], sorted(s["topics"].items()))
    return "\n".join(lines) + "\n"
