#!/usr/bin/env python3
"""Benchmark `fleet`: what a fleet of N robots costs, on the generated warehouse of
`maps/warehouse.py` (docs/missions.md "Fleets"), N = 3, 6, 10, 20 by default.

Per N, in one run: the generator writes map, regions, spec and scenario into a temporary
folder; then, each in a process of its own (for its peak memory and a time limit):
- synthesis: every robot under fast/slow semantics and the robotics initial semantics,
  as `run_mission` does (`mrs_mission.synth.synthesize`, into the folder the
  runner reuses);
- the team check: `check_team` on those automata (sub-teams, BDDs past the limit), cut
  off after `--team-timeout` seconds (then `team_finished` 0);
- the mission: `rosrun mrs_mission run_mission SPEC --scenario S --real-time-factor 0
  --duration D --processes-per-robot P` (uncapped, D simulated seconds), every process the
  runner starts sampled with psutil every 0.5 s: CPU seconds between the start of
  simulated time ("== recording") and the end of the mission, per process kind (bridge,
  executor, localizer, navigator, robot: a navigator and executor in one process with
  P = 2, recorder, roscore, runner, other), and the resident memory of all of them
  together.

    bench/run fleet [--sizes 3,6,10,20] [--layout pairs|chain] [--duration S]
                    [--team-timeout S] [--no-mission] [--processes-per-robot 2|3]
                    [--localizer python|cpp]

Rows, case `N=n` (and `N=n,kind=K` per process kind): `synthesis_s`, `synthesis_cpu_s`,
`synthesis_peak_mb`, `automaton_states` (all robots); `team_check_s`, `team_cpu_s`,
`team_peak_mb`, `team_finished`, `team_verdict` (1 ok, 0 failed, -1 incomplete),
`team_states`, `team_products`, `team_largest` (robots), `team_symbolic` (products);
`mission_wall_s`, `sim_s`, `real_time_factor`, `mission_cpu_s`, `mission_cores` (CPU
seconds per wall second), `peak_rss_mb` (all the mission's processes at once), `wall_s`
(the whole `run_mission`); per kind `cpu_s`, `cpu_share`, `processes` (each node's
`rosrun` wrapper counted with it; `other`: the short-lived look-ups of `rosrun`),
`peak_rss_mb`.
Each row carries the 1-minute load average when it was measured. At the end: how each
measure grows from the smallest N to the largest (the exponent a of N^a), fastest first.
"""

import argparse
import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from common import Results  # noqa: E402
from sampling import KINDS, kind, run_sampled  # noqa: E402

SYNTH = """
import json, resource, sys, time
from mrs_mission.synth import synthesize
t0, c0 = time.perf_counter(), time.process_time()
s = synthesize(sys.argv[1], sys.argv[2], init="robotics", semantics="fastslow")
print(json.dumps({"seconds": time.perf_counter() - t0, "cpu_s": time.process_time() - c0,
                  "realizable": s.realizable, "states": sum(r.states for r in s.robots),
                  "peak_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}))
"""

TEAM = """
import json, resource, sys, time
from mrs_synthesis.spec import load_mrs
from mrs_synthesis.team import check_team
spec = load_mrs(sys.argv[1], semantics="fastslow")
automata = {r.name: f"{sys.argv[2]}/{r.name}.automaton.json" for r in spec.robots}
t0, c0 = time.perf_counter(), time.process_time()
report = check_team(spec, automata, init="robotics")
print(json.dumps({"seconds": time.perf_counter() - t0, "cpu_s": time.process_time() - c0,
                  "verdict": 1 if report.ok else (0 if report.findings else -1),
                  "states": sum(p.states for p in report.products),
                  "products": len(report.products),
                  "largest": max(len(p.robots) for p in report.products),
                  "symbolic": sum(p.method == "symbolic" for p in report.products),
                  "last": report.lines()[-1],
                  "peak_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}))
"""


def load1():
    return round(os.getloadavg()[0], 2)


def warehouse():
    spec = importlib.util.spec_from_file_location("warehouse", ROOT / "maps" / "warehouse.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_json(code, args, timeout):
    """The JSON line a child python prints, or None when it takes longer than timeout."""
    try:
        proc = subprocess.run([sys.executable, "-c", code, *args], capture_output=True,
                              text=True, timeout=timeout, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return None
    if proc.returncode != 0:
        raise SystemExit(f"bench/fleet: a child failed:\n{proc.stderr[-3000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def run_mission(paths, out, duration, wall_timeout, processes=3, localizer=None):
    """(whole wall [s], mission wall [s], simulated [s], Sampler) of one uncapped mission."""
    cmd = ["rosrun", "mrs_mission", "run_mission", paths["spec"], "--scenario",
           paths["scenario"], "--out", str(out), "--real-time-factor", "0", "--duration",
           str(duration), "--startup-timeout", "900", "--wall-timeout", str(wall_timeout),
           "--processes-per-robot", str(processes)]
    if localizer:
        cmd += ["--localizer", localizer]
    run = run_sampled(cmd, ROOT)
    if run.returncode != 0 or "end" not in run.marks:
        sys.stdout.write("".join(run.lines[-40:]))
        raise SystemExit(f"run_mission failed (exit status {run.returncode})")
    return run.wall, run.marks["end"] - run.marks["start"], run.marks["sim_end"], run.sampler


def measure(results, n, layout, args, workdir):
    """Every row of one fleet size."""
    case = f"N={n}"
    folder = Path(workdir) / f"n{n}"
    paths = warehouse().write(n, str(folder), layout=layout)
    automata = folder / "mission" / "automata"
    s = run_json(SYNTH, [paths["spec"], str(automata)], None)
    if not s["realizable"]:
        raise SystemExit(f"bench/fleet: the fleet of {n} is not realizable")
    results.add(case, "synthesis_s", round(s["seconds"], 2), "s", load1=load1())
    results.add(case, "synthesis_cpu_s", round(s["cpu_s"], 2), "s", load1=load1())
    results.add(case, "synthesis_peak_mb", round(s["peak_kb"] / 1024, 1), "MB")
    results.add(case, "automaton_states", s["states"], "states")
    print(f"{case}: synthesis {s['seconds']:.1f} s (load {load1()})", flush=True)
    t = run_json(TEAM, [paths["spec"], str(automata)], args.team_timeout)
    results.add(case, "team_finished", int(t is not None), "bool", load1=load1())
    if t is not None:
        results.add(case, "team_check_s", round(t["seconds"], 2), "s", load1=load1())
        results.add(case, "team_cpu_s", round(t["cpu_s"], 2), "s", load1=load1())
        results.add(case, "team_peak_mb", round(t["peak_kb"] / 1024, 1), "MB")
        for key in ("verdict", "states", "products", "largest", "symbolic"):
            results.add(case, f"team_{key}", t[key], "")
        print(f"{case}: {t['last']} ({t['seconds']:.1f} s, load {load1()})", flush=True)
    else:
        print(f"{case}: team check cut after {args.team_timeout} s", flush=True)
    if not args.no_mission:
        mission(results, case, paths, folder / "mission", args)


def mission(results, case, paths, out, args):
    wall, mwall, sim, sampler = run_mission(paths, out, args.duration, args.wall_timeout,
                                            args.processes_per_robot, args.localizer)
    load = load1()
    windows = sampler.cpu(kind, "start", "end")
    total = sum(sec for sec, _ in windows.values())
    results.add(case, "wall_s", round(wall, 1), "s", load1=load)
    results.add(case, "mission_wall_s", round(mwall, 1), "s", load1=load)
    results.add(case, "sim_s", sim, "s", load1=load)
    results.add(case, "real_time_factor", round(sim / mwall, 3), "x", load1=load)
    results.add(case, "mission_cpu_s", round(total, 1), "s", load1=load)
    results.add(case, "mission_cores", round(total / mwall, 2), "CPU s per s", load1=load)
    results.add(case, "peak_rss_mb", round(sampler.peak_rss / 2**20, 1), "MB", load1=load)
    for k in KINDS + ("other",):
        if k not in windows:
            continue
        sec, count = windows[k]
        row = f"{case},kind={k}"
        results.add(row, "cpu_s", round(sec, 2), "s", load1=load)
        results.add(row, "cpu_share", round(sec / total, 4) if total else 0.0, "fraction")
        results.add(row, "processes", count, "processes")
        results.add(row, "peak_rss_mb", round(sampler.peak_by_kind.get(k, 0) / 2**20, 1), "MB")
    print(f"{case}: mission RTF {sim / mwall:.2f} ({sim:.0f} s simulated in {mwall:.0f} s, "
          f"{total / mwall:.2f} cores, load {load})", flush=True)


def growth(results, sizes):
    """Lines: each measure's exponent a between the smallest and largest N (v ~ N^a)."""
    lo, hi = f"N={min(sizes)}", f"N={max(sizes)}"
    series = {}
    for r in results.rows:
        if r["case"] in (lo, hi) and isinstance(r["value"], (int, float)) and r["value"] > 0:
            series.setdefault(r["metric"], {})[r["case"]] = r["value"]
        elif r["case"].startswith((lo + ",", hi + ",")) and r["metric"] == "cpu_s":
            n, k = r["case"].split(",")
            if r["value"] > 0:
                series.setdefault(f"cpu_s {k}", {})[n] = r["value"]
    skip = {"team_finished", "team_verdict", "sim_s", "team_largest", "team_symbolic",
            "real_time_factor"}
    got = []
    for metric, v in series.items():
        if metric in skip or len(v) < 2:
            continue
        a = math.log(v[hi] / v[lo]) / math.log(max(sizes) / min(sizes))
        got.append((a, metric, v[lo], v[hi]))
        results.add(f"{lo}..{hi}", "growth_exponent", round(a, 2), metric)
    got.sort(reverse=True)
    return [f"  {m:32} {a:5.2f}   ({vl:g} -> {vh:g})" for a, m, vl, vh in got]


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench/run fleet", description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", default="3,6,10,20", help="fleet sizes, comma separated")
    p.add_argument("--layout", default="pairs", choices=("pairs", "chain"))
    p.add_argument("--duration", type=float, default=60.0, help="simulated seconds per mission")
    p.add_argument("--team-timeout", type=float, default=600.0, help="[s] for one team check")
    p.add_argument("--wall-timeout", type=float, default=1800.0, help="[s] for one mission")
    p.add_argument("--no-mission", action="store_true", help="synthesis and team check only")
    p.add_argument("--processes-per-robot", type=int, choices=(2, 3), default=3,
                   help="run_mission's --processes-per-robot (default 3)")
    p.add_argument("--localizer", choices=("python", "cpp"), default=None,
                   help="run_mission's --localizer (default: run_mission's, cpp)")
    args = p.parse_args(argv)
    sizes = [int(x) for x in args.sizes.split(",")]
    results = Results("fleet")
    with tempfile.TemporaryDirectory(prefix="bench_fleet_") as workdir:
        for n in sizes:
            measure(results, n, args.layout, args, workdir)
    lines = growth(results, sizes) if len(sizes) > 1 else []
    results.write()
    if lines:
        print(f"\ngrowth from N={min(sizes)} to N={max(sizes)} (exponent a of N^a), fastest first:")
        print("\n".join(lines))


if __name__ == "__main__":
    main()
