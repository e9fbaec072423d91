"""Layouts (maps drawn as text, `maps.layout`): what `maps build` writes, and a bad layout is
one line naming the file and the problem, exit status 2, with nothing written."""

import subprocess
import sys

import pytest

from mrs_synthesis.maps.layout import build
from mrs_synthesis.maps.world import load_world
from mrs_synthesis.scaffold import LAYOUT

GOOD = LAYOUT


def test_the_built_map_has_the_walls_and_regions_of_the_layout(tmp_path):
    (tmp_path / "w.layout.yaml").write_text(GOOD)
    map_yaml = build(str(tmp_path / "w.layout.yaml"))
    assert map_yaml == str(tmp_path / "w.yaml")
    occupancy, regions = load_world(map_yaml)
    assert (occupancy.width, occupancy.height) == (240, 120)
    assert occupancy.is_free_point(3.0, 3.0) and occupancy.is_free_point(6.0, 3.0)   # the door
    assert not occupancy.is_free_point(6.0, 1.0) and not occupancy.is_free_point(2.5, 4.7)
    assert not occupancy.is_free_point(0.05, 3.0)                                   # the border
    assert regions.names == ["Lab", "Door", "Store"]
    assert regions.adjacency["Door"] == {"Lab", "Store"}
    assert regions.adjacency["Lab"] == {"Door"}, "the wall parts Lab and Store"


@pytest.mark.parametrize("replace,message", [
    (("size: [12.0, 6.0]", "size: [12.0]"), "size must be a list of 2 numbers, got [12.0]"),
    (("size: [12.0, 6.0]", "size: [12.0, -6]"), "size must be positive, got [12.0, -6.0]"),
    (("resolution: 0.05", "resolution: .nan"), "resolution must be a finite number of metres"),
    (("resolution: 0.05", "resolution: 0.0001"), "cells"),
    (("[5.95, 0.0, 6.05, 2.2]", "[6.05, 0.0, 5.95, 2.2]"), "wall 1 [6.05, 0.0, 5.95, 2.2] is not"),
    (("  Door:  [[5.5, 2.2],", "  2Door:  [[5.5, 2.2],"), "region name '2Door' is not an identifier"),
    (("border", "boarder"), None),
    (("robot_radius: 0.2", "robot_radius: 0.2\ncolour: red"), "unknown key `colour`"),
    (("  Lab:   [[0, 0], [6, 0],", "  Lab:   [[0, 0], [6, 'x'],"), "region Lab: a point"),
])
def test_a_bad_layout_is_one_line_and_writes_nothing(tmp_path, replace, message):
    old, new = replace
    text = GOOD.replace(old, new) if old in GOOD else GOOD + f"{new}: true\n"
    assert text != GOOD
    path = tmp_path / "w.layout.yaml"
    path.write_text(text)
    p = subprocess.run([sys.executable, "-m", "mrs_synthesis.maps", "build", str(path)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stdout
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{path}: error: "), p.stderr
    assert message is None or message in lines[0], lines[0]
    assert sorted(f.name for f in tmp_path.iterdir()) == ["w.layout.yaml"]
