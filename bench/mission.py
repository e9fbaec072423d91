#!/usr/bin/env python3
"""Benchmark `mission`: the missions of specs/ end to end under both semantics, and where
the CPU goes.

Runs `rosrun mrs_mission run_mission SPEC --scenario S` (its own roscore, the simulator
bridge, per robot a localizer, a navigator and an executor, rosbag) for each mission and
semantics asked, and for the home-service mission under fast/slow semantics once more per
extra real-time-factor cap; samples every process the runner started with psutil, and
makes the report of the bag for the reaction latencies and the continuous check.

    bench/run mission [--missions home,office,patrol,two_robots] [--semantics fastslow,sync]
                      [--caps 3,0] [--duration S]

Rows, per case `mission=M,semantics=S,rtf_cap=C` (C = 0: as fast as the machine allows):
- `guarantee_violations`, `guarantee_violation_s`: the report's continuous check, on ground
  truth at every instant (docs/missions.md "Missions");
- `latency_median_s`, `latency_max_s` and `moving_latency_median_s`,
  `moving_latency_max_s`: from a change of an input to the step of the robot's executor
  that read it, over all changes and over those while the robot was moving [s of
  simulated time]; `unread`: changes never read;
- `wall_s`: the whole run (synthesis, start, mission, stop) [s of wall time];
- `mission_wall_s`, `sim_s`, `real_time_factor`: from the moment simulated time starts
  (the runner prints "== recording") to the end of the mission;
- `cpu_share` per node (case `rtf_cap=C,node=R1/localizer`): its CPU seconds over those
  of all the mission's processes [fraction]; also `cpu_s` per node;
- `latency_s` per event (case `rtf_cap=C,event=N:object kind,robot=R`): from the event to
  the robot's reacting transition [s of simulated time], as the report computes it.
The 1-minute load average at the end of each case is recorded with its rows.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from common import Results  # noqa: E402
from sampling import run_sampled  # noqa: E402

SPECS = ROOT / "specs"
# mission name: (spec, scenario, run_mission arguments to end it)
MISSIONS = {
    "home": ("home_service.mrs", "home.scenario.yaml", ["--until-done"]),
    "office": ("office.mrs", "office.scenario.yaml", ["--until-done"]),
    "patrol": ("patrol.mrs", "patrol.scenario.yaml", ["--duration", "100"]),
    "two_robots": ("two_robots.mrs", "two_robots.scenario.yaml", ["--duration", "30"]),
}


def run_case(mission, semantics, cap, duration, workdir):
    spec, scenario, ending = MISSIONS[mission]
    out = Path(workdir) / f"{mission}_{semantics}_cap{cap:g}"
    bag = out / "mission.bag"
    cmd = ["rosrun", "mrs_mission", "run_mission", str(SPECS / spec), "--scenario",
           str(SPECS / scenario), *ending, "--out", str(out), "--bag", str(bag),
           "--real-time-factor", str(cap), "--semantics", semantics]
    if "--duration" not in ending:
        cmd += ["--duration", str(duration)]
    run = run_sampled(cmd, ROOT)
    if run.returncode != 0 or "end" not in run.marks:
        sys.stdout.write("".join(run.lines[-40:]))
        raise SystemExit(f"run_mission failed (exit status {run.returncode})")
    report_dir = out / "report"
    subprocess.run(["rosrun", "mrs_mission", "mission_report", str(bag), "-o", str(report_dir)],
                   check=True, capture_output=True, cwd=ROOT)
    with open(report_dir / "report.json") as f:
        summary = json.load(f)
    cpu = {lab: sec for lab, (sec, _) in run.sampler.cpu(
        lambda lab: lab or "(short-lived processes)").items()}
    return run.wall, run.marks, cpu, summary


def add_case(results, case, wall, marks, cpu, summary, nodes=True):
    load = round(os.getloadavg()[0], 2)
    mission_wall = marks["end"] - marks["start"]
    results.add(case, "wall_s", round(wall, 2), "s", load1=load)
    results.add(case, "mission_wall_s", round(mission_wall, 2), "s", load1=load)
    results.add(case, "sim_s", marks["sim_end"], "s", load1=load)
    results.add(case, "real_time_factor", round(marks["sim_end"] / mission_wall, 3), "x",
                load1=load)
    totals = summary["continuous"]["totals"]
    for key in ("guarantee_violations", "guarantee_violation_s", "latency_median_s",
                "latency_max_s", "moving_latency_median_s", "moving_latency_max_s", "unread",
                "reactions", "moving_reactions"):
        unit = "s" if key.endswith("_s") else "count"
        results.add(case, key, totals[key], unit, load1=load)
    if not nodes:
        return
    total = sum(cpu.values())
    for node, seconds in sorted(cpu.items(), key=lambda kv: -kv[1]):
        if seconds < 0.005:
            continue
        results.add(f"{case},node={node}", "cpu_share", round(seconds / total, 4), "fraction")
        results.add(f"{case},node={node}", "cpu_s", round(seconds, 2), "s")
    for e in summary["events"]:
        for x in e["reactions"]:
            if x["latency_s"] is None:
                continue
            via = f",via={x['via']}" if x["via"] else ""
            results.add(f"{case},event={e['number']}:{e['object']} {e['kind']},robot={x['robot']}"
                        f"{via}", "latency_s", x["latency_s"], "s")


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench/run mission", description=__doc__.split("\n\n")[0])
    p.add_argument("--missions", default=",".join(MISSIONS), help="comma separated: "
                   + ", ".join(MISSIONS))
    p.add_argument("--semantics", default="fastslow,sync", help="comma separated")
    p.add_argument("--caps", default="3,0", help="real-time-factor caps, comma separated: "
                   "the first for every mission, the others for home under fastslow")
    p.add_argument("--duration", type=float, default=600.0, help="simulated seconds at most")
    args = p.parse_args(argv)
    caps = [float(c) for c in args.caps.split(",")]
    cases = [(m, sem, caps[0]) for m in args.missions.split(",") for sem in args.semantics.split(",")]
    if "home" in args.missions.split(","):
        cases += [("home", "fastslow", c) for c in caps[1:]]
    results = Results("mission")
    with tempfile.TemporaryDirectory(prefix="bench_mission_") as workdir:
        for mission, semantics, cap in cases:
            case = f"mission={mission},semantics={semantics},rtf_cap={cap:g}"
            print(f"== {case}", flush=True)
            add_case(results, case, *run_case(mission, semantics, cap, args.duration, workdir),
                     nodes=(mission, semantics) == ("home", "fastslow"))
    results.write()


if __name__ == "__main__":
    main()
