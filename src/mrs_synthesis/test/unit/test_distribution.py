"""mrs_synthesis as a Python distribution, without ROS: `pip wheel --no-deps` builds the wheel
in a fresh virtual environment that has no catkin_pkg and no rospy, the wheel installs
there, and its console script `mrs-synthesize` decides a TLSF file and a .mrs file;
pyproject.toml's dependencies agree with package.xml and requirements.txt; catkin's install
has the same files (docs/packaging.md).

The fresh environment (`python -m venv`, no system site packages) builds the wheel as a
user does, with setuptools and wheel from the package index (about 1 MB from PyPI, the
only download). It gets the wheel's dependencies from the test's own environment (.venv,
made by `make setup`): one link per distribution of the closure of the wheel's
Requires-Dist, and nothing else. So the console script runs only if the wheel declares
what it imports, and numpy, scipy and the rest are not downloaded again.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from email.parser import Parser
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

# Environment variables that would let the fresh environment see the workspace.
LEAKS = ("PYTHON", "ROS", "CMAKE_PREFIX_PATH", "LD_LIBRARY_PATH", "PKG_CONFIG_PATH", "VIRTUAL_ENV",
         "CATKIN", "PATH", "TMPDIR")

PKG = Path(__file__).resolve().parents[2]
ROOT = PKG.parents[1]
PYPROJECT = tomllib.loads((PKG / "pyproject.toml").read_text())
PACKAGE_XML = ET.parse(PKG / "package.xml").getroot()

# package.xml's rosdep keys of the Python packages -> their PyPI names
PYPI_NAMES = {"python3-lark-parser": "lark", "python3-dd-pip": "dd", "python3-yaml": "pyyaml",
              "python3-numpy": "numpy", "python3-scipy": "scipy", "python3-pil": "pillow",
              "python3-matplotlib": "matplotlib"}

# What the console script prints for the specifications of the repository, decided by this
# package's solver in the ROS workspace (test_spec_examples checks home_service against omega).
RUNS = [
    (["specs/tlsf/arbiter.tlsf", "-P", "n=1"], 0, "arbiter: REALIZABLE\n"),
    (["specs/tlsf/arbiter.tlsf", "--realizability"], 1, "arbiter: UNREALIZABLE\n"),
    (["specs/home_service.mrs", "--verify", "-o", "out"], 0,
     "R1: REALIZABLE\nR2: REALIZABLE\nR3: REALIZABLE\n"),
]


def requirements(extra=None):
    """pyproject.toml's requirements: the dependencies, or those of the extra `extra`."""
    project = PYPROJECT["project"]
    texts = project["dependencies"] if extra is None else project["optional-dependencies"][extra]
    return [Requirement(t) for t in texts]


def pinned():
    """{PyPI name: version} of requirements.txt."""
    pins = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if "==" in line:
            name, version = line.split("==")
            pins[canonicalize_name(name)] = version.strip()
    return pins


def test_dependencies_are_package_xml_exec_depends():
    # the same Python packages for pip as for rosdep (omega: a test_depend there, an extra here)
    extras = PYPROJECT["project"]["optional-dependencies"]
    declared = {canonicalize_name(r.name) for e in [None, *extras] for r in requirements(e)}
    keys = [e.text.strip() for e in PACKAGE_XML.iter("exec_depend")]
    unknown = [k for k in keys if k not in PYPI_NAMES]
    assert unknown == [], f"exec_depend keys missing from PYPI_NAMES: {unknown}"
    want = {PYPI_NAMES[k] for k in keys} | {"omega"}
    assert declared == want, (declared, want)


@pytest.mark.parametrize("extra", [None, "draw", "omega"])
def test_version_ranges_admit_the_tested_versions(extra):
    pins = pinned()
    for req in requirements(extra):
        name = canonicalize_name(req.name)
        installed = metadata.version(req.name)
        assert req.specifier.contains(installed), (str(req), "installed", installed)
        if name in pins:
            assert req.specifier.contains(pins[name]), (str(req), "requirements.txt", pins[name])
        else:                           # from Debian (python3-yaml): the version setup.sh installs
            assert name == "pyyaml", (name, "is not pinned in requirements.txt")


def requirement_key(req, extra=None):
    """(name, versions, marker) of `req`, required by the extra `extra` (None: always)."""
    marker = str(req.marker) if req.marker else (f'extra == "{extra}"' if extra else None)
    return canonicalize_name(req.name), str(req.specifier), marker


def distributions(texts, skip):
    """The distributions of the test's environment that the requirement strings `texts` need,
    with what they need in turn; none of the names in `skip` (canonical names)."""
    found, todo = {}, [Requirement(t) for t in texts]
    while todo:
        req = todo.pop()
        name = canonicalize_name(req.name)
        if name in found or name in skip:
            continue
        dist = metadata.distribution(req.name)
        found[name] = dist
        for text in dist.requires or []:
            sub = Requirement(text)
            envs = [{"extra": e} for e in req.extras] or [{"extra": ""}]
            if sub.marker is None or any(sub.marker.evaluate(env) for env in envs):
                todo.append(sub)
    return found


def link(dists, into):
    """Symlink the top-level files of `dists` (their modules, libraries and metadata) into
    the folder `into`."""
    for dist in dists.values():
        site = Path(dist.locate_file(""))
        if dist.files is None:
            raise AssertionError(f"{dist.metadata['Name']} lists no files (RECORD) to link")
        tops = {f.parts[0] for f in dist.files if f.parts[0] not in ("..", "__pycache__")}
        for top in tops:
            target = into / top
            if (site / top).exists() and not target.exists():
                target.symlink_to(site / top)


@pytest.fixture(scope="module")
def venv():
    """A fresh virtual environment (no system site packages), removed afterwards: its
    folder, its `run(*args, cwd=...)`, and the folder of linked dependencies it sees."""
    top = Path(tempfile.mkdtemp(prefix="mrs_synthesis_venv_"))
    try:
        env_dir = top / "venv"
        proc = subprocess.run([sys.executable, "-m", "venv", str(env_dir)], capture_output=True,
                              text=True, timeout=300)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        python = env_dir / "bin" / "python"
        # nothing of the workspace's environment (PYTHONPATH of devel/, ROS_*, .venv); the
        # rest (pip's index, cache, certificates and proxies of this machine) is kept
        env = {k: v for k, v in os.environ.items() if not k.startswith(LEAKS)}
        env.update(PATH=f"{env_dir / 'bin'}:/usr/local/bin:/usr/bin:/bin", TMPDIR=str(top),
                   PIP_DISABLE_PIP_VERSION_CHECK="1", PYTHONDONTWRITEBYTECODE="1")

        def run(*args, cwd=top):
            return subprocess.run([str(a) for a in args], capture_output=True, text=True,
                                  env=env, cwd=cwd, timeout=300)

        proc = run(python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))")
        site = Path(proc.stdout.strip())
        deps = top / "deps"
        deps.mkdir()
        (site / "linked_dependencies.pth").write_text(f"{deps}\n")
        own = {canonicalize_name(d.metadata["Name"]) for d in metadata.distributions(path=[str(site)])}
        yield {"dir": env_dir, "python": python, "run": run, "deps": deps, "own": own, "top": top}
    finally:
        shutil.rmtree(top, ignore_errors=True)


@pytest.fixture(scope="module")
def wheel(venv):
    """The wheel built in `venv` by `pip wheel --no-deps`, as a user without ROS builds it: in
    an isolated build environment, setuptools and wheel from the package index (PyPI)."""
    run, top = venv["run"], venv["top"]
    proc = run(venv["python"], "-c", "\n".join(
        ["import importlib.util", "for m in ('catkin_pkg', 'rospy', 'rospkg', 'genpy', 'yaml'):",
         "    assert importlib.util.find_spec(m) is None, m"]))
    assert proc.returncode == 0, proc.stderr
    # a copy of the package: pip builds in the source folder (build/, *.egg-info)
    src = top / "src" / "mrs_synthesis"

    def ignore(folder, names):
        skip = ("test", "maps", "specs", "build") if Path(folder) == PKG else ()
        return [n for n in names if n in skip or n == "__pycache__" or n.endswith(".egg-info")]

    shutil.copytree(PKG, src, symlinks=True, ignore=ignore)
    proc = run(venv["python"], "-m", "pip", "wheel", "--no-deps", "-w", top / "wheels", src)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (path,) = (top / "wheels").glob("mrs_synthesis-*.whl")
    return path


def test_wheel_has_metadata_grammars_and_marker(wheel):
    with zipfile.ZipFile(wheel) as whl:
        names = set(whl.namelist())
        info = next(n.split("/")[0] for n in names if n.endswith(".dist-info/METADATA"))
        meta = Parser().parsestr(whl.read(f"{info}/METADATA").decode())
        entry_points = whl.read(f"{info}/entry_points.txt").decode()
    assert meta["Version"] == PACKAGE_XML.findtext("version").strip(), meta["Version"]
    assert meta["License"] == PACKAGE_XML.findtext("license").strip(), meta["License"]
    got = {requirement_key(Requirement(t)) for t in meta.get_all("Requires-Dist")}
    want = {requirement_key(r, e) for e in (None, "draw", "omega") for r in requirements(e)}
    assert got == want, (got, want)
    assert {"mrs_synthesis/spec/mrs.lark", "mrs_synthesis/tlsf/tlsf.lark",
            "mrs_synthesis/py.typed", "mrs_synthesis/__main__.py"} <= names, sorted(names)
    assert not any(n.startswith(("test", "maps/", "specs/")) for n in names), sorted(names)
    assert "mrs-synthesize = mrs_synthesis.cli:main" in entry_points, entry_points


@pytest.fixture(scope="module")
def installed(venv, wheel):
    """`venv` with the wheel installed and its dependencies linked."""
    with zipfile.ZipFile(wheel) as whl:
        info = next(n for n in whl.namelist() if n.endswith(".dist-info/METADATA"))
        meta = Parser().parsestr(whl.read(info).decode())
    needed = [r for r in meta.get_all("Requires-Dist") if "extra ==" not in r]
    link(distributions(needed, venv["own"]), venv["deps"])
    proc = venv["run"](venv["python"], "-m", "pip", "install", "--no-deps", "--no-index", wheel)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return venv


def test_dependencies_are_satisfied(installed):
    # the linked versions are in the declared ranges, and nothing else is missing
    proc = installed["run"](installed["python"], "-m", "pip", "check")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_imports_from_the_install_without_ros(installed):
    code = ("import importlib.util, mrs_synthesis\n"
            "print(mrs_synthesis.__file__)\n"
            "print(all(importlib.util.find_spec(m) is None for m in "
            "('catkin_pkg', 'rospy', 'rospkg', 'genpy', 'mrs_msgs')))\n")
    proc = installed["run"](installed["python"], "-c", code)
    assert proc.returncode == 0, proc.stderr
    where, no_ros = proc.stdout.split()
    assert where.startswith(str(installed["dir"])), where
    assert no_ros == "True", proc.stdout


@pytest.mark.parametrize("args, status, stdout", RUNS)
def test_console_script_decides(installed, args, status, stdout, tmp_path):
    script = installed["dir"] / "bin" / "mrs-synthesize"
    argv = [ROOT / a if a.startswith("specs/") else a for a in args]
    proc = installed["run"](script, *argv, cwd=tmp_path)
    assert (proc.returncode, proc.stdout) == (status, stdout), (proc.returncode, proc.stdout,
                                                                 proc.stderr)
    assert "Traceback" not in proc.stderr, proc.stderr
    if "--verify" in args:
        assert proc.stderr.count(": verified: ") == 3, proc.stderr
        assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
            "R1.automaton.json", "R2.automaton.json", "R3.automaton.json"]


def test_draw_without_its_extra_names_it(installed, tmp_path):
    proc = installed["run"](installed["python"], "-m", "mrs_synthesis.maps", "draw",
                            ROOT / "maps" / "home.yaml", "-o", tmp_path / "home.png")
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert proc.stderr == "drawing a map needs the `matplotlib` package " \
                          "(pip install 'mrs_synthesis[draw]')\n", proc.stderr


def test_catkin_install_has_grammars_marker_and_script(tmp_path):
    # catkin_make install runs setup.py with the same pyproject.toml: this package's install
    # rules, into a DESTDIR (as test_packaging.test_install_has_maps_and_specs)
    script = ROOT / "build" / "mrs_synthesis" / "cmake_install.cmake"
    assert script.is_file(), f"no {script}: run catkin_make (make setup) first"
    proc = subprocess.run(["cmake", "-P", str(script)], capture_output=True, text=True,
                          env={**os.environ, "DESTDIR": str(tmp_path)}, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (package,) = tmp_path.rglob("dist-packages/mrs_synthesis")
    for rel in ("spec/mrs.lark", "tlsf/tlsf.lark", "py.typed"):
        assert (package / rel).is_file(), rel
    (info,) = package.parent.glob("mrs_synthesis-*.egg-info")
    assert info.name == f"mrs_synthesis-{PACKAGE_XML.findtext('version').strip()}.egg-info"
    assert (package.parents[3] / "bin" / "mrs-synthesize").is_file()
    assert (package.parents[3] / "lib" / "mrs_synthesis" / "synthesize").is_file()
