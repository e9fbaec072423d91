"""The pages of docs/ cannot rot: spec excerpts are verbatim from the files they name, console
examples are what the commands print, the tutorial's commands (those without ROS) run as
written, and every relative link of docs/ and the README leads to a file and a heading that
exist. (The tutorial's ROS commands are run by the rostest mission_tutorial.)"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[4]
DOCS = ROOT / "docs"
PAGES = sorted(DOCS.glob("*.md")) + [ROOT / "README.md"]
BLOCK = re.compile(r"```(\w*)\n(.*?)```", re.S)
SPEC_PATH = re.compile(r"`(specs/[\w/.-]+\.mrs)`")
LINK = re.compile(r"\]\(([^)\s]+)\)")


def _excerpts(page):
    """(spec path named last before the block, block text) of each ```mrs block."""
    text = page.read_text(encoding="utf-8")
    for m in BLOCK.finditer(text):
        if m.group(1) == "mrs":
            named = SPEC_PATH.findall(text[:m.start()])
            yield (named[-1] if named else None), m.group(2)


@pytest.mark.parametrize("page", [DOCS / "patterns.md"], ids=lambda p: p.name)
def test_spec_excerpts_are_verbatim(page):
    found = list(_excerpts(page))
    for spec, block in found:
        assert spec is not None, f"{page.name}: an excerpt names no spec before it:\n{block}"
        assert block in (ROOT / spec).read_text(encoding="utf-8"), \
            f"{page.name}: this excerpt is not in {spec}:\n{block}"
    assert len(found) >= 12, len(found)


def _slug(heading):
    """GitHub's anchor of a Markdown heading."""
    text = re.sub(r"[`*]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(page):
    return {_slug(line.lstrip("#")) for line in page.read_text(encoding="utf-8").splitlines()
            if line.startswith("#")}


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_relative_links_lead_somewhere(page):
    text = BLOCK.sub("", page.read_text(encoding="utf-8"))
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        assert dest.exists(), f"{page.name}: link to {target}: no such file"
        if anchor and dest.suffix == ".md":
            assert anchor in _anchors(dest), f"{page.name}: link to {target}: no such heading"


def _run(args, cwd):
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True,
                          timeout=300, env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})


def test_patterns_team_check_example_is_what_synthesize_prints():
    text = (DOCS / "patterns.md").read_text(encoding="utf-8")
    shown = [m.group(2) for m in BLOCK.finditer(text) if "--check-team" in m.group(2)]
    assert len(shown) == 1
    lines = shown[0].splitlines()
    args = lines[0].removeprefix("$ python ").split()
    p = _run(args, ROOT)
    assert p.returncode == 1, p.stderr          # a failed team check is a verdict, not an error
    for line in lines[1:]:
        if line != "...":
            assert line in p.stdout.splitlines(), (line, p.stdout)


def test_tutorial_commands_without_ros_run_as_written(tmp_path):
    """`new`, `maps build`, `maps draw` and `synthesize --check-team` in an empty folder,
    and the output the tutorial shows for `synthesize` (its first, second and last line)."""
    text = (DOCS / "tutorial.md").read_text(encoding="utf-8")
    commands = [line[2:] for m in BLOCK.finditer(text) if m.group(1) == "console"
                for line in m.group(2).splitlines() if line.startswith("$ ")]
    assert commands[:2] == ["python -m mrs_synthesis new workshop", "cd workshop"], commands
    cwd = tmp_path
    for command in commands:
        if command.startswith("cd "):
            cwd = cwd / command[3:]
            continue
        if not command.startswith("python -m "):
            continue                            # rosrun: the rostest mission_tutorial
        p = _run(command.removeprefix("python ").split(), cwd)
        assert p.returncode == 0, (command, p.stderr)
        if "synthesize" in command:
            assert p.stdout.splitlines()[:2] == ["Maker: REALIZABLE", "Carrier: REALIZABLE"]
            assert p.stdout.splitlines()[-1] == \
                "team check: OK (every assumption about other robots holds, no deadlock)"
    assert (cwd / "workshop.png").stat().st_size > 10_000
    assert (cwd / "out" / "Maker.automaton.json").exists()


def test_new_overwrites_nothing(tmp_path):
    assert _run(["-m", "mrs_synthesis", "new", str(tmp_path / "w")], ROOT).returncode == 0
    spec = tmp_path / "w" / "mission.mrs"
    spec.write_text("// mine\n")
    p = _run(["-m", "mrs_synthesis", "new", str(tmp_path / "w")], ROOT)
    assert p.returncode == 2
    assert p.stderr.splitlines()[0].endswith("exists already; `new` writes a fresh folder "
                                             "and overwrites nothing"), p.stderr
    assert "Traceback" not in p.stderr
    assert spec.read_text() == "// mine\n"
