"""The team check before a mission: do the robots' assumptions about each other hold?

`team_check(spec, automata)` runs `mrs_synthesis.team.check_team` (issue 10; README "Team
checks") on the mission's automata ({robot: automaton file}) and returns ``(ok, text)``:
ok is False when some assumption of a robot about another robot can be violated by the
team, or the team can deadlock; text is the checker's report. The runner prints it and,
with --strict, refuses to start when ok is False.
"""

from mrs_synthesis.team import check_team


def team_check(spec, automata):
    result = check_team(spec, automata)
    return bool(result.ok), str(result)
