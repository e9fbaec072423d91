"""Team checks (issue 10): do the robots' assumptions about each other hold?

    report = check_team("specs/paper/fig2.mrs")            # synthesizes every robot
    report = check_team(spec, {"R1": "out/R1.automaton.json", ...})
    report.ok, report.findings, print(report)

`check` composes the automata and runs the checks, `members` indexes one robot,
`product` is the interleaved composition, `fair` the fair-cycle analysis, `report` the
result types. docs/team.md, "Team checks".
"""

from __future__ import annotations

from .check import check_team
from .report import Finding, TeamReport

__all__ = ["check_team", "Finding", "TeamReport"]
