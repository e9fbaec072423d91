"""Scenario files: valid ones load; each bad one gives one line naming the file, the line
and column, and the key."""

import subprocess
import sys
from pathlib import Path

import pytest

from mrs_sim_bridge.scenario import Selector, load_scenario, wall_clearance
from mrs_sim_bridge.yaml_marks import YamlFileError

DATA = Path(__file__).resolve().parent.parent / "data"
HEAD = f"regions: {DATA / 'rooms.regions.yaml'}\nrobots:\n  R1: {{pose: [3.0, 2.0, 0.0]}}\n"


def write(tmp_path, text, name="s.scenario.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_rooms_scenario():
    s = load_scenario(DATA / "rooms.scenario.yaml")
    assert s.robot_names() == ["R1", "R2", "R3"]
    assert s.robots[2].pose == (10.0, 4.0, 0.0)
    assert s.map_path == str(DATA / "rooms.yaml")
    assert [o.id for o in s.objects] == ["waste1", "waste2", "mail1", "thief1"]
    thief = s.objects[3]
    assert (thief.appear_at, thief.disappear_at, thief.speed) == (10.0, 40.0, 0.4)
    assert thief.path == ((11.2, 4.0), (11.5, 2.0))
    waste2 = s.objects[1]
    assert s.regions["House"].contains(*waste2.position)
    assert wall_clearance(s.occupancy, *waste2.position, 0.25) is None
    assert [(x.robot, x.name) for x in s.sensors] == [
        ("R1", "Waste"), ("R1", "Carrying"), ("R2", "Mailbox"), ("R3", "Thief")]
    assert s.sensors[0].select == Selector(types=("waste",), within=1.0, held=False)
    deliver = s.effects[2]
    assert (deliver.do, deliver.event, deliver.set_tag, deliver.fires) == (
        "place", "delivered", "delivered", "while")
    assert s.regions["Mailbox"].contains(*deliver.to)
    assert s.effects[4].fires == "rising"


def test_a_drawn_position_is_reproducible_and_depends_on_the_seed(tmp_path):
    text = HEAD + "objects:\n  - {id: w, type: waste, region: Yard}\n"
    a = load_scenario(write(tmp_path, "seed: 1\n" + text, "a.yaml")).objects[0].position
    b = load_scenario(write(tmp_path, "seed: 1\n" + text, "b.yaml")).objects[0].position
    c = load_scenario(write(tmp_path, "seed: 2\n" + text, "c.yaml")).objects[0].position
    assert a == b and a != c, (a, b, c)


def test_the_map_can_be_overridden(tmp_path):
    path = write(tmp_path, f"map: {DATA / 'rooms.yaml'}\nrobots:\n  R1: {{pose: [1, 1, 0]}}\n")
    s = load_scenario(path, map_path=DATA / "box.yaml")
    assert s.map_path == str(DATA / "box.yaml") and s.occupancy.width == 160


# (scenario text, message fragment, line, col)
BAD = [
    ("robots: {R1: {pose: [1, 1, 0]}}\n", "missing key 'map' (or 'regions'", 1, 1),
    (HEAD + "colour: red\n", "colour: unknown key; valid keys: description, map", 4, 1),
    (HEAD + "robots: {}\n", "robots: key given twice", 4, 1),
    (HEAD.replace("[3.0, 2.0, 0.0]", "[3.0, 2.0]"), "robots.R1.pose: must be [x, y, yaw]", 3, 14),
    (HEAD.replace("[3.0, 2.0, 0.0]", "[0.1, 2.0, 0.0]"),
     "robots.R1.pose: robot R1 of radius 0.2 m overlaps a wall", 3, 14),
    (HEAD.replace("[3.0, 2.0, 0.0]", "[30, 2.0, 0.0]"), "is outside the map (x 0..12, y 0..8)", 3, 14),
    (HEAD + "  R2: {pose: [3.1, 2.0, 0.0]}\n", "robots.R2.pose: robot R2 overlaps robot R1", 4, 14),
    (HEAD + "  3R: {pose: [5, 2, 0]}\n", "robots.3R: must be a robot name", 4, 3),
    (HEAD + "  R2: {pose: [5, 2, 0], radius: -1}\n", "robots.R2.radius: must be positive", 4, 33),
    (HEAD + "objects:\n  - {id: w, type: waste, appear_at: soon, position: [1, 1]}\n",
     "objects[0].appear_at: must be a number, got 'soon'", 5, 37),
    (HEAD + "objects:\n  - {id: w, type: waste}\n",
     "objects[0]: give exactly one of 'position', 'region' and 'near'", 5, 5),
    (HEAD + "objects:\n  - {id: w, type: waste, near: R7}\n",
     "objects[0].near: unknown robot 'R7'; robots: R1", 5, 32),
    (HEAD + "objects:\n  - {id: w, type: waste, position: [1, 1], distance: 2}\n",
     "objects[0].distance: only an object that appears 'near' a robot takes 'distance'", 5, 54),
    (HEAD + "objects:\n  - {id: w, type: waste, region: Gat}\n",
     "objects[0].region: unknown region 'Gat' (did you mean 'Gate'?); regions: Dustbin, Mailbox, "
     "Gate, House, Yard", 5, 34),
    (HEAD + "objects:\n  - {id: w, type: waste, position: [1, 1]}\n"
     "  - {id: w, type: mail, position: [1, 1]}\n",
     "objects[1].id: object id 'w' is used twice", 6, 10),
    (HEAD + "objects:\n  - {id: w, type: waste, position: [1, 1], appear_at: 5, disappear_at: 2}\n",
     "objects[0].disappear_at: must be later than appear_at (5)", 5, 72),
    (HEAD + "objects:\n  - {id: w, type: waste, position: [1, 1], path: [[1, 1], [99, 1]]}\n",
     "objects[0].path[1]: (99, 1) is outside the map", 5, 59),
    (HEAD + "sensors:\n  - {robot: R9, name: Waste, object: {type: waste}}\n",
     "sensors[0].robot: unknown robot 'R9'; robots: R1", 5, 13),
    (HEAD + "sensors:\n  - {robot: R1, name: Waste}\n",
     "sensors[0]: give 'object' (what it senses), 'robot_in' (a region), or both", 5, 5),
    (HEAD + "objects: [{id: w, type: waste, position: [1, 1]}]\n"
     "sensors:\n  - {robot: R1, name: Waste, object: {type: wast}}\n",
     "sensors[0].object.type: no object has type 'wast' (did you mean 'waste'?); types: waste",
     6, 45),
    (HEAD + "objects: [{id: w, type: waste, position: [1, 1]}]\n"
     "sensors:\n  - {robot: R1, name: Waste, object: {held: maybe}}\n",
     "sensors[0].object.held: must be true, false, self or other, got 'maybe'", 6, 45),
    (HEAD + "sensors:\n  - {robot: R1, name: In, robot_in: Yard}\n"
     "  - {robot: R1, name: In, robot_in: Gate}\n",
     "sensors[1].name: robot R1 has sensor 'In' twice", 6, 23),
    (HEAD + "effects:\n  - {robot: R1, action: Pick, do: grab}\n",
     "effects[0].do: unknown operation 'grab'; valid: pick, drop, remove, place, tag", 5, 35),
    (HEAD + "effects:\n  - {robot: R1, action: Deliver, do: place}\n",
     "effects[0]: operation 'place' needs 'to'", 5, 5),
    (HEAD + "effects:\n  - {robot: R1, action: Pick, do: pick, to: Yard}\n",
     "effects[0].to: only operation 'place' takes 'to'", 5, 45),
    (HEAD + "effects:\n  - {robot: R1, action: Pick, do: pick, fires: sometimes}\n",
     "effects[0].fires: must be one of while, rising, got 'sometimes'", 5, 48),
    (HEAD + "effects:\n  - {robot: R1, action: Tag, do: tag}\n",
     "effects[0]: operation 'tag' needs 'set_tag'", 5, 5),
    (HEAD + "objects: [\n", "not valid YAML", 5, 1),
]


@pytest.mark.parametrize("text,fragment,line,col", BAD)
def test_bad_scenarios(tmp_path, text, fragment, line, col):
    path = write(tmp_path, text)
    with pytest.raises(YamlFileError) as info:
        load_scenario(path)
    err = info.value
    message = str(err)
    assert "\n" not in message
    assert fragment in message, message
    assert (err.line, err.col) == (line, col), message
    assert message.startswith(f"{path}:{line}:{col}: error: "), message


def test_a_missing_scenario_file(tmp_path):
    with pytest.raises(YamlFileError, match=r"nope\.yaml: error: no such file"):
        load_scenario(tmp_path / "nope.yaml")


def test_a_missing_map_names_the_map(tmp_path):
    path = write(tmp_path, "map: gone.yaml\nrobots: {R1: {pose: [1, 1, 0]}}\n")
    with pytest.raises(Exception, match=r"gone\.yaml: error: no such map file"):
        load_scenario(path)


def test_wall_clearance():
    s = load_scenario(DATA / "box.scenario.yaml")
    assert wall_clearance(s.occupancy, 1.0, 1.0, 0.2) is None
    assert wall_clearance(s.occupancy, 0.25, 1.0, 0.2) == pytest.approx(0.15)
    assert wall_clearance(s.occupancy, 0.22, 0.22, 0.2) == pytest.approx(0.12)   # the floor wall
    assert wall_clearance(s.occupancy, 1.0, 1.0, 2.0) == pytest.approx(0.9)


def run_check(*args):
    return subprocess.run([sys.executable, "-c",
                           "import sys; from mrs_sim_bridge.scenario import check_main; "
                           "sys.exit(check_main())", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def test_check_scenario_cli(tmp_path):
    ok = run_check(DATA / "rooms.scenario.yaml")
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.endswith("ok (3 robots, 4 objects, 4 sensors, 6 effects)\n"), ok.stdout
    bad = write(tmp_path, HEAD + "objects:\n  - {id: w, type: waste}\n")
    got = run_check(DATA / "box.scenario.yaml", bad)
    assert got.returncode == 2
    assert got.stderr == (f"{bad}:5:5: error: objects[0]: give exactly one of 'position', "
                          "'region' and 'near' (where it appears)\n"), got.stderr
    assert "Traceback" not in got.stderr
    assert run_check().returncode == 2


LAUGHS = 'a: &a ["l","l","l","l","l","l","l","l","l"]\n' + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 9)}]\n" for i in range(9))
HOSTILE = [
    # (text, message fragment, line, col): bad tags, huge ints, aliases, lists for names
    (HEAD + "seed: !!int x\n", "cannot read this int value: invalid literal", 4, 7),
    (HEAD + "seed: " + "9" * 5000 + "\n", "an integer of 5000 digits; at most 18 are read", 4, 7),
    (HEAD + "seed: !!float nope\n", "cannot read this float value", 4, 7),
    (HEAD + "description: !!binary =\n", "description: must be text", 4, 14),
    (HEAD + LAUGHS, "aliases expand the document to more than 100000 nodes", None, None),
    ("robots: &r\n  R1: *r\n", "an alias refers to the node that contains it", 1, 9),
    (HEAD + "objects: " + "[" * 3000 + "]" * 3000 + "\n", "nested more than 100 levels deep", 4, None),
    (HEAD + "sensors:\n  - {robot: [R1], name: Waste, robot_in: Yard}\n",
     "sensors[0].robot: unknown robot ['R1']; robots: R1", 5, 13),
    (HEAD + "sensors:\n  - {robot: R1, name: In, robot_in: {Yard: 1}}\n",
     "sensors[0].robot_in: unknown region {'Yard': 1}", 5, 37),
    (HEAD + "effects:\n  - {robot: R1, action: Pick, do: [pick]}\n",
     "effects[0].do: unknown operation ['pick']", 5, 35),
    (HEAD + "objects:\n  - {id: w, type: waste, near: [R1]}\n",
     "objects[0].near: unknown robot ['R1']", 5, 32),
    ("regions: " + str(DATA / "rooms.regions.yaml") + "\nrobots:\n  R1: {pose: [1.0e+308, 2.0, 0.0]}\n",
     "robots.R1.pose: must be [x, y, yaw]", 3, 14),
    (HEAD + "objects:\n  - {id: w, type: waste, position: [1, 1], speed: 1.0e+300}\n",
     "objects[0].speed: must lie within +-1e+07, got 1e+300", 5, 51),
]


@pytest.mark.parametrize("text,fragment,line,col", HOSTILE)
def test_hostile_scenarios_are_one_positioned_line(tmp_path, text, fragment, line, col):
    path = write(tmp_path, text)
    with pytest.raises(YamlFileError) as info:
        load_scenario(path)
    message = str(info.value)
    assert "\n" not in message and fragment in message, message
    if line is not None:
        assert info.value.line == line and col in (None, info.value.col), message
    got = run_check(path)
    assert (got.returncode, got.stderr) == (2, message + "\n"), got


def test_every_problem_of_a_scenario_at_once_in_file_order(tmp_path):
    """Three mistakes in three entries, a fourth inside an entry with an unknown key: all
    reported, one line each, sorted by position, with did-you-mean for misspelt names."""
    from mrs_synthesis.files import TextFileErrors
    path = write(tmp_path, HEAD + "  R2: {pose: [5, 2, 0], colour: red}\n"
                 "objects:\n  - {id: w, type: waste, region: Yrad}\n"
                 "  - {id: m, type: mail, near: r2}\n"
                 "sensors:\n  - {robot: R1, name: Waste, object: {type: wast}}\n"
                 "  - {robot: R2, name: Mail, object: {id: mm}}\n")
    with pytest.raises(TextFileErrors) as info:
        load_scenario(path)
    got = [(e.line, e.col, str(e).split(": error: ", 1)[1]) for e in info.value.errors]
    assert got == [
        (4, 25, "robots.R2.colour: unknown key; valid keys: pose, radius, height, max_linear, "
                "max_angular, max_linear_accel, max_angular_accel"),
        (6, 34, "objects[0].region: unknown region 'Yrad' (did you mean 'Yard'?); regions: "
                "Dustbin, Mailbox, Gate, House, Yard"),
        (7, 31, "objects[1].near: unknown robot 'r2' (did you mean 'R2'?); robots: R1, R2"),
        (9, 45, "sensors[0].object.type: no object has type 'wast' (did you mean 'waste'?); "
                "types: mail, waste"),
        (10, 42, "sensors[1].object.id: no object has id 'mm' (did you mean 'm'?); ids: w, m"),
    ], got
    assert str(info.value).splitlines() == [str(e) for e in info.value.errors]
    assert isinstance(info.value, YamlFileError) and (info.value.line, info.value.col) == (4, 25)


def test_check_scenario_ends_several_problems_with_a_count(tmp_path):
    bad = write(tmp_path, HEAD + "objects:\n  - {id: w, type: waste}\n  - {id: v, type: waste}\n")
    got = run_check(bad)
    lines = got.stderr.splitlines()
    assert got.returncode == 2 and len(lines) == 3, got.stderr
    assert [line.split(": error: ")[0] for line in lines[:2]] == [f"{bad}:5:5", f"{bad}:6:5"]
    assert lines[2] == f"{bad}: 2 errors", lines
