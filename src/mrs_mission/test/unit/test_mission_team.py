"""The runner's team check (`mrs_mission.team.team_check`): the checker's verdict and report, and
a check that takes longer than its bound is stopped and reported unsettled, not waited for."""

import os
import time

import pytest

from mrs_mission import team

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
FIG2 = os.path.join(ROOT, "specs", "two_robots.mrs")


@pytest.mark.parametrize("timeout", [None, 120.0])
def test_the_verdict_and_report_with_and_without_a_bound(timeout):
    ok, text, settled = team.team_check(FIG2, None, timeout)
    assert (ok, settled) == (False, True)
    assert "R1's assumption GF(R2.act2) can be violated for ever" in text, text


def test_a_check_past_its_bound_is_stopped_and_unsettled(monkeypatch):
    def slow(spec, automata):
        time.sleep(60)

    monkeypatch.setattr(team, "check_team", slow)
    t0 = time.monotonic()
    ok, text, settled = team.team_check(FIG2, None, 0.5)
    assert time.monotonic() - t0 < 10
    assert (ok, settled) == (False, False)
    assert text.startswith("team check: not settled within 0.5 s (stopped;"), text


def test_an_error_of_the_check_reaches_the_runner(monkeypatch):
    def broken(spec, automata):
        raise ValueError("no such robot")

    monkeypatch.setattr(team, "check_team", broken)
    with pytest.raises(ValueError, match="no such robot"):
        team.team_check(FIG2, None, 30.0)
