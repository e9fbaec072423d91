"""Benchmark: the team check (docs/team.md "Team checks") on the specs' teams.

For each team (robotics initial semantics, automata synthesized first and not timed):
the team states and steps explored and the check's time [s], once per cone of influence
(the default) and once on the whole team's product (`cones=False`, cut at `--limit`
team states). Rows: case `SPEC,cones` and `SPEC,whole`, metrics `robots` (of the largest
product), `states`, `steps`, `check_s`, `ok` (1 when the check passed, -1 when the
product was cut). The automata's state counts come as case `SPEC,ROBOT`, metric
`automaton_states`.

Run: bench/run team [--limit N]
"""

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import Results  # noqa: E402

from mrs_synthesis.solver import solve  # noqa: E402
from mrs_synthesis.spec import load_mrs  # noqa: E402
from mrs_synthesis.strategy import explicit_strategy  # noqa: E402
from mrs_synthesis.team import check_team  # noqa: E402

SPECS = ["specs/paper/fig2.mrs", "specs/home_service.mrs", "specs/office.mrs", "specs/office6.mrs"]


def main(argv):
    limit = int(argv[argv.index("--limit") + 1]) if "--limit" in argv else 2_000_000
    results = Results("team")
    for path in SPECS:
        spec = load_mrs(path)
        automata = {r.name: explicit_strategy(solve(r.game, init="robotics")) for r in spec.robots}
        name = Path(path).stem
        for robot, a in automata.items():
            results.add(f"{name},{robot}", "automaton_states", len(a["states"]), "states")
        for cones in (True, False):
            t0 = time.perf_counter()
            report = check_team(spec, automata, cones=cones, limit=limit)
            seconds = time.perf_counter() - t0
            case = f"{name},{'cones' if cones else 'whole'}"
            cut = any(p.truncated for p in report.products)
            results.add(case, "robots", max(len(p.robots) for p in report.products), "robots")
            results.add(case, "states", sum(p.states for p in report.products), "team states")
            results.add(case, "steps", sum(p.steps for p in report.products), "steps")
            results.add(case, "check_s", round(seconds, 3), "s")
            results.add(case, "ok", -1 if cut else int(report.ok), "bool")
    results.write()


if __name__ == "__main__":
    main(sys.argv[1:])
