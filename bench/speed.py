#!/usr/bin/env python3
"""Benchmark `speed`: the uncapped mission against the bare simulator, side by side in one
run, for the targets of issue 16 (docs/missions.md "Mission speed").

Per case, `--repeats` rounds, each round in this order (so the machine's drift hits every
column alike):
- the bare simulator: the bridge on the mission's own scenario with `bench/sim`'s listener
  (one rospy process that subscribes to every topic and drives every robot), its
  real-time factor on the wall clock over `--duration` simulated seconds;
- the mission, once per `--processes` setting, `P/L` (or `P`: run_mission's localizer for
  P, `plan.default_localizer`): `rosrun mrs_mission run_mission SPEC --scenario S
  --real-time-factor 0 --duration D --processes-per-robot P --localizer L`, its real-time
  factor from the start of simulated time ("== recording") to the end, the CPU of every
  process it started (psutil), and whether a robot halted.

Cases: `home`, the home-service mission (specs/home_service.mrs, three robots, target
15x); `fleet`, the generated warehouse of `--fleet` robots (maps/warehouse.py, target 3x
for ten).

    bench/run speed [--cases home,fleet] [--repeats 3] [--duration 90]
                    [--fleet-duration 30] [--fleet 10]
                    [--processes 2/python,2/cpp,3/cpp]

Rows, case `mission=M,robots=N` with `run=k` per round: `bare_rtf`, and per setting
(`processes=P,localizer=L`) `mission_rtf` (a halted run has none,
and a `halted` row), `mission_cpu_per_sim_s`,
`ratio` (the mission's real-time factor over the bare simulator's of the same round);
and without `run`, the medians of those, the number of `halted` runs, and for the sizes
the issue names `target` and `met` (1 when the median real-time factor of a setting
reaches the target and no run halted). Each row carries the 1-minute load average.
"""

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

import sim  # noqa: E402  (bench/sim.py: the bare simulator and its listener)
from common import Results  # noqa: E402
from fleet import warehouse  # noqa: E402  (maps/warehouse.py, loaded from its file)
from sampling import run_sampled  # noqa: E402

from mrs_mission.plan import LOCALIZERS, default_localizer  # noqa: E402

# issue 16's targets: (case, robots) -> real-time factor uncapped
TARGETS = {("home", 3): 15.0, ("fleet", 10): 3.0}


def load1():
    return round(os.getloadavg()[0], 2)


def parse_setting(text):
    """(processes per robot, localizer) of a `--processes` item: `P/L` or `P`."""
    processes, _, localizer = text.partition("/")
    if processes not in ("1", "2", "3") or localizer not in ("", *LOCALIZERS):
        raise SystemExit(f"bench/speed: --processes {text!r}: give P or P/L, P in 1, 2, 3 "
                         f"and L in {', '.join(LOCALIZERS)}")
    return int(processes), localizer or default_localizer(int(processes))


def setting_label(setting):
    processes, localizer = parse_setting(setting)
    return f"processes={processes},localizer={localizer}"


def mission(spec, scenario, duration, setting, out):
    """(real-time factor or None, CPU s per simulated s or None, halted) of one run."""
    processes, localizer = parse_setting(setting)
    cmd = ["rosrun", "mrs_mission", "run_mission", str(spec), "--scenario", str(scenario),
           "--out", str(out), "--real-time-factor", "0", "--duration", str(duration),
           "--processes-per-robot", str(processes), "--localizer", localizer,
           "--startup-timeout", "900"]
    run = run_sampled(cmd, ROOT)
    if any("HALTED" in line for line in run.lines):
        return None, None, True
    if run.returncode != 0 or "end" not in run.marks:
        sys.stdout.write("".join(run.lines[-30:]))
        raise SystemExit(f"bench/speed: run_mission failed (exit status {run.returncode})")
    sim_s = run.marks["sim_end"]
    cpu = sum(sec for sec, _ in run.sampler.cpu(group=str, start="start", end="end").values())
    return sim_s / (run.marks["end"] - run.marks["start"]), cpu / sim_s, False


def cases(args, workdir):
    """(name, robots, spec, scenario, duration) of each case asked for."""
    out = []
    for name in args.cases.split(","):
        if name == "home":
            out.append(("home", 3, ROOT / "specs/home_service.mrs",
                        ROOT / "specs/home.scenario.yaml", args.duration))
        elif name == "fleet":
            paths = warehouse().write(args.fleet, str(Path(workdir) / f"warehouse{args.fleet}"))
            out.append(("fleet", args.fleet, paths["spec"], paths["scenario"],
                        args.fleet_duration))
        else:
            raise SystemExit(f"bench/speed: unknown case {name!r} (home, fleet)")
    return out


def measure(results, case, args, workdir):
    name, n, spec, scenario, duration = case
    label = f"mission={name},robots={n}"
    settings = args.processes.split(",")
    for setting in settings:
        parse_setting(setting)
    bare, rtf = [], {p: [] for p in settings}
    ratio, cpu, halted = {p: [] for p in settings}, {p: [] for p in settings}, dict.fromkeys(settings, 0)
    for k in range(1, args.repeats + 1):
        row = f"{label},run={k}"
        got = sim.run_case(n, duration, workdir, scenario=scenario)
        bare.append(got["real_time_factor"])
        results.add(row, "bare_rtf", round(bare[-1], 2), "x", load1=load1())
        print(f"{row}: bare simulator {bare[-1]:.2f}x (load {load1()})", flush=True)
        for p in settings:
            f, c, stopped = mission(spec, scenario, duration, p,
                                    Path(workdir) / f"{name}_p{p.replace('/', '_')}_{k}")
            where = f"{row},{setting_label(p)}"
            if stopped:
                halted[p] += 1
                results.add(where, "halted", 1, "bool", load1=load1())
                print(f"{where}: halted", flush=True)
                continue
            rtf[p].append(f)
            cpu[p].append(c)
            ratio[p].append(f / bare[-1])
            results.add(where, "mission_rtf", round(f, 2), "x", load1=load1())
            results.add(where, "mission_cpu_per_sim_s", round(c, 3), "s", load1=load1())
            results.add(where, "ratio", round(f / bare[-1], 3), "", load1=load1())
            print(f"{where}: {f:.2f}x, {c:.3f} CPU s per simulated s, {f / bare[-1]:.0%} of "
                  f"the bare simulator (load {load1()})", flush=True)
    target = TARGETS.get((name, n))
    results.add(label, "bare_rtf", round(statistics.median(bare), 2), "x", load1=load1())
    summary = [f"{label}: bare simulator {statistics.median(bare):.2f}x"]
    for p in settings:
        where = f"{label},{setting_label(p)}"
        results.add(where, "halted", halted[p], "runs", load1=load1())
        if rtf[p]:
            med = statistics.median(rtf[p])
            results.add(where, "mission_rtf", round(med, 2), "x", load1=load1())
            results.add(where, "mission_cpu_per_sim_s", round(statistics.median(cpu[p]), 3),
                        "s", load1=load1())
            results.add(where, "ratio", round(statistics.median(ratio[p]), 3), "",
                        load1=load1())
            summary.append(f"P={p} {med:.2f}x ({statistics.median(ratio[p]):.0%})")
        if target is not None:
            results.add(where, "target", target, "x")
            results.add(where, "met", int(bool(rtf[p]) and statistics.median(rtf[p]) >= target
                                          and not halted[p]), "bool")
    return "; ".join(summary) + (f"; target {target:g}x" if target else "")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default="home,fleet")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=90.0,
                        help="simulated seconds of the home case")
    parser.add_argument("--fleet-duration", type=float, default=30.0,
                        help="simulated seconds of the fleet case")
    parser.add_argument("--fleet", type=int, default=10, help="robots of the fleet case")
    parser.add_argument("--processes", default="2/python,2/cpp,3/cpp",
                        help="the missions' settings: P/L for --processes-per-robot P "
                        "--localizer L, P for run_mission's localizer")
    args = parser.parse_args()
    results = Results("speed")
    lines = []
    with tempfile.TemporaryDirectory() as workdir:
        for case in cases(args, workdir):
            lines.append(measure(results, case, args, workdir))
    results.write()
    print("\n" + "\n".join(lines))


if __name__ == "__main__":
    main()
