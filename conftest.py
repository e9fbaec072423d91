"""Test helpers shared by every package's unit tests (pytest finds this file at the root).

Every package's `test/unit` directory is put on ``sys.path``, so that its test modules can
import their helper modules (``solver_helpers``, ``fuzz_readers``, ``test_nav_navigator``):
pytest runs with ``--import-mode=importlib`` (pyproject.toml), which does not.

`ros_free_check(package)` imports every core module of a package in a fresh interpreter
with ROS blocked, so the rule "cores are ROS-free" holds. `undeclared_imports(package)`
compares what a package imports with the dependencies its package.xml declares.
"""

import ast
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent
SRC = ROOT / "src"
for _unit in sorted(SRC.glob("*/test/unit")):
    if str(_unit) not in sys.path:
        sys.path.insert(0, str(_unit))

# Modules a ROS-free core must not import (rospy, message packages, tf2_ros, actionlib).
ROS_MODULES = ("rospy", "rosgraph", "roslib", "rosbag", "rostest", "genpy", "tf2_ros",
               "actionlib", "std_msgs", "std_srvs", "geometry_msgs", "nav_msgs",
               "sensor_msgs", "rosgraph_msgs", "actionlib_msgs", "tf2_msgs", "mrs_msgs",
               "visualization_msgs")

# Top-level import name -> the package.xml key that provides it.
DEPENDENCY_KEYS = {
    "rospy": "rospy", "rosbag": "rosbag", "rosgraph": "rosgraph", "rostest": "rostest",
    "roslib": "roslib", "genpy": "genpy", "rosunit": "rosunit",
    "tf2_ros": "tf2_ros", "actionlib": "actionlib", "std_msgs": "std_msgs",
    "std_srvs": "std_srvs", "geometry_msgs": "geometry_msgs", "nav_msgs": "nav_msgs",
    "sensor_msgs": "sensor_msgs", "rosgraph_msgs": "rosgraph_msgs", "tf2_msgs": "tf2_msgs",
    "actionlib_msgs": "actionlib_msgs", "move_base_msgs": "move_base_msgs", "mrs_msgs": "mrs_msgs",
    "visualization_msgs": "visualization_msgs",
    "mrs_synthesis": "mrs_synthesis", "mrs_executor": "mrs_executor",
    "mrs_sim_bridge": "mrs_sim_bridge", "mrs_mission": "mrs_mission",
    "numpy": "python3-numpy", "scipy": "python3-scipy", "yaml": "python3-yaml",
    "PIL": "python3-pil", "matplotlib": "python3-matplotlib", "lark": "python3-lark-parser",
    "dd": "python3-dd-pip", "omega": "python3-omega-pip", "pybullet": "python3-pybullet-pip",
    "psutil": "python3-psutil", "hypothesis": "python3-hypothesis", "pytest": "python3-pytest",
}


def core_modules(package):
    """Dotted names of the ROS-free modules of `package` (all but `ros_*.py`, `__main__`)."""
    top = SRC / package / "src"
    names = []
    for path in sorted((top / package).rglob("*.py")):
        if path.name.startswith("ros_") or path.name == "__main__.py":
            continue
        rel = path.relative_to(top).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts.pop()
        names.append(".".join(parts))
    return names


def ros_free_check(package):
    """Import every core module of `package` with ROS blocked; return (modules, stderr)."""
    modules = core_modules(package)
    code = ("import sys\n"
            f"for m in {ROS_MODULES!r}:\n    sys.modules[m] = None\n"
            "import importlib\n"
            f"for m in {modules!r}:\n    importlib.import_module(m)\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(SRC / package / "src"), env.get("PYTHONPATH", "")])
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          timeout=300)
    return modules, proc.returncode, proc.stderr


def imports_of(path):
    """Top-level names imported by one Python file (absolute imports only)."""
    tree = ast.parse(Path(path).read_text(encoding="utf-8"), str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def declared_dependencies(package):
    root = ET.parse(SRC / package / "package.xml").getroot()
    tags = ("depend", "exec_depend", "build_export_depend", "test_depend", "run_depend")
    return {e.text.strip() for tag in tags for e in root.iter(tag) if e.text}


def undeclared_imports(package):
    """Imports of the package's code (src/, nodes/, scripts/, test/) that package.xml lacks."""
    pkg_dir = SRC / package
    files = [p for p in pkg_dir.rglob("*.py")]
    for sub in ("nodes", "scripts", "test/rostest"):
        d = pkg_dir / sub
        if d.is_dir():
            files += [p for p in d.iterdir() if p.is_file() and p.suffix == ""
                      and p.read_text(errors="replace").startswith("#!")
                      and "python" in p.read_text(errors="replace").splitlines()[0]]
    declared = declared_dependencies(package) | {package}
    missing = {}
    for path in files:
        for name in imports_of(path):
            key = DEPENDENCY_KEYS.get(name)
            if key is not None and key not in declared:
                missing.setdefault(key, []).append(str(path.relative_to(pkg_dir)))
    return missing


@pytest.fixture
def package_checks():
    """The helpers above, for the per-package `test_package.py` tests."""
    class Checks:
        ros_free = staticmethod(ros_free_check)
        undeclared = staticmethod(undeclared_imports)
        modules = staticmethod(core_modules)
    return Checks
