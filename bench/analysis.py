"""Benchmark: the specification analyses (docs/verification.md "Analysing specifications") per robot, with
the time of each, on every robot of specs/ (robotics semantics, as the missions run them)
and on the corpus's robotics examples (../shared/bench/gr1: slugs' examples, and the
moving-obstacle and factory games slugs solves in under LIMIT_SLUGS_S seconds; slugs'
default semantics).

Each case runs in a child process stopped after LIMIT_S seconds (default 120). One row
per case: metric ``analysis_s`` (every analysis together [s]) with columns for the
verdict, each analysis's time [s] (solve, separation, needed / weaken, vacuity, recovery,
cooperative, interesting run; a case stopped after its symbolic analyses shows those, and
``run`` ``timeout``) and its result: ``sep`` (``ok``, or ``FORCED n`` reachable
states from which the robot forces a violation, ``+cheat`` when realizable only so),
``needed`` (needed / helps / widens / not needed assumptions), ``weakened`` (the new
assumption's clauses, or ``none``), ``vacuous`` (guarantees that hold whatever the robot
does / goals no run keeping the assumptions meets), ``recovery`` (recovery transitions /
automaton states), ``coop`` (cooperative automaton states), ``run`` (interesting run
steps, loop included; ``-`` none).

Run: bench/run analysis [LIMIT_S] [--only SUBSTRING]
"""

import csv
import json
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from common import Results  # noqa: E402

ROOT = HERE.parent
SPECS = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "specs").rglob("*.mrs") if p.name != "fig6.mrs")
FAMILIES = ("slugs_examples/", "moving_obstacle_evasion/", "factory_assembly_line/")
LIMIT_SLUGS_S = 5.0
# Explicit automata beyond this many transitions are not built (recovery, interesting run).
MAX_TRANSITIONS = 2_000_000


def corpus_cases():
    """(case name, path, robot None) of the corpus's robotics examples."""
    for root in (ROOT.parent / "shared" / "bench", Path("/work/shared/bench")):
        manifest = root / "gr1" / "manifest.csv"
        if manifest.is_file():
            break
    else:
        return []
    out = []
    for row in csv.DictReader(open(manifest)):
        if not row["file"].startswith(FAMILIES) or row["slugs_verdict"] == "TIMEOUT":
            continue
        if row["file"].startswith("slugs_examples/") or float(row["slugs_s"]) < LIMIT_SLUGS_S:
            out.append((row["file"].removesuffix(".slugsin"), str(root / "gr1" / row["file"]), None))
    return out


def spec_cases():
    from mrs_synthesis.inputs import load_games
    return [(f"{path}:{g.name}", path, g.name) for path in SPECS for g in load_games(ROOT / path)]


def timed(times, key, fn, *args, **kwargs):
    t0 = time.perf_counter()
    out = fn(*args, **kwargs)
    times[key] = round(time.perf_counter() - t0, 4)
    return out


def analyse_one(path, robot, init):
    """Child process: every analysis of one robot; prints JSON lines, each more complete
    than the one before (the last is the result)."""
    from mrs_synthesis.analysis import analyze
    from mrs_synthesis.inputs import load_games
    from mrs_synthesis.solver import solve
    games = load_games(path)
    game = next(g for g in games if robot is None or g.name == robot)
    times = {}
    solution = timed(times, "solve_s", solve, game, init=init)
    analysis = analyze(game, init, solution)
    for key in ("separation_s", "needed_s", "weaken_s", "vacuity_s"):
        if key in analysis.times:
            times[key] = round(analysis.times[key], 4)
    row = {"verdict": "REALIZABLE" if solution.realizable else "UNREALIZABLE",
           "variables": len(game.inputs) + len(game.outputs), **summary(analysis)}
    emit(row, times, partial=True)       # what the parent reads if the explicit parts time out
    explicit_parts(game, solution, init, times, row)
    emit(row, times)


def emit(row, times, partial=False):
    out = {**row, "times": times, "analysis_s": round(sum(times.values()), 4)}
    if partial:
        out["run"] = "timeout"
    print(json.dumps(out), flush=True)


def summary(analysis):
    from mrs_synthesis.analysis.weaken import MAX_CLAUSES
    s, v = analysis.separation, analysis.vacuity
    sep = "ok" if s.well_separated else (
        "INITIAL CONTRADICTION" if s.contradiction else f"FORCED {s.forced}")
    if s.only_by_breaking:
        sep += " +cheat"
    row = {"sep": sep, "vacuous": f"{len(v.trivial)}/{len(v.unreachable)}"}
    if analysis.needed is not None and analysis.needed.realizable:
        kinds = [u.kind for u in analysis.needed.uses]
        row["needed"] = "/".join(str(kinds.count(k)) for k in ("needed", "helps", "widens", "not needed"))
    if analysis.weakening is not None:
        w = analysis.weakening
        row["weakened"] = ("none" if not w.found else f"found, over {MAX_CLAUSES} clauses"
                           if w.too_large else "; ".join(w.text))
    return row


def explicit_parts(game, solution, init, times, row):
    """Recovery and the interesting run (realizable), the cooperative strategy and its run
    (unrealizable), unless the automaton is too large."""
    from mrs_synthesis.analysis.cooperative import cooperative_automaton
    from mrs_synthesis.analysis.interesting import interesting_run
    from mrs_synthesis.analysis.recovery import recovery_automaton
    from mrs_synthesis.errors import MrsError
    from mrs_synthesis.strategy import SymbolicStrategy, explicit_graph
    if solution.realizable:
        t0 = time.perf_counter()
        try:
            stats = {}
            recovery_automaton(solution, stats=stats)
            row["recovery"] = f"{stats['recovery']}/{stats['states']}"
        except MrsError:
            row["recovery"] = "too many"
        times["recovery_s"] = round(time.perf_counter() - t0, 4)
        emit(row, times, partial=True)
        strategy = SymbolicStrategy(solution)
        if strategy.transition_count() > MAX_TRANSITIONS:
            row["run"] = "too large"
            return
        graph = explicit_graph(strategy)
    else:
        _, graph = timed(times, "cooperative_s", cooperative_automaton, solution.symbolic, init)
        row["coop"] = len(graph)
    run = timed(times, "interesting_s", interesting_run, game, graph)
    row["run"] = len(run.steps) if run is not None else "-"


def run_child(path, robot, init, limit):
    args = [sys.executable, __file__, "--one", path, robot or "", init]
    try:
        out = subprocess.run(args, capture_output=True, text=True, timeout=limit, check=True, cwd=ROOT)
    except subprocess.TimeoutExpired as exc:
        lines = (exc.stdout or b"").decode().strip().splitlines()
        return json.loads(lines[-1]) if lines else None
    except subprocess.CalledProcessError as exc:
        return {"error": (exc.stderr or "").strip().splitlines()[-1:]}
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv):
    limit = float(argv.pop(0)) if argv and argv[0].replace(".", "").isdigit() else 120.0
    only = argv[argv.index("--only") + 1] if "--only" in argv else ""
    results = Results("analysis")
    cases = [(c, p, r, "robotics") for c, p, r in spec_cases()] + \
        [(c, p, r, "default") for c, p, r in corpus_cases()]
    for case, path, robot, init in cases:
        if only not in case:
            continue
        res = run_child(path, robot, init, limit)
        if res is None or "error" in res:
            what = f"timeout after {limit:g} s" if res is None else f"error: {res['error']}"
            print(f"{case}: {what}", flush=True)
            results.add(case, "analysis_s", "timeout" if res is None else "error", "s", init=init)
            continue
        times = res.pop("times")
        total = res.pop("analysis_s")
        print(f"{case} ({init}): {res['verdict']}, {total:.2f} s: {res}", flush=True)
        results.add(case, "analysis_s", total, "s", init=init, **res, **times)
    results.write()


if __name__ == "__main__":
    if sys.argv[1:2] == ["--one"]:
        analyse_one(sys.argv[2], sys.argv[3] or None, sys.argv[4])
    else:
        main(sys.argv[1:])
