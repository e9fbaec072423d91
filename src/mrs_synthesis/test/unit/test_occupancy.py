"""map_server maps: the YAML keys, the three modes, row order, and errors naming the file."""

import numpy as np
import pytest
from PIL import Image

from mrs_synthesis.errors import FileError
from mrs_synthesis.maps.occupancy import load_map, pixels_to_occupancy

YAML = """image: {image}
resolution: 0.05
origin: [-1.0, -2.0, 0.0]
negate: {negate}
occupied_thresh: 0.65
free_thresh: 0.196
{extra}"""


def write_map(tmp_path, pixels, negate=0, extra="", name="m.pgm", mode="L"):
    Image.fromarray(np.asarray(pixels, dtype=np.uint8), mode=mode).save(tmp_path / name)
    path = tmp_path / "m.yaml"
    path.write_text(YAML.format(image=name, negate=negate, extra=extra))
    return path


def test_trinary_map_with_first_image_row_at_the_top(tmp_path):
    # top row: black (occupied), white (free); bottom row: grey (unknown), white
    m = load_map(write_map(tmp_path, [[0, 254], [205, 255]]))
    assert m.resolution == 0.05 and m.origin == (-1.0, -2.0, 0.0)
    assert (m.width, m.height) == (2, 2)
    assert m.data.tolist() == [[-1, 0], [100, 0]]   # row 0 is the bottom image row


def test_negate_swaps_free_and_occupied(tmp_path):
    m = load_map(write_map(tmp_path, [[0, 255]], negate=1))
    assert m.data.tolist() == [[0, 100]]


def test_scale_and_raw_modes(tmp_path):
    pixels = np.array([[[0], [128], [255]]], dtype=np.float64)
    scale = pixels_to_occupancy(pixels, False, False, 0.65, 0.196, "scale")
    occ = (255 - 128) / 255
    assert scale.tolist() == [[100, int(1 + 98 * (occ - 0.196) / (0.65 - 0.196)), 0]]
    raw = pixels_to_occupancy(pixels, False, False, 0.65, 0.196, "raw")
    assert raw.tolist() == [[0, np.int8(np.uint8(128).view(np.int8)), -1]]


def test_world_cell_conversions(tmp_path):
    m = load_map(write_map(tmp_path, np.full((40, 20), 255)))
    assert m.world_to_cell(-1.0 + 0.07, -2.0 + 0.12) == (2, 1)
    x, y = m.cell_to_world(2, 1)
    assert (round(x, 3), round(y, 3)) == (-0.925, -1.875)
    assert m.is_free_point(-0.5, -1.5)
    assert not m.is_free_point(5.0, 5.0)


@pytest.mark.parametrize("extra, text, fragment", [
    ("", "image: m.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
     "missing key 'resolution'"),
    ("", "image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
     "'resolution' must be positive"),
    ("", "image: m.pgm\nresolution: 0.1\norigin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
     "'origin' must be a list [x, y, yaw]"),
    ("", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
     "free_thresh: 0.2\nmode: fancy\n", "unknown mode 'fancy'; valid modes: trinary, scale, raw"),
    ("", "image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
     "free_thresh: 0.2\n", "image file"),
    ("", "image: [m.pgm\n", "not valid YAML at line"),
])
def test_malformed_maps_give_one_line_naming_the_file(tmp_path, extra, text, fragment):
    write_map(tmp_path, [[255]])
    path = tmp_path / "m.yaml"
    path.write_text(text)
    with pytest.raises(FileError) as info:
        load_map(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: error: ") and fragment in msg and "\n" not in msg, msg


def test_missing_map_file(tmp_path):
    with pytest.raises(FileError, match="no such map file"):
        load_map(tmp_path / "none.yaml")


# --- regions files ------------------------------------------------------------------

from mrs_synthesis.maps.regions import load_regions  # noqa: E402


def test_regions_file_and_point_queries(tmp_path):
    path = tmp_path / "m.regions.yaml"
    path.write_text("map: m.yaml\nregions:\n"
                    "  - name: Yard\n    polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]\n"
                    "  - name: Street\n    polygon: [[4, 0], [8, 0], [8, 3], [4, 3]]\n")
    rm = load_regions(path)
    assert rm.names == ["Yard", "Street"]
    assert rm.map_path == str(tmp_path / "m.yaml")
    assert rm.region_at(1.0, 1.0) == "Yard"
    assert rm.region_at(6.0, 2.0) == "Street"
    assert rm.region_at(9.0, 2.0) is None
    assert rm["Yard"].area == 12.0


@pytest.mark.parametrize("text, fragment", [
    ("regions: []\n", "the keys 'map' and 'regions'"),
    ("map: m.yaml\nregions: []\n", "non-empty list"),
    ("map: m.yaml\nregions:\n  - name: 1Yard\n    polygon: [[0,0],[1,0],[1,1]]\n", "not an identifier"),
    ("map: m.yaml\nregions:\n  - name: A\n    polygon: [[0,0],[1,0],[1,1]]\n"
     "  - name: A\n    polygon: [[0,0],[1,0],[1,1]]\n", "region 'A' is defined twice"),
    ("map: m.yaml\nregions:\n  - name: A\n    polygon: [[0,0],[1,0]]\n", "at least 3"),
    ("map: m.yaml\nregions:\n  - name: A\n    polygon: [[0,0],[1,1],[2,2]]\n", "has no area"),
    ("map: m.yaml\nmaps: x\nregions:\n  - name: A\n    polygon: [[0,0],[1,0],[1,1]]\n", "unknown key 'maps'"),
])
def test_malformed_regions_files(tmp_path, text, fragment):
    path = tmp_path / "bad.regions.yaml"
    path.write_text(text)
    with pytest.raises(FileError) as info:
        load_regions(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: error: ") and fragment in msg and "\n" not in msg, msg
