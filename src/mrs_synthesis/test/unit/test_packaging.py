"""The workspace as catkin packages: catkin_lint -W2 finds nothing, the rosdep keys of every
package.xml exist, and maps/ and specs/ come with mrs_synthesis, in the devel space (its
symlinks) and in an install (CMake install rules, run here into a temporary DESTDIR)."""

import ast
import filecmp
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

from mrs_synthesis.spec import load_mrs

ROOT = Path(__file__).resolve().parents[4]
SRC = ROOT / "src"
BUILD = ROOT / "build"
WORKSPACE = {p.parent.name for p in SRC.glob("*/package.xml")}

# System keys the packages use, as rosdistro's rosdep/python.yaml has them (checked at
# ros/rosdistro 8468e88, 2026-08-22, with `rosdep resolve --os=debian:bookworm`) -> what
# they install. rosdistro has no key for dd or omega (ours: rosdep/mrs.yaml) and no Debian
# rule for the ROS packages (rospy, rviz, ...; ours: rosdep/debian-ros.yaml).
ROSDISTRO_KEYS = {
    "python3-lark-parser": "python3-lark", "python3-numpy": "python3-numpy",
    "python3-scipy": "python3-scipy", "python3-yaml": "python3-yaml",
    "python3-pil": "python3-pil", "python3-matplotlib": "python3-matplotlib",
    "python3-pytest": "python3-pytest", "python3-hypothesis": "python3-hypothesis",
    "python3-psutil": "python3-psutil", "python3-pybullet-pip": "pip: pybullet",
}


def installed(debs):
    """Which of the Debian packages `debs` are installed."""
    proc = subprocess.run(["dpkg-query", "-W", "-f", "${Package} ${Status}\\n", *debs],
                          capture_output=True, text=True, timeout=60)
    return {line.split()[0] for line in proc.stdout.splitlines()
            if line.endswith("install ok installed")}


def dependencies(package_xml):
    root = ET.parse(package_xml).getroot()
    tags = ("depend", "build_depend", "buildtool_depend", "exec_depend", "test_depend",
            "build_export_depend", "run_depend")
    return {e.text.strip() for tag in tags for e in root.iter(tag)}


def test_catkin_lint_finds_nothing():
    # --package-path: Debian installs the ROS packages under /usr/share, outside
    # ROS_PACKAGE_PATH; catkin_lint then checks that find_package(catkin COMPONENTS ...)
    # names catkin packages
    proc = subprocess.run([sys.executable, "-m", "catkin_lint", "-W2", "--strict",
                           "--package-path", "/usr/share", str(SRC)], capture_output=True,
                          text=True, timeout=300)
    # (without rosdep's database it says that it cannot check the keys: test_rosdep_keys)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "found 0 problems" in proc.stderr + proc.stdout, proc.stdout + proc.stderr


def test_rosdep_keys():
    pip_keys = yaml.safe_load((ROOT / "rosdep" / "mrs.yaml").read_text())
    ros_keys = yaml.safe_load((ROOT / "rosdep" / "debian-ros.yaml").read_text())
    ours = {**pip_keys, **ros_keys}
    assert len(ours) == len(pip_keys) + len(ros_keys), set(pip_keys) & set(ros_keys)
    pinned = {line.split("==")[0].strip().lower() for line in
              (ROOT / "requirements.txt").read_text().splitlines() if "==" in line}
    ros_packages = set(subprocess.run(["rospack", "list-names"], capture_output=True,
                                      text=True, timeout=120).stdout.split())
    unknown = {}
    for xml in sorted(SRC.glob("*/package.xml")):
        for key in dependencies(xml) - WORKSPACE:
            if key not in ROSDISTRO_KEYS and key not in ours:
                unknown.setdefault(key, []).append(xml.parent.name)
    assert unknown == {}, f"keys neither rosdistro's nor in rosdep/: {unknown}"
    for key, rules in pip_keys.items():
        # a PyPI package: pinned in requirements.txt
        assert key not in ROSDISTRO_KEYS, key
        for os_name in ("debian", "ubuntu"):
            for pkg in rules[os_name]["pip"]["packages"]:
                assert pkg.lower() in pinned, (key, pkg, "not pinned in requirements.txt")
    for key, rules in ros_keys.items():
        # a ROS package: rospack finds it, and Debian's packages of it are installed
        # (tools/setup.sh installs them or what depends on them)
        assert key in ros_packages, (key, "is no ROS package here")
        debs = set(rules["debian"]["bookworm"])
        assert installed(debs) == debs, (key, debs - installed(debs), "not installed")


def test_devel_space_has_maps_and_specs():
    found = subprocess.run(["rospack", "find", "mrs_synthesis"], capture_output=True,
                           text=True, timeout=60)
    assert found.returncode == 0, found.stderr
    share = Path(found.stdout.strip())
    assert filecmp.cmp(share / "maps" / "home.yaml", ROOT / "maps" / "home.yaml", shallow=False)
    spec = load_mrs(str(share / "specs" / "home_service.mrs"))
    assert spec.regions.names == ["Yard", "Gate", "Outside", "Postbox", "Dustbin"]


def tree(top, skip=()):
    return sorted(str(p.relative_to(top)) for p in top.rglob("*")
                  if p.is_file() and p.name not in skip)


def test_install_has_maps_and_specs(tmp_path):
    script = BUILD / "mrs_synthesis" / "cmake_install.cmake"
    assert script.is_file(), f"no {script}: run catkin_make (make setup) first"
    prefix = next(line.split("=", 1)[1] for line in
                  (BUILD / "CMakeCache.txt").read_text().splitlines()
                  if line.startswith("CMAKE_INSTALL_PREFIX:"))
    # this package's install rules only, under a DESTDIR: what `catkin_make install` puts
    # there for mrs_synthesis, without building or installing the rest of the workspace
    proc = subprocess.run(["cmake", "-P", str(script)], capture_output=True, text=True,
                          env={**os.environ, "DESTDIR": str(tmp_path)}, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    share = tmp_path / prefix.lstrip("/") / "share" / "mrs_synthesis"
    assert (share / "package.xml").is_file()
    assert tree(share / "maps") == tree(ROOT / "maps", skip=("generate.py",))
    assert tree(share / "specs") == tree(ROOT / "specs")
    for rel in tree(ROOT / "specs"):
        assert filecmp.cmp(share / "specs" / rel, ROOT / "specs" / rel, shallow=False), rel
    assert not any(p.is_symlink() for p in share.rglob("*"))
    # rospack finds the installed package, and its specs find their maps there
    env = {**os.environ, "ROS_PACKAGE_PATH": str(share.parent), "ROS_HOME": str(tmp_path)}
    found = subprocess.run(["rospack", "find", "mrs_synthesis"], capture_output=True,
                           text=True, env=env, timeout=60)
    assert found.stdout.strip() == str(share), found.stdout + found.stderr
    spec = load_mrs(str(share / "specs" / "home_service.mrs"))
    assert Path(spec.regions.path).resolve() == (share / "maps" / "home.regions.yaml"), \
        spec.regions.path
    # (the scenario's reader is mrs_sim_bridge's, above this package: its file names its
    # regions relative to itself)
    scenario = yaml.safe_load((share / "specs" / "home.scenario.yaml").read_text())
    regions = (share / "specs" / scenario["regions"]).resolve()
    assert regions == share / "maps" / "home.regions.yaml", regions
    assert regions.is_file()


@pytest.mark.parametrize("key", sorted(ROSDISTRO_KEYS))
def test_rosdistro_keys_are_used(key):
    # the table above lists only keys some package.xml uses (so it cannot go stale)
    assert any(key in dependencies(x) for x in SRC.glob("*/package.xml")), key


# The packages' order (docs/packaging.md "Packages"): each imports only packages below it.
LAYER = {"mrs_msgs": 0, "mrs_synthesis": 1, "mrs_executor": 2, "mrs_sim_bridge": 2,
         "mrs_mission": 3}


def imported_packages(path):
    """The workspace packages `path` imports (top-level names), at any depth of the module."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names & set(LAYER)


def test_no_package_imports_one_above_or_beside_it():
    assert set(LAYER) == WORKSPACE, "a new package needs its place in LAYER and in the docs"
    upward = []
    for package in sorted(WORKSPACE):
        for path in sorted((SRC / package).rglob("*.py")):
            if "test" in path.relative_to(SRC / package).parts:
                continue
            for other in imported_packages(path):
                if other != package and LAYER[other] >= LAYER[package]:
                    upward.append(f"{path.relative_to(SRC)} imports {other}")
    assert upward == []


def test_no_package_xml_depends_on_one_above_or_beside_it():
    upward = [f"{p}: {d}" for p in sorted(WORKSPACE)
              for d in dependencies(SRC / p / "package.xml")
              if d in LAYER and d != p and LAYER[d] >= LAYER[p]]
    assert upward == []
