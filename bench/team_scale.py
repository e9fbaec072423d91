"""Benchmark: the team check by sub-teams with BDDs past the limit (the default) against the
explicit product of each robot's cone of influence (`subteams=False`, the method before
issue 16, part 5), in one run.

Cases `SPEC,SEMANTICS,METHOD` for the home-service, office and office6 teams under both
semantics (robotics initial semantics, automata synthesized first and not timed), METHOD
``cones`` or ``subteams``; and `ringN,sync,METHOD` for a generated ring of N robots, each
reading its neighbour's `t` (N = 3, 6, 10, 20; the cones method only up to `--ring-cones`
robots, default 6, since each cone is the whole ring). Metrics: `states` (team states of
every product, explicit or BDD), `products`, `largest` (robots of the largest product),
`symbolic` (products checked with BDDs), `check_s`, `verdict` (1 OK, 0 FAILED, -1
incomplete) and `findings`.

Run: bench/run team_scale [--quick] [--ring-cones N]  (--quick: no office6, rings up to 10)
"""

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import Results  # noqa: E402

from mrs_synthesis.solver import solve  # noqa: E402
from mrs_synthesis.spec import load_mrs, loads_mrs  # noqa: E402
from mrs_synthesis.strategy import explicit_strategy  # noqa: E402
from mrs_synthesis.team import check_team  # noqa: E402

SPECS = ["specs/home_service.mrs", "specs/office.mrs", "specs/office6.mrs"]
RINGS = [3, 6, 10, 20]


def ring(n):
    """N robots in a ring: R{i} reads R{i-1}.t, assumes it falls again and again, and keeps
    its own t for one step at a time."""
    return "".join(
        f"main R{i} {{ env {{ R{(i - 1) % n}.t; }} sys {{ t; }} asm {{ GF !R{(i - 1) % n}.t; }} "
        f"gar {{ !t; GF t; G(t -> X !t); }} }}\n" for i in range(n))


def measure(results, case, spec, automata, subteams):
    t0 = time.perf_counter()
    report = check_team(spec, automata, subteams=subteams)
    seconds = time.perf_counter() - t0
    verdict = 1 if report.ok else (0 if report.findings else -1)
    results.add(case, "states", sum(p.states for p in report.products), "team states")
    results.add(case, "products", len(report.products), "products")
    results.add(case, "largest", max(len(p.robots) for p in report.products), "robots")
    results.add(case, "symbolic", sum(p.method == "symbolic" for p in report.products),
                "products")
    results.add(case, "check_s", round(seconds, 3), "s")
    results.add(case, "verdict", verdict, "1 ok, 0 failed, -1 incomplete")
    results.add(case, "findings", len(report.findings), "findings")
    print(f"{case}: {report.lines()[-1]} ({seconds:.1f} s)", flush=True)


def main(argv):
    quick = "--quick" in argv
    ring_cones = int(argv[argv.index("--ring-cones") + 1]) if "--ring-cones" in argv else 6
    results = Results("team_scale")
    for path in SPECS[:2] if quick else SPECS:
        for semantics in ("sync", "fastslow"):
            spec = load_mrs(path, semantics=semantics)
            automata = {r.name: explicit_strategy(solve(r.game, init="robotics"))
                        for r in spec.robots}
            for subteams in (False, True):
                case = f"{Path(path).stem},{semantics},{'subteams' if subteams else 'cones'}"
                measure(results, case, spec, automata, subteams)
    for n in RINGS[:3] if quick else RINGS:
        spec = loads_mrs(ring(n), f"ring{n}.mrs")
        automata = {r.name: explicit_strategy(solve(r.game, init="robotics")) for r in spec.robots}
        for subteams in (False, True):
            if subteams or n <= ring_cones:
                measure(results, f"ring{n},sync,{'subteams' if subteams else 'cones'}", spec,
                        automata, subteams)
    results.write()


if __name__ == "__main__":
    main(sys.argv[1:])
