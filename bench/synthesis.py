"""Synthesis benchmark: our GR(1) solver beside slugs and omega on every game of ../shared/bench/gr1.

    SLUGS=/path/to/slugs bench/run synthesis [--only genbuf] [--timeout 120]
        [--peer-timeout 120] [--no-strategy] [--max-transitions 20000000] [--no-peer]
        [--slugs PATH] [--slugs-timeout S] [--slugs-all] [--slugs-strategy] [--tlsf] [--decided]

For each file (`case` = its path under ../shared/bench), in this order, one after the other:

1. ours as a user runs it: ``python -m mrs_synthesis synthesize FILE --realizability
   --json`` in a fresh process (its bytecode compiled first, as an install leaves it);
   `wall_s` is that process's wall time (interpreter, imports, parsing, encoding,
   solving), beside slugs' as `peer`/`peer_value` with their `ratio`;
   the phases `parse_s`, `encode_s`, `solve_s` come from its ``--json`` and `start_s` is
   the rest (interpreter, imports, output).
2. slugs, when a binary is given (``--slugs PATH`` or ``$SLUGS``): ``slugs FILE`` (which
   checks realizability only) timed the same way in the same run. Without a binary the
   manifest's verdict and time are quoted (`slugs_source` says which). By default slugs
   runs only where the manifest says it decides (``--slugs-all``: everywhere).
   ``--slugs-strategy`` also runs ``slugs --explicitStrategy --jsonOutput`` and counts its
   states (`slugs_states`).
3. omega (`omega.games.gr1` on the same encoding, a fresh manager built the same way),
   forked from this process, beside our `solve_s` measured the same way.
4. for realizable games, the explicit strategy as ``synthesize`` builds it by default
   (forked): `strategy_s` (symbolic strategy, reachability, enumeration, minimization and
   the automaton's columns), `states` (minimized), `reachable_states` (before minimizing),
   and `states_low`, the reachable states with ``--prefer low`` (slugs' preference: slugs'
   own count).

A timeout is recorded as the verdict ``TIMEOUT``. Strategies with more than
`--max-transitions` transitions are counted (states) but not listed (``strategy_s`` then is
``skipped``). omega cannot read justice that uses next values: its cells say ``n/a`` there.
At the end, one line per case: ours and slugs' wall seconds and their ratio.

`--tlsf` adds the expanded SYNTCOMP TLSF instances of ../shared/bench/tlsf, with SYNTCOMP's
expected status as `slugs_verdict`. Timings are wall seconds on whatever else the machine
runs; compare ratios of one run.
"""

import argparse
import compileall
import csv
import json
import multiprocessing
import os
import resource
import subprocess
import sys
import tempfile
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
from mrs_synthesis.strategy import SymbolicStrategy, automaton_columns, explicit_graph, minimize  # noqa: E402

PHASES = ("start_s", "parse_s", "encode_s", "solve_s")


def bench_root():
    env = os.environ.get("MRS_BENCH_DIR")
    if env:
        return Path(env)
    for parent in Path(__file__).resolve().parents:
        candidate = parent / "shared" / "bench"
        if (candidate / "gr1" / "manifest.csv").is_file():
            return candidate
    raise SystemExit("bench/synthesis: ../shared/bench not found (set MRS_BENCH_DIR)")


def cases(root, only, tlsf, decided=False):
    """(case name, path, reference verdict, reference seconds or None) for each file.

    `decided`: only the files the manifest records a slugs verdict for.
    """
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
    out = [c for c in out if not only or any(o in c[0] for o in only)]
    return [c for c in out if not decided or c[2] != "TIMEOUT"]


# --- processes timed from outside: our CLI and slugs ------------------------------------------

def timed_process(cmd, timeout, env=None):
    """(wall seconds, completed process or None on timeout) of running `cmd`.

    The process's CPU seconds (user + system, from the children's resource usage) are
    left in ``proc.cpu_s``: on a loaded machine they vary much less than wall seconds.
    """
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return time.perf_counter() - t0, None
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc.cpu_s = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, proc


def ours_cli(path, timeout, src=None):
    """Our verdict, process wall time and phases, as ``synthesize --realizability --json``.

    `src`: a directory holding another version of the `mrs_synthesis` package (``--base``),
    put first on the child's PYTHONPATH.
    """
    cmd = [sys.executable, "-m", "mrs_synthesis", "synthesize", str(path), "--realizability", "--json"]
    env = None
    if src is not None:
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(src), os.environ.get("PYTHONPATH", "")]))
    wall, proc = timed_process(cmd, timeout, env)
    if proc is None:
        return {"verdict": "TIMEOUT", "wall_s": "timeout"}
    lines = proc.stdout.splitlines()
    if proc.returncode not in (0, 1) or not lines:
        return {"verdict": f"ERROR (exit {proc.returncode}): {proc.stderr.strip()[-160:]}", "wall_s": "n/a"}
    verdict = lines[0].rsplit(": ", 1)[-1]
    report = json.loads("\n".join(lines[1:]))
    robot = report["robots"][0]
    phases = {"parse_s": report["parse_s"], "encode_s": robot["times"]["encode_s"],
              "solve_s": robot["times"]["solve_s"]}
    return {"verdict": verdict, "wall_s": wall, "cpu_s": proc.cpu_s, "start_s": wall - sum(phases.values()),
            **phases}


def compile_package(src):
    """Write the bytecode of the `mrs_synthesis` package under `src` (a directory).

    Python reads `__pycache__` even where ``PYTHONDONTWRITEBYTECODE`` (set on some
    machines, this one included) stops it from writing there, so without this every timed
    run would compile our modules from source again (15-20 ms, more under load): a cost an
    install, or any earlier ordinary run, does not have.
    """
    compileall.compile_dir(str(src), quiet=1)


def base_tree(rev):
    """A temporary directory holding `mrs_synthesis` as of git revision `rev` (``--base``)."""
    root = Path(__file__).resolve().parents[1]
    tmp = Path(tempfile.mkdtemp(prefix="bench-base-"))
    archive = subprocess.run(["git", "-C", str(root), "archive", rev, "src/mrs_synthesis/src"],
                             capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(tmp)], input=archive, check=True)
    return tmp / "src" / "mrs_synthesis" / "src"


def fastest(runs):
    """Of repeated runs of one command, the one with the least wall time (load only adds)."""
    timed = [r for r in runs if isinstance(r["wall_s"], float)]
    return min(timed, key=lambda r: r["wall_s"]) if timed else runs[0]


def slugs_verdict(proc):
    text = proc.stdout + proc.stderr
    if "Specification is realizable" in text:
        return "REALIZABLE"
    if "Specification is unrealizable" in text:
        return "UNREALIZABLE"
    return f"ERROR (exit {proc.returncode}): {text.strip()[-160:]}"


def slugs_run(slugs, path, timeout):
    """slugs' verdict and wall time on `path` (``slugs FILE``: realizability only)."""
    wall, proc = timed_process([slugs, str(path)], timeout)
    if proc is None:
        return {"verdict": "TIMEOUT", "wall_s": "timeout"}
    return {"verdict": slugs_verdict(proc), "wall_s": wall, "cpu_s": proc.cpu_s}


def slugs_states(slugs, path, timeout):
    """The number of states of slugs' explicit strategy (``--explicitStrategy --jsonOutput``)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "strategy.json")
        wall, proc = timed_process([slugs, "--explicitStrategy", "--jsonOutput", str(path), out], timeout)
        if proc is None:
            return "timeout", wall
        if not os.path.isfile(out):
            return "n/a", wall
        with open(out) as f:
            return len(json.load(f)["nodes"]), wall


# --- work done in a forked child process ---------------------------------------------------------

def ours_child(path, opts, send):
    """Solve (`send` the verdict and times), then the explicit strategy and `--prefer low`'s size."""
    game = load_games(str(path))[0]
    solution = solve(game)
    send({"verdict": "REALIZABLE" if solution.realizable else "UNREALIZABLE",
          "solve_s": solution.stats["solve_s"], "encode_s": solution.stats["encode_s"]})
    if not solution.realizable or opts.no_strategy:
        return
    t1 = time.perf_counter()
    strategy = SymbolicStrategy(solution)
    r = {"states": strategy.state_count(), "strategy_s": "skipped"}
    if strategy.transition_count() <= opts.max_transitions:
        graph = explicit_graph(strategy)
        r["reachable_states"] = len(graph)
        graph = minimize(graph)
        automaton_columns(graph, game)
        r.update(strategy_s=time.perf_counter() - t1, states=len(graph), transitions=graph.transitions())
    send(r)
    send({"states_low": SymbolicStrategy(solution, prefer="low").state_count()})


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
    return result


# --- one case -----------------------------------------------------------------------------------

def side_by_side(path, ref_verdict, ref_s, opts):
    """Ours, slugs' (run or quoted) and the base revision's runs of `path`, alternating.

    With ``--repeat N`` a file whose first runs all took under ``--repeat-below`` seconds
    is run N times each, in turn, and each keeps its fastest run.
    """
    run_slugs = opts.slugs and (opts.slugs_all or ref_verdict != "TIMEOUT")
    runs = {"ours": [], "slugs": [], "base": []}
    for _ in range(max(1, opts.repeat)):
        runs["ours"].append(ours_cli(path, opts.timeout))
        if opts.base_src is not None:
            runs["base"].append(ours_cli(path, opts.timeout, opts.base_src))
        if run_slugs:
            runs["slugs"].append(slugs_run(opts.slugs, path, opts.slugs_timeout or opts.timeout))
        last = [r[-1]["wall_s"] for r in runs.values() if r]
        if not all(isinstance(w, float) and w < opts.repeat_below for w in last):
            break
    mine = fastest(runs["ours"])
    base = fastest(runs["base"]) if runs["base"] else None
    if run_slugs:
        theirs = dict(fastest(runs["slugs"]), source="run")
    else:
        theirs = {"verdict": ref_verdict, "wall_s": ref_s, "source": "manifest"}
    return mine, theirs, base


def run_case(case, path, ref_verdict, ref_s, opts, results):
    """Run ours, slugs, omega and the strategy on one file; add the rows; the summary line."""
    mine, theirs, base = side_by_side(path, ref_verdict, ref_s, opts)
    ratio = _ratio(mine["wall_s"], theirs["wall_s"])
    cpu_ratio = _ratio(mine.get("cpu_s"), theirs.get("cpu_s"))
    ref = {"slugs_verdict": theirs["verdict"], "slugs_source": theirs["source"]}
    results.add(case, "verdict", mine["verdict"], "", peer="slugs", peer_value=theirs["verdict"],
                manifest_verdict=ref_verdict)
    results.add(case, "wall_s", _round(mine["wall_s"]), "s", peer="slugs",
                peer_value=_round(theirs["wall_s"]), ratio=ratio, slugs_source=theirs["source"],
                cpu_s=_round(mine.get("cpu_s")), slugs_cpu_s=_round(theirs.get("cpu_s")), cpu_ratio=cpu_ratio,
                **{k: _round(mine[k]) for k in PHASES if k in mine})
    if base is not None:
        results.add(case, "base_wall_s", _round(base["wall_s"]), "s", peer="slugs",
                    peer_value=_round(theirs["wall_s"]), ratio=_ratio(base["wall_s"], theirs["wall_s"]),
                    cpu_s=_round(base.get("cpu_s")),
                    base_verdict=base["verdict"], revision=opts.base,
                    **{k: _round(base[k]) for k in PHASES if k in base})
    strategy = {}
    if mine["verdict"] != "TIMEOUT":
        strategy = run_limited(ours_child, path, opts, opts.timeout, opts.strategy_timeout)
        other = ({"verdict": "skipped", "solve_s": "skipped"} if opts.no_peer
                 else run_limited(peer, path, opts, opts.peer_timeout))
        results.add(case, "solve_s", _round(strategy.get("solve_s")), "s", peer="omega",
                    peer_value=_round(other.get("solve_s")), omega_verdict=other["verdict"], **ref)
    if strategy.get("verdict") == "REALIZABLE" and not opts.no_strategy:
        for metric, unit in (("strategy_s", "s"), ("states", "states"), ("reachable_states", "states"),
                             ("states_low", "states")):
            results.add(case, metric, _round(strategy.get(metric, "timeout")), unit)
        if opts.slugs and opts.slugs_strategy:
            count, wall = slugs_states(opts.slugs, path, opts.strategy_timeout)
            results.add(case, "slugs_states", count, "states", slugs_strategy_s=_round(wall))
            strategy["slugs_states"] = count
    print(f"{case}: {mine['verdict']} {_round(mine['wall_s'])} s (slugs [{theirs['source']}] "
          f"{theirs['verdict']} {_round(theirs['wall_s'])}, ratio {ratio}, cpu ratio {cpu_ratio}) states "
          f"{strategy.get('states', '-')} low {strategy.get('states_low', '-')} slugs "
          f"{strategy.get('slugs_states', '-')}", file=sys.stderr, flush=True)
    return case, mine, theirs, ratio, base


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench/run synthesis", description=__doc__.split("\n\n")[0])
    p.add_argument("--only", action="append", help="only cases whose path contains this (repeatable)")
    p.add_argument("--timeout", type=float, default=120.0, help="per file, ours and slugs [s]")
    p.add_argument("--peer-timeout", type=float, default=120.0, help="per file, omega [s]")
    p.add_argument("--no-strategy", action="store_true", help="verdicts and solve times only")
    p.add_argument("--max-transitions", type=int, default=20_000_000,
                   help="list explicit strategies up to this many transitions")
    p.add_argument("--no-peer", action="store_true", help="skip omega")
    p.add_argument("--strategy-timeout", type=float, default=120.0,
                   help="extra time for the strategy after the verdict [s]")
    p.add_argument("--slugs", default=os.environ.get("SLUGS") or None,
                   help="a slugs binary to run beside ours (default: $SLUGS; none: quote the manifest)")
    p.add_argument("--slugs-timeout", type=float, default=None,
                   help="per file, slugs [s] (default: --timeout)")
    p.add_argument("--slugs-all", action="store_true",
                   help="run slugs also where the manifest records a timeout")
    p.add_argument("--slugs-strategy", action="store_true",
                   help="also count the states of slugs' explicit strategy")
    p.add_argument("--repeat", type=int, default=1,
                   help="run ours/base/slugs this many times in turn and keep the fastest of each")
    p.add_argument("--repeat-below", type=float, default=10.0,
                   help="repeat only files whose runs take less than this [s]")
    p.add_argument("--base", metavar="REV",
                   help="also time the mrs_synthesis of git revision REV (e.g. main) in the same run")
    p.add_argument("--tlsf", action="store_true", help="also the expanded TLSF corpus")
    p.add_argument("--decided", action="store_true",
                   help="only the files slugs decides according to the manifest")
    opts = p.parse_args(argv)
    opts.base_src = base_tree(opts.base) if opts.base else None
    compile_package(Path(solve.__code__.co_filename).resolve().parents[1])
    if opts.base_src is not None:
        compile_package(opts.base_src / "mrs_synthesis")
    if opts.slugs and not os.access(opts.slugs, os.X_OK):
        raise SystemExit(f"bench/synthesis: slugs binary {opts.slugs} is not executable")
    results = Results("synthesis")
    summary = [run_case(*c, opts, results) for c in cases(bench_root(), opts.only, opts.tlsf, opts.decided)]
    results.write()
    print("\ncase  ours_wall_s  slugs_wall_s  ratio" + ("  base_wall_s" if opts.base else ""))
    for case, mine, theirs, ratio, base in summary:
        extra = f"  {_round(base['wall_s'])}" if base is not None else ""
        print(f"{case}  {_round(mine['wall_s'])}  {_round(theirs['wall_s'])} ({theirs['source']})  "
              f"{ratio}{extra}")


def _ratio(a, b):
    return round(a / b, 3) if isinstance(a, float) and isinstance(b, float) and b > 0 else "n/a"


def _round(v):
    return round(v, 4) if isinstance(v, float) else v


if __name__ == "__main__":
    main()
