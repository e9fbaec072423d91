"""The synthesize command line through subprocess: first lines, exit codes, files, errors."""

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from solver_helpers import DATA, bench_dir

from mrs_synthesis.automaton import read_automaton

ENV = dict(os.environ)


def run(*args, cwd=None):
    proc = subprocess.run([sys.executable, "-m", "mrs_synthesis", "synthesize", *map(str, args)],
                          capture_output=True, text=True, timeout=120, cwd=cwd, env=ENV)
    return proc.returncode, proc.stdout, proc.stderr


def test_realizable_first_line_and_exit_0():
    rc, out, err = run(DATA / "toggle.slugsin")
    assert (rc, out.splitlines()[0], err) == (0, "toggle: REALIZABLE", ""), (rc, out, err)


def test_unrealizable_exit_1():
    rc, out, err = run(DATA / "sys_deadlock.slugsin", "--realizability")
    assert (rc, out, err) == (1, "sys_deadlock: UNREALIZABLE\n", ""), (rc, out, err)


def test_spec_error_exit_2_positioned_without_traceback():
    rc, out, err = run(DATA / "errors.slugsin")
    assert rc == 2 and out == "", (rc, out)
    lines = err.splitlines()
    assert lines[0] == f"{DATA / 'errors.slugsin'}:8:1: error: an assumption cannot constrain the next " \
                       "value of outputs a (section [ENV_TRANS])", lines
    assert lines[1].strip() == "& x a'" and lines[2].strip() == "^~~~~~", lines
    assert "Traceback" not in err


@pytest.mark.parametrize("args, message", [
    (["/nonexistent/x.slugsin"], "/nonexistent/x.slugsin: error: no such file"),
    ([DATA / "verdicts.csv"], "unknown kind of specification `.csv`"),
    ([DATA / "toggle.slugsin", "-P", "n=3"], "error: -P parameters apply to TLSF specifications"),
    ([DATA / "toggle.slugsin", "--map", "m.yaml"], "error: --map applies to .mrs specifications"),
])
def test_usage_errors_exit_2(args, message):
    rc, out, err = run(*args)
    assert rc == 2 and message in err and "Traceback" not in err, (rc, out, err)


TLSF_HEAD = 'INFO { TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy TARGET: Mealy }\n'


@pytest.mark.parametrize("name, text, message", [
    ("deep.tlsf", TLSF_HEAD + "MAIN { OUTPUTS { g; } GUARANTEE { " + "!" * 5000 + "g; } }\n",
     "expression nested too deeply (more than 200 levels)"),
    ("next.tlsf", TLSF_HEAD + "MAIN { OUTPUTS { g; } GUARANTEE { X[99999999] g; } }\n",
     "X[99999999]: at most 200 steps are supported"),
    ("loop.tlsf", TLSF_HEAD + "GLOBAL { DEFINITIONS { f(x) = f(x); } }\n"
     "MAIN { OUTPUTS { g; } GUARANTEE { f(1); } }\n", "a recursive definition that does not end?"),
    ("digits.slugsin", "[OUTPUT]\ng\n[SYS_INIT]\n$ " + "9" * 5000 + " g\n",
     "a number of 5000 digits; numbers have at most 18"),
    ("deep.structuredslugs", "[OUTPUT]\ng\n[SYS_INIT]\n" + "(" * 5000 + "g" + ")" * 5000 + "\n",
     "formula nested too deeply (more than 200 levels)"),
    ("bytes.tlsf", "INFO {\xff", "not UTF-8 text"),
])
def test_a_reader_bound_is_exit_2_with_a_positioned_error_never_a_traceback(tmp_path, name, text, message):
    path = tmp_path / name
    path.write_bytes(text.encode("latin-1"))        # "\xff" stays one byte
    rc, out, err = run(path)
    assert (rc, out) == (2, ""), (rc, out, err)
    assert err.startswith(f"{path}:") and message in err.splitlines()[0], err
    assert "Traceback" not in err


def test_a_loader_bug_is_exit_2_not_1_and_one_line(monkeypatch, capsys, tmp_path):
    from mrs_synthesis import cli

    def broken(*args, **kwargs):
        raise KeyError("boom")
    monkeypatch.setattr(cli, "load_games", broken)
    monkeypatch.delenv("MRS_DEBUG", raising=False)
    assert cli.main([str(DATA / "toggle.slugsin")]) == 2          # not 1, the UNREALIZABLE code
    err = capsys.readouterr().err
    assert err == (f"error: internal error while reading {DATA / 'toggle.slugsin'}: KeyError: 'boom' "
                   "(set MRS_DEBUG=1 for the traceback)\n"), err
    monkeypatch.setenv("MRS_DEBUG", "1")
    assert cli.main([str(DATA / "toggle.slugsin")]) == 2
    assert "Traceback (most recent call last)" in capsys.readouterr().err


def test_robotics_semantics_flag():
    if bench_dir() is None:
        pytest.skip("../shared/bench is not present")
    path = bench_dir() / "gr1" / "semantics" / "sysinit_false.slugsin"
    assert run(path)[:2] == (1, "sysinit_false: UNREALIZABLE\n")
    assert run(path, "--init", "robotics")[:2] == (0, "sysinit_false: REALIZABLE\n")


def test_output_dir_json_and_files(tmp_path):
    rc, out, err = run(DATA / "follow.slugsin", "-o", tmp_path / "out", "--json")
    assert rc == 0, err
    first, rest = out.split("\n", 1)
    assert first == "follow: REALIZABLE"
    stats = json.loads(rest)
    robot = stats["robots"][0]
    assert robot["robot"] == "follow" and robot["realizable"] is True, robot
    assert set(robot["times"]) >= {"encode_s", "solve_s", "strategy_symbolic_s", "strategy_explicit_s"}
    automaton = read_automaton(tmp_path / "out" / "follow.automaton.json")
    assert len(automaton["states"]) == robot["states"] == 2, robot
    assert robot["files"] == [str(tmp_path / "out" / "follow.automaton.json")]


def test_realizability_only_writes_nothing(tmp_path):
    rc, out, _ = run(DATA / "follow.slugsin", "-o", tmp_path, "--realizability")
    assert (rc, out, os.listdir(tmp_path)) == (0, "follow: REALIZABLE\n", [])


def test_dot_without_output_says_where_it_wrote(tmp_path):
    rc, out, err = run(DATA / "toggle.slugsin", "--dot", cwd=tmp_path)
    assert (rc, out) == (0, "toggle: REALIZABLE\n"), err
    assert sorted(os.listdir(tmp_path)) == ["toggle.dot", "toggle.png"]
    assert err == (f"toggle: --dot without -o wrote ./toggle.dot and ./toggle.png into the current "
                   f"folder ({tmp_path})\n"), err


def test_symbolic_dot_and_autoref(tmp_path):
    rc, out, err = run(DATA / "toggle.slugsin", "-o", tmp_path, "--symbolic", "--dot", "--backend", "autoref")
    assert (rc, out) == (0, "toggle: REALIZABLE\n"), err
    assert sorted(os.listdir(tmp_path)) == ["toggle.dot", "toggle.png", "toggle.strategy.json"]
    data = json.loads((tmp_path / "toggle.strategy.json").read_text())
    assert data["format"] == "mrs-symbolic-strategy/1" and data["goals"] == 2, data


def test_rosrun_script_form():
    script = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "synthesize")
    proc = subprocess.run([sys.executable, script, str(DATA / "toggle.slugsin"), "--realizability"],
                          capture_output=True, text=True, timeout=60, env=ENV)
    assert (proc.returncode, proc.stdout) == (0, "toggle: REALIZABLE\n"), proc.stderr


def test_several_games_in_parallel_processes(tmp_path):
    """run_all forks one process per robot; results come back in order."""
    from argparse import Namespace

    from mrs_synthesis.cli import run_all
    from mrs_synthesis.slugsin import load_slugsin
    games = [load_slugsin(DATA / n) for n in ("toggle.slugsin", "sys_deadlock.slugsin", "follow.slugsin")]
    args = Namespace(init="default", backend=None, realizability=False, output=str(tmp_path),
                     symbolic=False, dot=False, prefer="stay", jobs=2, variable_order="first_use")
    results = run_all(games, args)
    assert [(r["robot"], r["realizable"]) for r in results] == [
        ("toggle", True), ("sys_deadlock", False), ("follow", True)], results
    assert sorted(os.listdir(tmp_path)) == ["follow.automaton.json", "toggle.automaton.json"]


ROOT = Path(__file__).resolve().parents[4]


def _readme_blocks(kind):
    text = (ROOT / "docs" / "synthesis.md").read_text()
    section = text.split("\n## Synthesis\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(rf"```{kind}\n(.*?)```", section, re.S)


def test_readme_examples_run(tmp_path, monkeypatch):
    """The README's Synthesis examples, run as written (in a copy of the layout)."""
    for name in ("specs", "src", "maps"):
        (tmp_path / name).symlink_to(ROOT / name)
    (console,) = _readme_blocks("console")
    commands = []
    for line in console.splitlines():
        if line.startswith("$ "):
            commands.append([line[2:], []])
        else:
            commands[-1][1].append(line)
    assert len(commands) == 2, commands
    for command, want in commands:
        argv = shlex.split(command)
        assert argv[:3] == ["python", "-m", "mrs_synthesis"], argv
        proc = subprocess.run([sys.executable] + argv[1:], capture_output=True, text=True, timeout=120,
                              cwd=tmp_path, env=ENV)
        assert proc.stdout.splitlines() == want and proc.returncode in (0, 1), (command, proc.stderr)
    (code,) = _readme_blocks("python")
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(code, "docs/synthesis.md", "exec"), namespace)
    assert namespace["solution"].realizable is True
    assert read_automaton(tmp_path / "out" / "R1.automaton.json") == namespace["automaton"]


def test_exports(tmp_path):
    """--export-slugsin/--export-tlsf go through mrs_synthesis.export when it is installed."""
    import importlib.util
    rc, out, err = run(DATA / "follow.slugsin", "--realizability", "--export-slugsin", tmp_path / "s",
                       "--export-tlsf", tmp_path / "t")
    if importlib.util.find_spec("mrs_synthesis.export") is None:
        assert rc == 2 and "exports need mrs_synthesis.export" in err, (rc, err)
        return
    assert (rc, out) == (0, "follow: REALIZABLE\n"), err
    assert os.listdir(tmp_path / "s") == ["follow.slugsin"] and os.listdir(tmp_path / "t") == ["follow.tlsf"]
    rc2, out2, _ = run(tmp_path / "s" / "follow.slugsin", "--realizability")
    assert (rc2, out2) == (0, "follow: REALIZABLE\n")


def test_progress_reports_after_a_second(monkeypatch, capsys):
    from mrs_synthesis import cli
    clock = iter([0.0, 0.5, 1.5, 1.7, 3.0])
    monkeypatch.setattr(cli.time, "perf_counter", lambda: next(clock))
    report = cli._progress_printer("R1")
    for text in ("a", "b", "c", "d"):
        report(text)
    lines = capsys.readouterr().err.splitlines()
    assert lines == ["[R1    1.5s] b", "[R1    3.0s] d"], lines
