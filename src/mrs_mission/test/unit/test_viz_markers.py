"""The mission's markers for rviz (mrs_mission.viz.markers): regions, robot texts, events."""

import itertools
import os

import pytest

from mrs_mission.viz import colors
from mrs_mission.viz import markers as mk
from mrs_synthesis.maps.regions import load_regions, points_in_polygon

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
HOME_REGIONS = os.path.join(ROOT, "maps", "home.regions.yaml")
OFFICE_REGIONS = os.path.join(ROOT, "maps", "office.regions.yaml")


def triangle_area(a, b, c):
    return abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])) / 2


def polygon_area(poly):
    return abs(mk._signed_area([tuple(p) for p in poly]))


SQUARE = [(0, 0), (2, 0), (2, 2), (0, 2)]
L_SHAPE = [(0, 0), (3, 0), (3, 1), (1, 1), (1, 3), (0, 3)]
U_SHAPE = [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]


@pytest.mark.parametrize("poly", [SQUARE, L_SHAPE, U_SHAPE, L_SHAPE[::-1], U_SHAPE[::-1],
                                  [(0, 0), (1, 0), (2, 0), (2, 1), (0, 1)]])
def test_triangulation_covers_the_polygon_exactly(poly):
    tris = mk.triangulate(poly)
    got = sum(triangle_area(*(poly[i] for i in t)) for t in tris)
    assert got == pytest.approx(polygon_area(poly)), (got, tris)
    # every triangle lies inside: its centroid is in the polygon
    for t in tris:
        c = tuple(sum(poly[i][k] for i in t) / 3 for k in (0, 1))
        assert points_in_polygon([c], poly)[0], (t, c)


@pytest.mark.parametrize("poly, fragment", [
    ([(0, 0), (1, 1)], "needs 3 vertices"),
    ([(0, 0), (1, 0), (2, 0)], "no area"),
    ([(0, 0), (2, 2), (2, 0), (0, 2)], "no area"),           # a symmetric bow tie
    ([(0, 0), (4, 0), (1, 3), (2, -1), (3, 3)], "not simple"),   # a star
])
def test_triangulation_rejects_bad_polygons(poly, fragment):
    with pytest.raises(ValueError, match=fragment):
        mk.triangulate(poly)


@pytest.mark.parametrize("path", [HOME_REGIONS, OFFICE_REGIONS])
def test_region_markers_of_the_maps(path):
    regions = load_regions(path).regions
    out = mk.region_markers([(r.name, r.polygon) for r in regions])
    assert len(out) == 3 * len(regions), len(out)
    for i, r in enumerate(regions):
        outline, fill, label = out[3 * i: 3 * i + 3]
        assert (outline.kind, fill.kind, label.kind) == (mk.LINE_STRIP, mk.TRIANGLE_LIST,
                                                          mk.TEXT)
        assert [m.id for m in (outline, fill, label)] == [3 * i, 3 * i + 1, 3 * i + 2]
        assert outline.points[0] == outline.points[-1], "the outline is closed"
        assert [p[:2] for p in outline.points[:-1]] == r.polygon
        assert len(fill.points) % 3 == 0
        area = sum(triangle_area(*fill.points[k:k + 3]) for k in range(0, len(fill.points), 3))
        assert area == pytest.approx(r.area), (r.name, area, r.area)
        assert label.text == r.name
        assert r.contains(*label.position[:2]), (r.name, label.position)
        assert fill.color[:3] == pytest.approx(colors.region_rgb(i))
        assert fill.color[3] == colors.REGION_FILL_ALPHA
        assert outline.frame == fill.frame == label.frame == "map"


def test_label_of_a_region_whose_centroid_is_outside():
    # the centroid of a U lies in its notch: the label goes into its largest triangle
    tris = mk.triangulate(U_SHAPE)
    x, y = mk.label_point(U_SHAPE, tris)
    assert points_in_polygon([(x, y)], U_SHAPE)[0], (x, y)


STATUS = mk.RobotStatus(phase=1, state=12, region="Yard", target_region="Dustbin",
                        waiting_for=(), error="")


@pytest.mark.parametrize("status, actions, want", [
    (None, None, "R1: no status yet"),
    (STATUS, ("Pick", "Patrol"), "R1: state 12, NAVIGATING in Yard -> Dustbin\non: Pick, Patrol"),
    (mk.RobotStatus(0, 3, "Gate", "Gate"), (), "R1: state 3, IDLE in Gate\non: -"),
    (mk.RobotStatus(3, -1, waiting_for=("Waste", "R2.Ready")), None,
     "R1: state -, WAITING\nwaits for: Waste, R2.Ready"),
    (mk.RobotStatus(4, 7, "Yard", error="x" * 70), ("Pick",),
     "R1: state 7, HALTED in Yard\non: Pick\nerror: " + "x" * 60 + "..."),
    (mk.RobotStatus(9, 1), None, "R1: state 1, phase 9"),
])
def test_robot_text(status, actions, want):
    assert mk.robot_text("R1", status, actions) == want


def test_phases_are_those_of_the_message():
    # mrs_msgs/ExecutorStatus: IDLE=0 NAVIGATING=1 ACTING=2 WAITING=3 HALTED=4
    import pathlib
    msg = pathlib.Path(__file__).parents[3] / "mrs_msgs" / "msg" / "ExecutorStatus.msg"
    consts = {}
    for line in msg.read_text().splitlines():
        if line.startswith("uint8 ") and "=" in line:
            name, value = line.split()[1].split("=")
            consts[int(value)] = name
    assert tuple(consts[i] for i in range(len(consts))) == mk.PHASES, consts


@pytest.mark.parametrize("args, want", [
    (("R1", "R1", ["a"], [True]), ""),
    (("R1", "R2", ["a"], [True]), "robot 'R2' on the topic of R1"),
    (("R1", "R1", ["a", "b"], [True]), "2 names but 1 values"),
])
def test_props_problem(args, want):
    assert mk.props_problem(*args) == want


def test_status_and_event_problems():
    assert mk.status_problem("R1", "R1") == ""
    assert mk.status_problem("R1", "") == "robot '' on the topic of R1"
    assert mk.event_problem((1.0, 2.0)) == ""
    assert mk.event_problem((float("nan"), 2.0)) == "position (nan, 2.0) is not finite"
    assert mk.event_problem((1.0, float("inf"))) == "position (1.0, inf) is not finite"


def event(t, obj="w1", kind="appeared", robot=""):
    return mk.Event(t, kind, obj, "waste", robot, "Yard", (1.0, 2.0))


def test_scene_robots_events_and_their_expiry():
    scene = mk.MissionScene([("A", SQUARE), ("B", [(2, 0), (4, 0), (4, 2), (2, 2)])],
                            ["R1", "R2"], event_lifetime=10.0)
    first = scene.markers(0.0)
    assert [(m.ns, m.id) for m in first] == [("regions", i) for i in range(6)] + [
        ("robots", 0), ("robots", 1)]
    r1, r2 = first[6:]
    assert (r1.frame, r2.frame) == ("R1/base_link", "R2/base_link")
    assert r1.text == "R1: no status yet"
    scene.set_status("R1", STATUS)
    scene.set_props("R1", ["Pick", "Patrol", "Drop"], [True, False, True])
    scene.add_event(event(1.0, "w1"))
    scene.add_event(event(2.0, "m1"))
    scene.add_event(event(5.0, "w1", "picked", "R1"))      # w1's latest event
    out = scene.markers(6.0)
    robots = [m for m in out if m.ns == "robots"]
    assert robots[0].text == "R1: state 12, NAVIGATING in Yard -> Dustbin\non: Pick, Drop"
    evs = [m for m in out if m.ns == "events"]
    assert [(m.id, m.kind) for m in evs] == [(0, mk.SPHERE), (1, mk.TEXT), (2, mk.SPHERE),
                                             (3, mk.TEXT)]
    assert evs[1].text == "w1 (waste) picked by R1 in Yard"
    assert evs[3].text == "m1 (waste) appeared in Yard"
    assert evs[0].position == (1.0, 2.0, 0.15)
    # at 12.5 s m1's event (2 s) is older than 10 s: deleted once, then gone; w1 stays
    out = [m for m in scene.markers(12.5) if m.ns == "events"]
    assert [(m.id, m.action) for m in out] == [(0, mk.ADD), (1, mk.ADD), (2, mk.DELETE),
                                               (3, mk.DELETE)]
    out = [m for m in scene.markers(13.0) if m.ns == "events"]
    assert [(m.id, m.action) for m in out] == [(0, mk.ADD), (1, mk.ADD)]
    # a new event of m1 shows it again under its id
    scene.add_event(event(14.0, "m1", "fetched", "R1"))
    out = [m for m in scene.markers(14.0) if m.ns == "events"]
    assert [(m.id, m.text) for m in out if m.kind == mk.TEXT] == [
        (1, "w1 (waste) picked by R1 in Yard"), (3, "m1 (waste) fetched by R1 in Yard")]


def test_colours_are_told_apart():
    # the screenshot check tells regions and robots apart by hue: the hues of the first
    # regions (the office has 11) differ by more than twice the tolerance, and the robots'
    # from each other and from the tf axes' red, green, blue and the events' yellow
    from mrs_mission.viz.screen import HUE_TOLERANCE

    def dist(a, b):
        return abs((a - b + 180) % 360 - 180)
    for a, b in itertools.combinations(colors.REGION_HUES, 2):
        assert dist(a, b) > 2 * HUE_TOLERANCE, (a, b)
    for a, b in itertools.combinations(colors.ROBOT_HUES, 2):
        assert dist(a, b) > 2 * HUE_TOLERANCE, (a, b)
    for hue in colors.ROBOT_HUES + colors.REGION_HUES:
        for other in (0, 120, 240, colors.EVENT_HUE):
            assert dist(hue, other) > 2 * HUE_TOLERANCE, (hue, other)


def test_robot_texts_do_not_count_as_robots():
    # in a top-down view a robot's text lies over the robot: it must not pass for its body
    import colorsys

    from mrs_mission.viz.screen import ROBOT_SATURATION_MIN
    for i in range(len(colors.ROBOT_HUES)):
        _, s, _ = colorsys.rgb_to_hsv(*colors.robot_text_rgb(i))
        assert s < ROBOT_SATURATION_MIN, (i, s)
        _, s, _ = colorsys.rgb_to_hsv(*colors.robot_rgb(i))
        assert s >= ROBOT_SATURATION_MIN, (i, s)
