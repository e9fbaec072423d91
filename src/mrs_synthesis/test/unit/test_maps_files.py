"""The maps of maps/ (home after the paper's Fig. 5, office), their generator, and the
`python -m mrs_synthesis.maps` commands."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

from mrs_synthesis.maps.world import load_world

ROOT = Path(__file__).resolve().parents[4]
MAPS = ROOT / "maps"

HOME = {"Yard": {"Gate"}, "Gate": {"Yard", "Outside"},
        "Outside": {"Gate", "Postbox", "Dustbin"}, "Postbox": {"Outside"},
        "Dustbin": {"Outside"}}
ROOMS = {"Office1": "CorridorWest", "Lab": "CorridorWest", "Office2": "CorridorMid",
         "Meeting": "CorridorMid", "Storage": "CorridorMid", "PrintRoom": "CorridorMid",
         "Kitchen": "CorridorEast", "Reception": "CorridorEast"}


def test_home_map_has_the_regions_of_fig5_and_their_adjacency():
    occupancy, regions = load_world(MAPS / "home.yaml")
    assert regions.names == ["Yard", "Gate", "Outside", "Postbox", "Dustbin"]
    assert regions.adjacency == HOME, regions.adjacency
    assert (occupancy.width, occupancy.height, occupancy.resolution) == (320, 200, 0.05)
    # the fence separates yard and outside except at the gate
    assert not occupancy.is_free_point(8.0, 2.0) and occupancy.is_free_point(8.0, 5.0)
    assert regions.region_at(3.0, 3.0) == "Yard" and regions.region_at(15.0, 1.0) == "Dustbin"


def test_office_map_has_eleven_regions_along_corridors():
    _, regions = load_world(MAPS / "office.yaml")
    assert len(regions.names) == 11
    want = {room: {corridor} for room, corridor in ROOMS.items()}
    want["CorridorWest"] = {"Office1", "Lab", "CorridorMid"}
    want["CorridorMid"] = {"Office2", "Meeting", "Storage", "PrintRoom", "CorridorWest",
                           "CorridorEast"}
    want["CorridorEast"] = {"Kitchen", "Reception", "CorridorMid"}
    assert regions.adjacency == want, regions.adjacency


def test_the_committed_maps_are_what_the_generator_writes():
    spec = importlib.util.spec_from_file_location("generate_maps", MAPS / "generate.py")
    generate = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generate)
    for name, world in generate.MAPS.items():
        for file_name, data in generate.files(name, world).items():
            assert (MAPS / file_name).read_bytes() == data, file_name


def run_maps(*args):
    return subprocess.run([sys.executable, "-m", "mrs_synthesis.maps", *args],
                          capture_output=True, text=True, timeout=120)


def test_draw_writes_a_png_of_the_map(tmp_path):
    out = tmp_path / "home.png"
    proc = run_maps("draw", str(MAPS / "home.yaml"), "-o", str(out))
    assert proc.returncode == 0, proc.stderr
    with Image.open(out) as img:
        assert img.format == "PNG" and img.size[0] > 400 and img.size[1] > 250, img.size
        colours = img.convert("RGB").getcolors(maxcolors=1 << 20)
    assert len(colours) > 10, len(colours)     # walls, regions, lines, text


def test_check_prints_the_adjacency():
    proc = run_maps("check", str(MAPS / "home.yaml"))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["Yard: Gate", "Gate: Outside, Yard",
                                        "Outside: Dustbin, Gate, Postbox", "Postbox: Outside",
                                        "Dustbin: Outside"], proc.stdout


@pytest.mark.parametrize("args, want", [
    (["check", "nowhere.yaml"], "nowhere.yaml: error: no such map file"),
    (["draw", str(MAPS / "home.yaml"), "-o", "/nonexistent-dir/x.png"],
     "/nonexistent-dir/x.png: error: No such file or directory"),
])
def test_errors_are_one_line_and_exit_2(args, want):
    proc = run_maps(*args)
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    assert proc.stderr.strip() == want, proc.stderr
