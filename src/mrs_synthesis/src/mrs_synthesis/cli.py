"""The `synthesize` command line, with ltlsynt's contract.

    synthesize FILE [-o DIR] [--realizability] [--init default|robotics]
               [--backend cudd|autoref] [--variable-order first_use|declared]
               [--json] [--symbolic] [--dot] [-P name=value ...]
               [--prefer auto|stay|low|rest] [--compact] [--no-minimize] [--map MAP]
               [--export-tlsf DIR] [--export-slugsin DIR]
               [--jobs N] [--verify] [--check-team] [--semantics sync|fastslow]
               [--analyze] [--recovery] [--cooperative] [--interesting-run]

For each robot (game) of FILE (.mrs, .tlsf, .slugsin, .structuredslugs) the first lines
printed are ``R1: REALIZABLE`` or ``R1: UNREALIZABLE``, in the file's order. Exit status 0
when every robot is realizable, 1 when one is not, 2 on an error (the error is printed,
positioned ``path:line:col`` for specification mistakes, without a traceback). Robots are
synthesized in parallel processes (fork; `--jobs`), unless every game is small
(`SMALL_GAME_VARIABLES`) and no `--jobs` is given: then in this process. On a terminal, runs longer than a
second report their fixpoint iterations on stderr.

`-o DIR` writes ``DIR/<robot>.automaton.json`` (`mrs_synthesis.automaton`), with
``--compact`` ``DIR/<robot>.automaton.npz`` (the same automaton as columns,
`mrs_synthesis.compact`), or with ``--symbolic`` ``DIR/<robot>.strategy.json`` (a BDD,
`strategy.bddfile`); ``--dot`` also
draws ``DIR/<robot>.dot`` and ``.png`` for small automata. ``--json`` prints, after the
verdict lines, one JSON object with each robot's times per phase [s], BDD sizes and
states. ``--verify`` checks every explicit automaton (read back from its file when one is
written) with `verify.verify_automaton` and prints the outcome on stderr; a failed check
is an error of this tool, so the exit status is then 2. For an unrealizable robot the
diagnosis (`diagnose.diagnose`: the reason, a minimal unrealizable core, a counter-run)
follows the verdict lines on stderr (not with ``--realizability``). ``--check-team`` (a
.mrs file) then prints the team check of `mrs_synthesis.team` and exits 1 when it fails.
The analyses of `mrs_synthesis.analysis` (on stderr too, none changes the exit status):
``--analyze`` (well-separation, needed assumptions, weakened safety assumptions,
vacuity; for an unrealizable robot a section of its diagnosis), ``--recovery``
(automata with recovery transitions, the file's ``recovery`` field), ``--cooperative``
(an unrealizable robot's cooperative strategy, ``DIR/<robot>.cooperative.automaton.json``,
and a run of it) and ``--interesting-run`` (a run of the strategy that meets every goal).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from .bdd.encoding import ORDERS
from .errors import MrsError, internal_error, report
from .inputs import load_games, parse_params
from .solver import INIT_SEMANTICS, solve

if TYPE_CHECKING:
    import multiprocessing.queues

    from .compact import AutomatonColumns
    from .game import Game
    from .solver import Solution
    from .strategy import SymbolicStrategy
    from .strategy.explicit import ExplicitGraph

Result = dict[str, Any]      # one robot's result: JSON-able (the --json output)

# Start-up: a run imports what its input needs (json, traceback, the .mrs/TLSF front ends,
# numpy for explicit strategies, diagnosis, team checks) when it needs it, nothing else.

# An explicit automaton beyond this many transitions is refused: the JSON form costs hundreds
# of bytes per transition in memory; the compact form (--compact) is written from the arrays,
# about 85 bytes per transition at the peak of the enumeration (genbuf_10: 26 million
# transitions, 2.3 GB), so its cap is the memory of a workstation, not the format.
MAX_TRANSITIONS = 50_000_000
MAX_COMPACT_TRANSITIONS = 150_000_000


class _Formatter(argparse.HelpFormatter):
    """argparse's formatter with the terminal width found without importing shutil
    (argparse builds a formatter for every option it adds; shutil costs start-up)."""

    def __init__(self, prog: str, **kw: Any) -> None:
        kw.setdefault("width", _columns() - 2)
        super().__init__(prog, **kw)


def _columns() -> int:
    try:
        return int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        pass
    try:
        return os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]  # caught
    except (AttributeError, ValueError, OSError):
        return 80


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="synthesize", description="GR(1) synthesis of one controller per robot.",
        formatter_class=_Formatter)
    p.add_argument("file", help="specification: .mrs, .tlsf, .slugsin or .structuredslugs")
    p.add_argument("-o", "--output", metavar="DIR", help="write DIR/<robot>.automaton.json")
    p.add_argument("--realizability", action="store_true", help="verdicts only, no strategies")
    p.add_argument("--semantics", choices=("sync", "fastslow"), default=None,
                   help="how a .mrs robot's motion is modelled: sync (the paper's: a move is one "
                   "step; the default) or fastslow (a commanded and a sensed region; the robot "
                   "reacts while it moves)")
    p.add_argument("--init", choices=INIT_SEMANTICS, default="default",
                   help="initial semantics (default: slugs' default; robotics: every initial state wins)")
    p.add_argument("--backend", choices=("cudd", "autoref"), default=None, help="BDD package (default cudd)")
    p.add_argument("--variable-order", choices=ORDERS, default=ORDERS[0],
                   help="initial BDD variable order: as the formulas first use the variables "
                   "(default) or as the file declares them")
    p.add_argument("--json", action="store_true", help="print statistics as JSON after the verdicts")
    p.add_argument("--symbolic", action="store_true", help="write the strategy as a BDD (.strategy.json)")
    p.add_argument("--dot", action="store_true", help="also draw small automata (.dot, .png)")
    p.add_argument("--prefer", choices=("auto", "stay", "low", "rest"), default="auto",
                   help="among winning moves: keep region and outputs (stay), set outputs false where "
                   "possible (low, as slugs), keep the region and set outputs false (rest); auto "
                   "(default): stay for .mrs robots, low for other games")
    p.add_argument("--compact", action="store_true",
                   help="write the automaton as DIR/<robot>.automaton.npz (columns) instead of JSON")
    p.add_argument("--no-minimize", action="store_true",
                   help="keep every reachable (state, goal) pair instead of merging equivalent states")
    p.add_argument("-P", dest="params", action="append", metavar="NAME=VALUE", help="TLSF parameter")
    p.add_argument("--map", dest="map_path", help="map for a .mrs file (overrides its `map`)")
    p.add_argument("--export-tlsf", metavar="DIR", help="write each robot's game as TLSF")
    p.add_argument("--export-slugsin", metavar="DIR", help="write each robot's game as slugsin")
    p.add_argument("--jobs", type=int, default=None, help="parallel processes (default: cores)")
    p.add_argument("--verify", action="store_true",
                   help="check each automaton against its game independently (mrs_synthesis.verify); "
                   "a failed check exits 2")
    p.add_argument("--check-team", action="store_true",
                   help="after the verdicts, check the robots' assumptions about each other "
                   "(.mrs only; exit 1 when the check fails)")
    p.add_argument("--analyze", action="store_true",
                   help="per robot: well-separation, needed assumptions, weakened safety "
                   "assumptions (unrealizable robots), vacuity (mrs_synthesis.analysis)")
    p.add_argument("--recovery", action="store_true",
                   help="add recovery transitions for inputs that break a safety assumption "
                   "(the automaton's `recovery` field)")
    p.add_argument("--cooperative", action="store_true",
                   help="for an unrealizable robot, a strategy that cooperates with the environment "
                   "(DIR/<robot>.cooperative.automaton.json) and a run of it")
    p.add_argument("--interesting-run", action="store_true",
                   help="print a short run of the strategy that meets every goal")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["synthesize"]:          # `python -m mrs_synthesis synthesize FILE`
        argv = argv[1:]
    elif argv[:1] == ["new"]:               # `python -m mrs_synthesis new DIR`
        from .scaffold import main as new_main
        return new_main(argv[1:])
    args = build_parser().parse_args(argv)
    try:
        if args.check_team and not args.file.endswith(".mrs"):
            raise MrsError(f"{args.file}: --check-team needs a .mrs specification (a team of robots)")
        t0 = time.perf_counter()
        games = load_games(args.file, parse_params(args.params), args.map_path, args.semantics)
        parse_s = time.perf_counter() - t0
        export_games(games, args)
        if args.output:
            os.makedirs(args.output, exist_ok=True)
        results = run_all(games, args)
    except MrsError as exc:
        print(_error_text(exc), file=sys.stderr)
        return 2
    except Exception as exc:            # a bug: exit 2 (an error of this tool), not 1 (a verdict)
        print(internal_error(exc, f"reading {args.file}"), file=sys.stderr)
        return 2
    failed = [r for r in results if "error" in r]
    for r in results:
        if "error" in r:
            print(r["error"], file=sys.stderr)
        else:
            print(f"{r['robot']}: {'REALIZABLE' if r['realizable'] else 'UNREALIZABLE'}")
        for w in r.get("warnings", []):
            print(f"{r['robot']}: warning: {w}", file=sys.stderr)
        for note in r.get("notes", []):
            print(f"{r['robot']}: {note}", file=sys.stderr)
    sys.stdout.flush()
    for r in results:
        for key in ("diagnosis", "analysis"):
            if key in r:
                print(r[key], file=sys.stderr)
        if "verify" in r:
            print(r["verify"]["text"], file=sys.stderr)
        for key in ("interesting_run", "cooperative"):
            if key in r:
                print(r[key], file=sys.stderr)
    if args.json:
        import json
        print(json.dumps({"file": args.file, "parse_s": round(parse_s, 4), "robots": results}, indent=1))
    if failed or any(not r["verify"]["ok"] for r in results if "verify" in r):
        return 2
    if args.check_team and all(r["realizable"] for r in results):
        try:
            return check_team_lines(args, results)
        except MrsError as exc:
            print(_error_text(exc), file=sys.stderr)
            return 2
        except Exception as exc:
            print(internal_error(exc, "checking the team"), file=sys.stderr)
            return 2
    return 0 if all(r["realizable"] for r in results) else 1


def check_team_lines(args: argparse.Namespace, results: list[Result]) -> int:
    """--check-team: print the team report (docs/team.md "Team checks"); 0 when it passes, 1 not."""
    from .team import check_team
    files = {r["robot"]: f for r in results for f in r.get("files", ())
             if f.endswith(".automaton.json")}
    from .spec import load_mrs
    spec = load_mrs(args.file, args.map_path, args.semantics or "sync")
    report = check_team(spec, files or None, init=args.init)
    print(report)
    return 0 if report.ok else 1


def _error_text(exc: BaseException) -> str:
    """Every error of `exc`, and the count line after a specification's (`errors.report`)."""
    return report(exc)


def export_games(games: list[Game], args: argparse.Namespace) -> None:
    """--export-tlsf / --export-slugsin: write every game with `mrs_synthesis.export.export_games`."""
    for directory, fmt in ((args.export_tlsf, "tlsf"), (args.export_slugsin, "slugsin")):
        if directory:
            from .export import export_games as write_games
            write_games(games, directory, fmt)


# --- one robot ------------------------------------------------------------------------------

def run_game(game: Game, args: argparse.Namespace) -> Result:
    """Solve one game and write what was asked; returns a JSON-able result dict."""
    result = {"robot": game.name, "init": args.init, "warnings": []}
    progress = _progress_printer(game.name) if sys.stderr.isatty() else None
    solution = solve(game, init=args.init, backend=args.backend, early=args.realizability,
                     progress=progress, order=args.variable_order)
    st = solution.stats
    result.update({"realizable": solution.realizable, "backend": st["backend"],
                   "times": {"encode_s": st["encode_s"], "solve_s": st["solve_s"]},
                   "iterations": {k: st[k] for k in ("passes", "rings", "x_iterations", "cox")},
                   "bdd": {"winning_nodes": st["winning_nodes"], "parts_nodes": st["parts_nodes"],
                           **st["bdd"]},
                   "files": []})
    if solution.realizable and not args.realizability:
        _strategy_outputs(solution, args, result)
    elif not solution.realizable and not args.realizability:
        from .diagnose import diagnose
        t0 = time.perf_counter()
        result["diagnosis"] = str(diagnose(game, init=args.init, analyze=getattr(args, "analyze", False)))
        result["times"]["diagnose_s"] = time.perf_counter() - t0
    if solution.realizable and getattr(args, "analyze", False):
        _analysis_outputs(game, solution, args, result)
    if not solution.realizable and (getattr(args, "cooperative", False)
                                    or getattr(args, "interesting_run", False)):
        _cooperative_outputs(solution, args, result)
    return result


# --- the analyses (mrs_synthesis.analysis) -----------------------------------------------------

def _analysis_outputs(game: Game, solution: Solution, args: argparse.Namespace, result: Result) -> None:
    """--analyze for a realizable robot (an unrealizable one's is part of its diagnosis)."""
    from .analysis import analyze
    t0 = time.perf_counter()
    analysis = analyze(game, init=args.init, solution=solution if solution.complete else None)
    result["analysis"] = "\n".join(analysis.lines(game))
    result["analysis_summary"] = analysis.summary()
    result["times"]["analyze_s"] = time.perf_counter() - t0


def _cooperative_outputs(solution: Solution, args: argparse.Namespace, result: Result) -> None:
    """--cooperative (or --interesting-run) for an unrealizable robot: the cooperative
    strategy's run, and its automaton (written with -o and --cooperative)."""
    from .analysis.cooperative import cooperative_automaton
    from .analysis.interesting import interesting_run
    from .automaton import write_automaton
    name = solution.game.name
    t0 = time.perf_counter()
    stats: dict[str, Any] = {}
    automaton, graph = cooperative_automaton(solution.symbolic, init=args.init, prefer=args.prefer,
                                             stats=stats)
    where = ""
    if args.output and getattr(args, "cooperative", False):
        path = os.path.join(args.output, f"{name}.cooperative.automaton.json")
        write_automaton(automaton, path)
        result["files"].append(path)
        where = f", written to {path}"
    run = interesting_run(solution.game, graph)
    lines = [f"{name}: cooperative strategy (if the environment helps; not a winning strategy): "
             f"{stats['states']} states, {stats['transitions']} transitions{where}"]
    if run is None:
        lines.append("  no run of it meets every goal and every justice assumption: even an environment "
                     "that helps cannot let the robot meet them all (see --analyze, vacuity)")
    else:
        lines.append("  a run in which the environment helps and every goal and justice assumption is "
                     "met ([state k]: the automaton's state):")
        lines += ["    " + line for line in run.lines(solution.game)]
    result["cooperative"] = "\n".join(lines)
    result["times"]["cooperative_s"] = time.perf_counter() - t0


def _explicit_analyses(strategy: SymbolicStrategy, graph: ExplicitGraph, automaton: dict[str, Any],
                       args: argparse.Namespace, result: Result) -> None:
    """--recovery (the automaton's `recovery` list) and --interesting-run of a strategy."""
    if getattr(args, "recovery", False):
        from .analysis.recovery import recovery_entries
        automaton["recovery"] = recovery_entries(strategy, graph, automaton)  # type: ignore[arg-type]  # a RecoveringStrategy
        result["recovery"] = len(automaton["recovery"])
    if getattr(args, "interesting_run", False):
        t0 = time.perf_counter()
        result["interesting_run"] = _interesting_lines(strategy.sg.game, graph)
        result["times"]["interesting_run_s"] = time.perf_counter() - t0


def _interesting_lines(game: Game, graph: ExplicitGraph) -> str:
    from .analysis.interesting import interesting_run
    run = interesting_run(game, graph)
    if run is None:
        return (f"{game.name}: no run of the strategy meets every goal and every justice assumption: "
                "in every run the environment breaks an assumption (see --analyze, well-separation)")
    lines = [f"{game.name}: interesting run (the environment keeps every assumption and the robot "
             "meets every goal; [state k]: the automaton's state):"]
    return "\n".join(lines + ["  " + line for line in run.lines(game)])


def _strategy_outputs(solution: Solution, args: argparse.Namespace, result: Result) -> None:
    """The strategy of a realizable robot: symbolic file, explicit automaton, checks, drawing."""
    from .strategy import SymbolicStrategy
    t0 = time.perf_counter()
    if getattr(args, "recovery", False):
        from .analysis.recovery import RecoveringStrategy
        strategy: SymbolicStrategy = RecoveringStrategy(solution, prefer=args.prefer)
    else:
        strategy = SymbolicStrategy(solution, prefer=args.prefer)
    strategy.compute_reachable()
    result["times"]["strategy_symbolic_s"] = time.perf_counter() - t0
    if args.symbolic:
        _symbolic_file(strategy, args, result)
        if not args.dot:
            return
    compact = getattr(args, "compact", False)
    recovery = getattr(args, "recovery", False)
    # recovery entries name states of the enumerated strategy: it is not minimized then
    minimal = not (getattr(args, "no_minimize", False) or recovery)
    columns, graph = _explicit_columns(strategy, compact, minimal, result)
    states = len(graph)
    automaton: dict[str, Any] | None = None
    path: str | None = None
    if recovery or getattr(args, "interesting_run", False):
        automaton = _as_dict(columns)
        _explicit_analyses(strategy, graph, automaton, args, result)
    if args.output and not args.symbolic:
        from .automaton import automaton_path, write_automaton
        t2 = time.perf_counter()
        path = automaton_path(args.output, solution.game.name, compact=compact)
        if automaton is None and not compact:
            automaton = _as_dict(columns)
        write_automaton(columns if automaton is None else automaton, path)
        result["times"]["write_s"] = time.perf_counter() - t2
        result["files"].append(path)
    if getattr(args, "verify", False) and not args.symbolic:
        _verify(solution, automaton or _as_dict(columns), path, result)
    if args.dot:
        from .strategy.dot import MAX_STATES, write_dot
        if states > MAX_STATES:
            result["warnings"].append(f"{states} states are too many to draw (--dot draws at most "
                                      f"{MAX_STATES})")
            return
        base = os.path.join(args.output or ".", solution.game.name)
        written = write_dot(automaton or _as_dict(columns), base + ".dot", base + ".png")
        result["files"] += written
        if not args.output:         # the current folder was not asked for: say what is there
            result["notes"] = result.get("notes", []) + [
                f"--dot without -o wrote {' and '.join(written)} into the current folder "
                f"({os.getcwd()})"]


def _as_dict(columns: AutomatonColumns) -> dict[str, Any]:
    from .strategy.explicit import columns_dict
    return columns_dict(columns)


def _symbolic_file(strategy: SymbolicStrategy, args: argparse.Namespace, result: Result) -> None:
    """--symbolic: the strategy as a BDD file, DIR/<robot>.strategy.json."""
    from .strategy.bddfile import write_bdd_file
    for flag, what in (("verify", "--verify checks"), ("recovery", "--recovery lists recovery "
                       "transitions in"), ("interesting_run", "--interesting-run finds runs of")):
        if getattr(args, flag, False):
            result["warnings"].append(f"{what} explicit automata, not --symbolic strategies")
    result["states"] = strategy.state_count()
    if args.output:
        path = os.path.join(args.output, f"{strategy.sg.game.name}.strategy.json")
        write_bdd_file(strategy, path)
        result["files"].append(path)


def _explicit_columns(strategy: SymbolicStrategy, compact: bool, minimal: bool,
                      result: Result) -> tuple[AutomatonColumns, ExplicitGraph]:
    """The explicit automaton (minimized when `minimal`) as columns, and its `ExplicitGraph`."""
    from .strategy import automaton_columns, explicit_graph, minimize
    name = strategy.sg.game.name
    t1 = time.perf_counter()
    transitions = strategy.transition_count()
    cap = MAX_COMPACT_TRANSITIONS if compact else MAX_TRANSITIONS
    if transitions > cap:
        hint = "write it as a BDD with --symbolic" if compact else \
            "write the compact form with --compact, or a BDD with --symbolic"
        raise MrsError(f"{name}: the automaton would have {transitions} transitions (at most {cap} are "
                       f"listed{'' if compact else ' in JSON'}); {hint}")
    graph = explicit_graph(strategy)
    result["reachable_states"] = len(graph)
    if minimal:
        graph = minimize(graph)
    columns = automaton_columns(graph, strategy.sg.game)
    result["times"]["strategy_explicit_s"] = time.perf_counter() - t1
    result.update({"states": len(graph), "transitions": graph.transitions()})
    return columns, graph


def _verify(solution: Solution, automaton: dict[str, Any], path: str | None, result: Result) -> None:
    """--verify: check the automaton (read back from `path` when written) independently."""
    from .automaton import read_automaton
    from .verify import verify_automaton
    t0 = time.perf_counter()
    if path is not None:
        automaton = read_automaton(path)
    report = verify_automaton(solution.game, automaton, init=solution.init)
    result["times"]["verify_s"] = time.perf_counter() - t0
    result["verify"] = {"ok": report.ok, "text": str(report)}


def _progress_printer(robot: str) -> Callable[[str], None]:
    start = time.perf_counter()
    last = [start]

    def report(text: str) -> None:
        now = time.perf_counter()
        if now - start >= 1.0 and now - last[0] >= 1.0:
            last[0] = now
            print(f"[{robot} {now - start:6.1f}s] {text}", file=sys.stderr, flush=True)

    return report


def _safe_run(game: Game, args: argparse.Namespace) -> Result:
    try:
        return run_game(game, args)
    except MrsError as exc:
        return {"robot": game.name, "error": _error_text(exc)}
    except Exception as exc:    # a bug: report it, keep the other robots
        return {"robot": game.name, "error": internal_error(exc, f"synthesizing robot {game.name}")}


# --- all robots, in parallel processes --------------------------------------------------------

def run_all(games: list[Game], args: argparse.Namespace) -> list[Result]:
    """Results of `run_game` for every game, in order; forked processes when several."""
    jobs = args.jobs or os.cpu_count() or 1
    if args.jobs is None and all(_small(g) for g in games):
        jobs = 1                    # solved in milliseconds: a process each costs more
    if len(games) == 1 or jobs <= 1 or not hasattr(os, "fork"):
        return [_safe_run(g, args) for g in games]
    import multiprocessing

    # what every child needs is imported once here, before the fork, not once per child
    from .bdd import BACKENDS, default_backend, import_dd
    if (args.backend or default_backend()) in BACKENDS:
        import_dd(args.backend or default_backend())
    if not args.realizability:
        from . import strategy  # noqa: F401 (numpy and the strategy code)
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    results: list[Any] = [None] * len(games)     # each set below
    running: dict[int, Any] = {}
    pending = list(range(len(games)))
    while pending or running:
        while pending and len(running) < jobs:
            i = pending.pop(0)
            proc = ctx.Process(target=_child, args=(queue, i, games[i], args), daemon=True)
            proc.start()
            running[i] = proc
        i, result = queue.get()
        results[i] = result
        running.pop(i).join()
    return results


SMALL_GAME_VARIABLES = 16    # inputs and outputs of a game solved in milliseconds


def _small(game: Game) -> bool:
    """Whether `game` is too small to be worth a process of its own (fig2's robots have 2
    and 3 variables; the home-service robots 14 to 30)."""
    return len(game.inputs) + len(game.outputs) <= SMALL_GAME_VARIABLES


def _child(queue: multiprocessing.queues.Queue[tuple[int, Result]], i: int, game: Game,
           args: argparse.Namespace) -> None:
    queue.put((i, _safe_run(game, args)))
