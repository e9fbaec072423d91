"""The fleet generator `maps/warehouse.py` (docs/missions.md "Fleets"): deterministic files that the
toolkit's own loaders read, a spec whose robots are realizable and whose team check
passes, and one-line errors for a bad N."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from mrs_sim_bridge.scenario import load_scenario
from mrs_synthesis.maps.world import load_world
from mrs_synthesis.spec import load_mrs

ROOT = Path(__file__).resolve().parents[4]
SCRIPT = ROOT / "maps" / "warehouse.py"


def _load():
    spec = importlib.util.spec_from_file_location("warehouse", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


warehouse = _load()


def run(*args, cwd=None):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True,
                          text=True, timeout=60, cwd=cwd)


@pytest.mark.parametrize("layout", ["pairs", "chain"])
def test_the_same_n_gives_the_same_bytes_and_the_cli_writes_them(layout, tmp_path):
    first, again = warehouse.files(3, layout), warehouse.files(3, layout)
    assert first == again
    assert warehouse.files(4, layout) != first
    proc = run("3", "--layout", layout, "-o", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    written = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    assert written == first, sorted(written)
    name = "warehouse3" if layout == "pairs" else "warehouse3_chain"
    assert sorted(written) == sorted(f"{name}{ext}" for ext in (
        ".pgm", ".yaml", ".regions.yaml", ".mrs", ".scenario.yaml"))


def test_pairs_map_and_regions_load_with_the_lane_shared_by_each_pair(tmp_path):
    paths = warehouse.write(5, str(tmp_path))
    occupancy, regions = load_world(paths["map"])
    # 5 robots: bays, docks, 3 lanes (the last robot's its own), racks
    assert len(regions.names) == 3 * 5 + 3, regions.names
    assert regions.adjacency["Lane1"] == {"Bay1", "Bay2", "Rack1", "Rack2"}
    assert regions.adjacency["Lane3"] == {"Bay5", "Rack5"}
    for k in range(1, 6):
        assert regions.adjacency[f"Dock{k}"] == {f"Bay{k}"}
        assert regions.adjacency[f"Rack{k}"] == {f"Lane{(k + 1) // 2}"}
    assert regions.adjacency["Bay2"] == {"Dock2", "Lane1"}     # a wall between pairs
    assert (occupancy.width, occupancy.height) == (round(24 / 0.05), round(10 / 0.05))
    world = load_scenario(paths["scenario"])
    assert [r.name for r in world.robots] == [f"R{k}" for k in range(1, 6)]
    for robot in world.robots:     # each starts in its bay
        assert regions.region_at(robot.pose[0], robot.pose[1]) == f"Bay{robot.name[1:]}"
    for obj in world.objects:      # each pallet lies in its robot's rack
        k = obj.id[len("pallet"):].split("_")[0]
        assert regions.region_at(*obj.position) == f"Rack{k}", obj


def test_chain_map_links_each_robot_to_both_neighbours(tmp_path):
    paths = warehouse.write(3, str(tmp_path), layout="chain")
    _, regions = load_world(paths["map"])
    assert regions.adjacency["Aisle2"] == {"Bay1", "Bay2", "Dock2", "Rack1"}
    assert regions.adjacency["Aisle4"] == {"Bay3", "Rack3"}
    spec = load_mrs(paths["spec"], semantics="fastslow")
    reads = {r.name: sorted({n.partition(".")[0] for n in r.remote_inputs}) for r in spec.robots}
    assert reads == {"R1": ["R2"], "R2": ["R1", "R3"], "R3": ["R2"]}, reads


@pytest.mark.parametrize("n", [3, 6])
def test_every_robot_is_realizable_and_the_team_check_passes(n, tmp_path):
    pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    from mrs_synthesis.solver import solve
    from mrs_synthesis.strategy import explicit_strategy
    from mrs_synthesis.team import check_team

    paths = warehouse.write(n, str(tmp_path))
    spec = load_mrs(paths["spec"], semantics="fastslow")
    reads = {r.name: sorted({x.partition(".")[0] for x in r.remote_inputs}) for r in spec.robots}
    assert reads["R1"] == ["R2"] and reads["R2"] == ["R1"], reads
    automata = {}
    for r in spec.robots:
        sol = solve(r.game, init="robotics")
        assert sol.realizable, r.name
        automata[r.name] = explicit_strategy(sol)
    report = check_team(spec, automata, init="robotics")
    assert report.ok, "\n".join(report.lines())
    assert sorted(len(p.robots) for p in report.products)[-1] == 2, report.products
    assert all(p.method == "explicit" for p in report.products), report.products


@pytest.mark.parametrize("layout", ["pairs", "chain"])
def test_every_role_is_realizable_under_the_synchronous_semantics_too(layout, tmp_path):
    """N = 3 has every role of both layouts (pairs: asker, owner, a robot alone; chain:
    first, middle, last), under both initial semantics."""
    solver = pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    paths = warehouse.write(3, str(tmp_path), layout=layout)
    games = load_mrs(paths["spec"], semantics="sync").games
    got = {(g.name, init): solver.solve(g, init=init).realizable
           for g in games for init in ("robotics", "default")}
    assert all(got.values()), got


@pytest.mark.parametrize("args, want", [
    (["0"], "N must be between 1 and"),
    (["-3"], "N must be between 1 and"),
    (["x"], "N must be a whole number of robots, got 'x'"),
    (["2.5"], "N must be a whole number of robots, got '2.5'"),
    (["1000"], "N must be between 1 and 73 robots for the pairs layout"),
    (["3", "--layout", "ring"], "unknown layout 'ring'; layouts: pairs, chain"),
    ([], "the following arguments are required: N"),
])
def test_bad_input_is_one_line_and_exit_2(args, want, tmp_path):
    proc = run(*args, "-o", str(tmp_path / "out"))
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("maps/warehouse.py: error: "), proc.stderr
    assert want in lines[0], lines[0]
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    assert not (tmp_path / "out").exists()


def test_one_robot_is_a_fleet_too(tmp_path):
    paths = warehouse.write(1, str(tmp_path))
    spec = load_mrs(paths["spec"], semantics="fastslow")
    assert [r.name for r in spec.robots] == ["R1"] and spec.robots[0].remote_inputs == []
    assert os.path.getsize(paths["image"]) > 0
