"""The team check before a mission: do the robots' assumptions about each other hold?

`team_check(spec, automata)` runs `mrs_synthesis.team.check_team` (issue 10) when the
installation has it and returns ``(ok, text)``: ok is False when some assumption of a
robot about another robot can be violated by the team, or the team can deadlock; text is
the checker's report. Without the checker it returns ``(None, text)`` saying so, and the
runner goes on (with --strict it refuses to start).
"""


def team_check(spec, automata):
    import importlib
    try:
        team = importlib.import_module("mrs_synthesis.team")
    except ImportError as exc:
        if exc.name != "mrs_synthesis.team":
            raise
        return None, "team check: skipped (this installation has no mrs_synthesis.team)"
    result = team.check_team(spec, automata)
    return bool(result.ok), str(result)
