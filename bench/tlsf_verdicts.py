"""GR(1) verdicts on the SYNTCOMP corpus against SYNTCOMP's recorded status: per family, the
expanded instances, the games (rewrites to GR(1), docs/language.md "Rewrites to GR(1)"), the
instances with a known status, the verdicts that match it (after the recorded
disagreements of test/data/tlsf/status_disagreements.csv), those that differ in the
direction a game note allows, the mismatches, and the timeouts; plus each solved game's
variables and solve time (the solver: Bloem et al., JCSS 2012).

`bench/run tlsf_verdicts [LIMIT_S] [BENCH_DIR]`: every game is solved in a child process
killed after LIMIT_S seconds (default 60). The per-instance rows (status, verdict,
variables, seconds) are in bench/results/tlsf_verdicts.json.
"""

import collections
import csv
import json
import subprocess
import sys
import time
from pathlib import Path

from common import Results

from mrs_synthesis.errors import SpecErrors
from mrs_synthesis.tlsf import load_tlsf

HERE = Path(__file__).resolve().parent
DISAGREEMENTS = HERE.parent / "src" / "mrs_synthesis" / "test" / "data" / "tlsf" / \
    "status_disagreements.csv"


def corpus_dir(argv):
    if argv:
        return Path(argv[0]) / "tlsf"
    for candidate in (HERE.parent.parent / "shared" / "bench", Path("/work/shared/bench")):
        if (candidate / "tlsf" / "manifest.csv").is_file():
            return candidate / "tlsf"
    raise SystemExit("no corpus: give the directory holding tlsf/manifest.csv")


def solve_one(path):
    """Child process: load and solve `path`, print the verdict and times as JSON."""
    from mrs_synthesis.solver import is_realizable
    t = time.process_time()
    game = load_tlsf(path).game
    t_load = time.process_time() - t
    t = time.process_time()
    verdict = "realizable" if is_realizable(game) else "unrealizable"
    print(json.dumps({"verdict": verdict, "load_s": t_load, "solve_s": time.process_time() - t}))


def run_child(path, limit):
    """The verdict dict of `path` from a child, or None when it exceeded `limit` seconds."""
    try:
        out = subprocess.run([sys.executable, __file__, "--one", str(path)], capture_output=True,
                             text=True, timeout=limit, check=True)
    except subprocess.TimeoutExpired:
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def classify(row, game, got, disagreements):
    """``match``, ``disagreement`` (recorded), ``note`` (a difference a game note allows) or
    ``MISMATCH``."""
    want = row["expected_realizability"]
    if row["expanded_file"] in disagreements:
        return "disagreement" if got == disagreements[row["expanded_file"]] else "MISMATCH"
    if got == want:
        return "match"
    artifact = f"{got.upper()} here may be an artifact"
    return "note" if any(artifact in n for n in game.notes) else "MISMATCH"


def main():
    argv = sys.argv[1:]
    limit = float(argv.pop(0)) if argv and argv[0].replace(".", "").isdigit() else 60.0
    root = corpus_dir(argv)
    disagreements = {r["expanded_file"]: r["gr1_verdict"] for r in csv.DictReader(open(DISAGREEMENTS))}
    results = Results("tlsf_verdicts")
    counts = collections.defaultdict(collections.Counter)
    for row in csv.DictReader(open(root / "manifest.csv")):
        fam = row["expanded_file"].split("/")[-1].split("__")[0]
        name = row["expanded_file"].split("/")[-1].removesuffix(".basic.tlsf")
        counts[fam]["instances"] += 1
        try:
            game = load_tlsf(root / row["expanded_file"]).game
        except SpecErrors as e:
            counts[fam]["not GR(1)"] += 1
            print(f"{name}: not GR(1): {e.errors[0].message}", flush=True)
            continue
        counts[fam]["games"] += 1
        if row["expected_realizability"] not in ("realizable", "unrealizable"):
            continue
        counts[fam]["known status"] += 1
        n_vars = len(game.inputs) + len(game.outputs)
        res = run_child(root / row["expanded_file"], limit)
        if res is None:
            counts[fam]["timeouts"] += 1
            print(f"{name}: {n_vars} variables, timeout after {limit:g} s", flush=True)
            results.add(name, "verdict", "timeout", "", variables=n_vars)
            continue
        kind = classify(row, game, res["verdict"], disagreements)
        counts[fam][kind] += 1
        print(f"{name}: {n_vars} variables, {res['verdict']} ({kind}) in {res['solve_s']:.2f} s",
              flush=True)
        results.add(name, "verdict", res["verdict"], "", status=row["expected_realizability"],
                    outcome=kind, variables=n_vars)
        results.add(name, "solve CPU", round(res["solve_s"], 3), "s", variables=n_vars)
    total = collections.Counter()
    for fam in sorted(counts):
        total.update(counts[fam])
        for metric, n in sorted(counts[fam].items()):
            results.add(fam, metric, n, "instances")
    for metric, n in sorted(total.items()):
        results.add("all", metric, n, "instances")
    results.write()


if __name__ == "__main__":
    if sys.argv[1:2] == ["--one"]:
        solve_one(sys.argv[2])
    else:
        main()
