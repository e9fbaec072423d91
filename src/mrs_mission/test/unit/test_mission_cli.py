"""run_mission and mission_report refuse bad input before starting anything: one error line,
exit status 2 (1 for an unrealizable robot), no traceback, no process left behind."""

import os
import subprocess
import sys

import pytest

DATA = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "data", "mission"))
ROOT = os.path.abspath(os.path.join(DATA, "..", "..", "..", "..", ".."))
MAP = os.path.join(ROOT, "maps", "home.yaml")


def run(module, *args, cwd=None):
    code = f"import sys; from mrs_mission.{module} import main; sys.exit(main())"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


def test_missing_scenario_is_one_line_naming_it(tmp_path):
    p = run("ros_mission", os.path.join(DATA, "tiny.mrs"), "--scenario", str(tmp_path / "no.yaml"),
            "--out", str(tmp_path / "out"))
    assert p.returncode == 2, p.stderr
    assert p.stderr.strip().splitlines() == [f"{tmp_path / 'no.yaml'}: error: no such file"]


def test_spec_error_shows_position_and_caret(tmp_path):
    spec = tmp_path / "bad.mrs"
    spec.write_text(f'map "{MAP}";\nmain R1 {{ sys {{ Pick; }} gar {{ G(Pik); }} }}\n')
    p = run("ros_mission", str(spec), "--scenario", os.path.join(DATA, "tiny.scenario.yaml"),
            "--out", str(tmp_path / "out"))
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith(f"{spec}:2:"), p.stderr
    assert "Pik" in p.stderr and "^" in p.stderr and "Traceback" not in p.stderr


def test_unrealizable_robot_is_refused_with_its_diagnosis(tmp_path):
    pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    text = open(os.path.join(DATA, "tiny.mrs")).read()
    text = text.replace('"../../../../../maps/home.yaml"', f'"{MAP}"')
    spec = tmp_path / "tiny.mrs"
    spec.write_text(text.replace("GF !Waste;", ""))
    p = run("ros_mission", str(spec), "--scenario", os.path.join(DATA, "tiny.scenario.yaml"),
            "--out", str(tmp_path / "out"))
    assert p.returncode == 1, p.stdout + p.stderr
    assert "R1: UNREALIZABLE" in p.stdout.splitlines()
    assert "R2: REALIZABLE" in p.stdout
    assert p.stderr.strip().splitlines()[-1] == "run_mission: not starting: R1 unrealizable"
    assert "== master" not in p.stdout and not (tmp_path / "out" / "logs").exists()


def test_a_robot_missing_from_the_scenario_is_refused(tmp_path):
    pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    scenario = tmp_path / "one.scenario.yaml"
    text = open(os.path.join(DATA, "tiny.scenario.yaml")).read()
    text = text.replace("regions: ../../../../../maps/home.regions.yaml",
                        f"regions: {os.path.join(ROOT, 'maps', 'home.regions.yaml')}")
    scenario.write_text(text.replace("  R2: {pose: [12.0, 7.5, 0.0]}\n", ""))
    p = run("ros_mission", os.path.join(DATA, "tiny.mrs"), "--scenario", str(scenario),
            "--out", str(tmp_path / "out"))
    assert p.returncode == 2, p.stdout + p.stderr
    assert p.stderr.strip().splitlines() == [
        f"{scenario}: error: robot R2 of the specification has no entry under robots in the "
        "scenario (the scenario's robots: R1)",
        f"run_mission: 1 disagreement of {os.path.join(DATA, 'tiny.mrs')} and {scenario}; "
        "nothing synthesized or started"], p.stderr
    assert "synthesize" not in p.stdout, p.stdout      # found before synthesis


def test_mission_report_of_a_missing_or_broken_bag(tmp_path):
    p = run("ros_report", str(tmp_path / "none.bag"), "-o", str(tmp_path / "r"))
    assert p.returncode == 2
    assert p.stderr.startswith(f"{tmp_path / 'none.bag'}: error: cannot read the bag"), p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    junk = tmp_path / "junk.bag"
    junk.write_text("not a bag\n")
    p = run("ros_report", str(junk), "-o", str(tmp_path / "r"))
    assert (p.returncode, p.stderr.strip()) == \
        (2, f"{junk}: error: cannot read the bag: This does not appear to be a bag file")


def test_usage_errors_exit_2():
    p = run("ros_mission", "x.mrs")
    assert p.returncode == 2 and "--scenario" in p.stderr
