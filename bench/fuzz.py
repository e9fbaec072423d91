"""Fuzzing every input reader: N mutated real input files across all readers, each read in
a forked worker with a memory cap and a time limit (src/mrs_mission/test/unit/
fuzz_readers.py, which test_fuzz.py runs with a few hundred cases per reader). Per reader:
cases, accepted, rejected (the project's error, naming the file), unnamed (an error that
names no file), crashes (a traceback, or the worker dying), hangs, mean and slowest CPU
time per case. Inputs that crash or hang are written to bench/results/fuzz/.

`bench/run fuzz [N] [--seed S] [--workers W] [--timeout T] [--memory GB] [--readers a,b]`;
N (default 10000) is split evenly over the readers.
"""

import argparse
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "src" / "mrs_mission" / "test" / "unit"))

from common import RESULTS, Results  # noqa: E402
from fuzz_readers import fuzz, readers, table_lines  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench/run fuzz", description=__doc__.split("\n\n")[0])
    p.add_argument("cases", nargs="?", type=int, default=10000, help="cases in all (default 10000)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--timeout", type=float, default=20.0, help="wall seconds before a case is a hang")
    p.add_argument("--memory", type=float, default=2.0, help="GB of address space per worker")
    p.add_argument("--readers", help="comma-separated reader names (default: all)")
    args = p.parse_args(argv)
    names = args.readers.split(",") if args.readers else list(readers())
    per_reader = max(1, args.cases // len(names))
    crash_dir = RESULTS / "fuzz"
    started = time.monotonic()

    def progress(done, total):
        if done % 2000 == 0:
            print(f"  {done}/{total} cases, {time.monotonic() - started:.0f} s", file=sys.stderr,
                  flush=True)

    res = fuzz(names, per_reader, seed=args.seed, workers=args.workers, timeout=args.timeout,
               memory=int(args.memory * (1 << 30)), crash_dir=str(crash_dir), progress=progress)
    results = Results("fuzz")
    for r in res.values():
        c = r.counts
        for metric in ("accepted", "rejected", "unnamed", "crash", "hang"):
            results.add(r.reader, metric if metric != "crash" else "crashes", c[metric], "cases")
        results.add(r.reader, "cases", r.cases, "cases")
        results.add(r.reader, "mean CPU", round(1000 * r.cpu / max(1, r.cases - c["hang"]), 2), "ms")
        results.add(r.reader, "slowest CPU", round(r.slowest, 3), "s", slowest_case=r.slowest_case)
    total = sum(r.cases for r in res.values())
    bad = sum(r.counts["crash"] + r.counts["hang"] + r.counts["unnamed"] for r in res.values())
    results.add("all", "cases", total, "cases")
    results.add("all", "crashes, hangs and unnamed errors", bad, "cases")
    results.add("all", "wall", round(time.monotonic() - started, 1), "s", seed=args.seed)
    results.write()
    print()
    print("\n".join(table_lines(res)))
    for r in res.values():
        for sig, cases in sorted(r.findings.items(), key=lambda kv: -len(kv[1])):
            print(f"{r.reader}: {len(cases)} x {sig} (cases {cases[:5]}, inputs in {crash_dir})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
