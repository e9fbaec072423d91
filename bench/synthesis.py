"""Synthesis benchmark: our GR(1) solver beside omega on every game of ../shared/bench/gr1.

    bench/run synthesis [--only genbuf] [--timeout 120] [--peer-timeout 120]
                        [--no-strategy] [--max-transitions 20000000] [--no-peer] [--tlsf]

For each file (`case` = its path under ../shared/bench): our verdict and solve time
(`solve_s`, the fixpoints after encoding) beside omega's (`omega.games.gr1` on the same
encoding: a fresh manager built the same way, in the same run) as `peer`/`peer_value`;
slugs' recorded verdict and time from the manifest as `slugs_verdict`/`slugs_s`; and, for
realizable games, the explicit strategy's extraction time (`strategy_s`: the symbolic
strategy, reachability, enumeration and the automaton dict) and its `states`. A file runs
in a child process with a wall-clock timeout (slugs' manifest used 120 s); a timeout is
recorded as the verdict ``TIMEOUT``. Strategies with more than `--max-transitions`
transitions are counted (states) but not listed (``strategy_s`` then is ``skipped``).
omega cannot read justice that uses next values: its cells say ``n/a`` there.

`--tlsf` adds the expanded SYNTCOMP TLSF instances of ../shared/bench/tlsf (when
`mrs_synthesis.tlsf` reads them), with SYNTCOMP's expected status as `slugs_verdict`.
Timings are wall seconds on whatever else the machine runs; compare ratios of one run.
"""

import argparse
import csv
import multiprocessing
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import Results  # noqa: E402

# imported here, before the children fork, so that their times exclude Python's imports
from mrs_synthesis.bdd.encoding import encode  # noqa: E402
from mrs_synthesis.errors import MrsError  # noqa: E402
from mrs_synthesis.inputs import load_games  # noqa: E402
from mrs_synthesis.solver import solve  # noqa: E402
from mrs_synthesis.solver.omega_peer import omega_solve  # noqa: E402
from mrs_synthesis.strategy import SymbolicStrategy, automaton_dict, explicit_graph  # noqa: E402


def bench_root():
    env = os.environ.get("MRS_BENCH_DIR")
    if env:
        return Path(env)
    for parent in Path(__file__).resolve().parents:
        candidate = parent / "shared" / "bench"
        if (candidate / "gr1" / "manifest.csv").is_file():
            return candidate
    raise SystemExit("bench/synthesis: ../shared/bench not found (set MRS_BENCH_DIR)")


def cases(root, only, tlsf):
    """(case name, path, reference verdict, reference seconds or None) for each file."""
    out = []
    with open(root / "gr1" / "manifest.csv", newline="") as f:
        for row in csv.DictReader(f):
            out.append((f"gr1/{row['file']}", root / "gr1" / row["file"], row["slugs_verdict"],
                        float(row["slugs_s"])))
    if tlsf:
        with open(root / "tlsf" / "manifest.csv", newline="") as f:
            for row in csv.DictReader(f):
                ref = {"realizable": "REALIZABLE", "unrealizable": "UNREALIZABLE"}.get(
                    row["expected_realizability"], "unknown")
                out.append((f"tlsf/{row['expanded_file']}", root / "tlsf" / row["expanded_file"], ref, None))
    return [c for c in out if not only or any(o in c[0] for o in only)]


# --- work done in a child process ---------------------------------------------------------------

def ours(path, opts, send):
    """Solve, `send` the verdict, then extract the strategy and `send` its numbers."""
    t0, c0 = time.perf_counter(), time.process_time()
    game = load_games(str(path))[0]
    solution = solve(game)
    send({"verdict": "REALIZABLE" if solution.realizable else "UNREALIZABLE",
          "solve_s": solution.stats["solve_s"], "total_s": time.perf_counter() - t0,
          "cpu_s": time.process_time() - c0, "passes": solution.stats["passes"]})
    if solution.realizable and not opts.no_strategy:
        t1 = time.perf_counter()
        strategy = SymbolicStrategy(solution)
        count = strategy.state_count()
        r = {"states": count, "strategy_s": "skipped"}
        if strategy.transition_count() <= opts.max_transitions:
            graph = explicit_graph(strategy)
            automaton_dict(graph, game)
            r.update(strategy_s=time.perf_counter() - t1, transitions=graph.transitions())
        send(r)


def peer(path, opts, send):
    sg = encode(load_games(str(path))[0])
    t0 = time.perf_counter()
    try:
        _, realizable = omega_solve(sg)
    except MrsError:
        send({"verdict": "n/a", "solve_s": "n/a"})
        return
    send({"verdict": "REALIZABLE" if realizable else "UNREALIZABLE", "solve_s": time.perf_counter() - t0})


def _child(conn, fn, path, opts):
    try:
        fn(path, opts, conn.send)
    except Exception as exc:            # reported as the cell's value, the run goes on
        conn.send({"error": f"{type(exc).__name__}: {exc}"[:200]})
    conn.send(None)


def run_limited(fn, path, opts, timeout, extra=0.0):
    """What `fn(path, opts, send)` sent from a forked process (merged messages).

    The verdict must come within `timeout` s (else ``TIMEOUT``); what follows it (the
    strategy) gets `extra` more seconds (else ``strategy_s`` is ``timeout``).
    """
    ctx = multiprocessing.get_context("fork")
    here, there = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(there, fn, path, opts), daemon=True)
    proc.start()
    there.close()
    result, deadline, done = {}, time.monotonic() + timeout, False
    while not done and here.poll(max(0.0, deadline - time.monotonic())):
        try:
            msg = here.recv()
        except EOFError:
            result.setdefault("verdict", f"CRASHED ({proc.exitcode})")
            break
        if msg is None:
            done = True
        else:
            if "verdict" in msg and "verdict" not in result:
                deadline = time.monotonic() + extra
            result.update(msg)
    if proc.is_alive():
        proc.kill()
    proc.join()
    if "error" in result and "verdict" not in result:
        result["verdict"] = "ERROR: " + result["error"]
    if "verdict" not in result:
        result["verdict"] = "TIMEOUT"
    result.setdefault("solve_s", result["verdict"].lower() if result["verdict"] == "TIMEOUT" else "n/a")
    if not done and "states" not in result and result["verdict"] == "REALIZABLE" and not opts.no_strategy:
        result["strategy_s"] = "timeout"
    return result


# --- the table -------------------------------------------------------------------------------------

def main(argv=None):
    p = argparse.ArgumentParser(prog="bench/run synthesis", description=__doc__.split("\n\n")[0])
    p.add_argument("--only", action="append", help="only cases whose path contains this (repeatable)")
    p.add_argument("--timeout", type=float, default=120.0, help="per file, ours [s]")
    p.add_argument("--peer-timeout", type=float, default=120.0, help="per file, omega [s]")
    p.add_argument("--no-strategy", action="store_true", help="verdicts and solve times only")
    p.add_argument("--max-transitions", type=int, default=20_000_000,
                   help="list explicit strategies up to this many transitions")
    p.add_argument("--no-peer", action="store_true", help="skip omega")
    p.add_argument("--peer-after-timeout", action="store_true",
                   help="run omega even where ours timed out (by default it is not run there)")
    p.add_argument("--strategy-timeout", type=float, default=120.0,
                   help="extra time for the strategy after the verdict [s]")
    p.add_argument("--tlsf", action="store_true", help="also the expanded TLSF corpus")
    opts = p.parse_args(argv)
    results = Results("synthesis")
    for case, path, ref_verdict, ref_s in cases(bench_root(), opts.only, opts.tlsf):
        mine = run_limited(ours, path, opts, opts.timeout, 0 if opts.no_strategy else opts.strategy_timeout)
        if opts.no_peer:
            other = {"verdict": "skipped", "solve_s": "skipped"}
        elif mine["verdict"] == "TIMEOUT" and not opts.peer_after_timeout:
            other = {"verdict": "not run (ours timed out)", "solve_s": "not run"}
        else:
            other = run_limited(peer, path, opts, opts.peer_timeout)
        ref = {"slugs_verdict": ref_verdict, "slugs_s": ref_s}
        results.add(case, "verdict", mine["verdict"], "", peer="omega", peer_value=other["verdict"], **ref)
        results.add(case, "solve_s", _round(mine.get("solve_s")), "s", peer="omega",
                    peer_value=_round(other.get("solve_s")), cpu_s=_round(mine.get("cpu_s", "")),
                    total_s=_round(mine.get("total_s", "")), **ref)
        if "states" in mine or "strategy_s" in mine:
            results.add(case, "strategy_s", _round(mine.get("strategy_s")), "s")
            results.add(case, "states", mine.get("states", "unknown"), "states")
        print(f"{case}: {mine['verdict']} {_round(mine.get('solve_s'))} s (omega {other['verdict']} "
              f"{_round(other.get('solve_s'))}, slugs {ref_verdict} {ref_s}) strategy "
              f"{_round(mine.get('strategy_s', '-'))} states {mine.get('states', '-')}",
              file=sys.stderr, flush=True)
    results.write()


def _round(v):
    return round(v, 4) if isinstance(v, float) else v


if __name__ == "__main__":
    main()
