"""The team check before a mission: do the robots' assumptions about each other hold?

`team_check(spec, automata, timeout)` runs `mrs_synthesis.team.check_team` (docs/team.md "Team
checks") on the mission's automata ({robot: automaton file}) and returns ``(ok, text,
settled)``: ok is False when some assumption of a robot about another robot can be
violated by the team, or the team can deadlock; text is the checker's report. The runner
prints it and, with --strict, refuses to start when ok is False.

The check runs in a child process stopped after `timeout` seconds (None: no bound): a team
whose product is large (office6's six robots under fast/slow semantics: about an hour on
this machine) must not hold a mission back without a word. A check stopped so is not
settled: ok is False and the text says so and how to run it in full.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Mapping
from multiprocessing.connection import Connection
from typing import Any

from mrs_synthesis.team import check_team

Automata = Mapping[str, str | dict[str, Any]]   # robot -> automaton file or loaded JSON


def _check(spec: str, automata: Automata | None, pipe: Connection) -> None:
    try:
        result = check_team(spec, automata)
        pipe.send((bool(result.ok), str(result)))
    except Exception as exc:       # sent back, raised in the runner (its error boundary)
        pipe.send(exc)
    finally:
        pipe.close()


def team_check(spec: str, automata: Automata | None,
               timeout: float | None = None) -> tuple[bool, str, bool]:
    """(ok, text, settled) of the team check, bounded by `timeout` [s] (None: unbounded)."""
    if timeout is None:
        result = check_team(spec, automata)
        return bool(result.ok), str(result), True
    ctx = multiprocessing.get_context("fork")
    here, there = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_check, args=(spec, automata, there), daemon=True)
    child.start()
    there.close()
    try:
        if not here.poll(timeout):
            return False, (f"team check: not settled within {timeout:g} s (stopped; "
                           f"--team-check-timeout 0 waits for it, `python -m mrs_synthesis "
                           f"synthesize SPEC --check-team` runs it alone)"), False
        got = here.recv()
    except EOFError:
        return False, f"team check: its process ended without a verdict (exit {child.exitcode})", False
    finally:
        if child.is_alive():
            child.kill()
        child.join()
        here.close()
    if isinstance(got, BaseException):
        raise got
    return got[0], got[1], True
