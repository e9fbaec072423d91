"""Scenario objects, sensors and effects without physics: robots are placed by hand."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mrs_sim_bridge.geometry import RegionIndex, inside
from mrs_sim_bridge.objects import GONE, ObjectSet
from mrs_sim_bridge.rules import Rules
from mrs_sim_bridge.scenario import load_scenario
from mrs_synthesis.maps.regions import points_in_polygon

DATA = Path(__file__).resolve().parent.parent / "data"


class World:
    """The rooms scenario's objects and rules, robots at the positions the test sets."""

    def __init__(self, path=DATA / "rooms.scenario.yaml"):
        self.scenario = load_scenario(path)
        self.regions = RegionIndex(self.scenario.regions)
        self.xy = {r.name: r.pose[:2] for r in self.scenario.robots}
        self.objects = ObjectSet(self.scenario.objects, self.regions.region_at)
        self.rules = Rules(self.scenario, self.objects, self.regions, self.xy)
        self.t = 0.0

    def run_until(self, t, dt=0.05):
        events = []
        while self.t < t - 1e-9:
            self.t = round(self.t + dt, 9)
            events += self.objects.update(self.t, dt, self.xy)
            events += self.rules.apply(self.t)
        return events

    def sensors(self, robot):
        return self.rules.sensor_values(robot)

    def obj(self, oid):
        return self.objects.by_id[oid]


def kinds(events):
    return [(e.kind, e.object, e.robot) for e in events]


def test_waste_appears_near_r1_and_pick_then_drop_clear_it():
    w = World()
    assert w.sensors("R1") == {"Waste": False, "Carrying": False}
    events = w.run_until(2.0)
    assert kinds(events) == [("appeared", "waste1", "")]
    assert events[0].region == "House" and events[0].time == 2.0
    assert w.sensors("R1") == {"Waste": True, "Carrying": False}
    assert w.sensors("R2") == {"Mailbox": False}
    w.rules.set_actions("R1", {"Pick": True, "Fetch": False})
    events = w.run_until(2.05)
    assert kinds(events) == [("picked", "waste1", "R1")]
    assert events[0].detail == "R1.Pick (effects[0]): R1 holds it"
    assert w.sensors("R1") == {"Waste": False, "Carrying": True}
    w.xy["R1"] = (1.0, 1.0)                       # carried into the Dustbin region
    events = w.run_until(2.1)
    assert kinds(events) == [("moved", "waste1", "R1")]
    assert (w.obj("waste1").x, w.obj("waste1").y) == (1.0, 1.0)
    assert events[0].region == "Dustbin"
    w.rules.set_actions("R1", {"Pick": False, "Drop": True})
    events = w.run_until(2.15)
    assert kinds(events) == [("dropped", "waste1", "R1")]
    assert w.obj("waste1").state == GONE
    assert w.sensors("R1") == {"Waste": False, "Carrying": False}


def test_drop_needs_the_robot_in_the_dustbin():
    w = World()
    w.run_until(2.0)
    w.rules.set_actions("R1", {"Pick": True})
    w.run_until(2.05)
    w.rules.set_actions("R1", {"Pick": False, "Drop": True})
    assert w.run_until(3.0) == []                 # R1 stands in the House, not the Dustbin
    assert w.obj("waste1").holder == "R1"


def test_mail_delivered_then_fetched():
    w = World()
    w.run_until(5.0)
    assert w.sensors("R2") == {"Mailbox": True}
    w.rules.set_actions("R2", {"Deliver": True})
    events = w.run_until(5.05)
    assert kinds(events) == [("delivered", "mail1", "R2")]
    mail = w.obj("mail1")
    assert (mail.tag, mail.region) == ("delivered", "Mailbox")
    assert w.sensors("R2") == {"Mailbox": False}
    assert w.run_until(6.0) == []                 # Deliver still on, nothing left to deliver
    w.rules.set_actions("R1", {"Fetch": True})
    events = w.run_until(6.05)
    assert kinds(events) == [("fetched", "mail1", "R1")]
    assert (mail.holder, mail.tag) == ("R1", "fetched")


def test_the_thief_walks_through_the_gate_and_disappears():
    w = World()
    events = w.run_until(41.0)
    got = [(e.kind, e.region, e.detail) for e in events if e.object == "thief1"]
    assert got == [("appeared", "Yard", "appeared"),
                   ("moved", "Gate", "now in Gate"),
                   ("moved", "Yard", "now in Yard"),
                   ("moved", "Yard", "end of its path"),
                   ("disappeared", "Yard", "scenario time 40 s")]
    times = [e.time for e in events if e.object == "thief1"]
    # 3 m to the Gate's top edge at 0.4 m/s after appearing at 10 s: 10 + 2.01/0.4 ~ 15.05
    assert times[0] == 10.0 and times[1] == pytest.approx(15.05, abs=0.051)
    assert times[4] == 40.0


def test_thief_sensor_is_true_only_while_the_thief_is_in_the_gate():
    w = World()
    w.run_until(14.0)
    assert w.sensors("R3") == {"Thief": False}
    w.run_until(16.0)
    assert w.sensors("R3") == {"Thief": True}
    w.run_until(21.0)
    assert w.sensors("R3") == {"Thief": False}


def test_a_rising_effect_fires_once_per_rising_edge():
    w = World()
    w.run_until(15.1)                             # thief in the Gate near (11.3, 4.95)
    w.xy["R1"] = (6.5, 1.0)
    w.rules.set_actions("R1", {"Catch": True})    # the edge comes while R1 is far away
    assert w.run_until(15.15) == []
    w.xy["R1"] = (11.0, 5.0)                      # ... so coming close does not catch
    assert w.run_until(16.0) == []
    w.rules.set_actions("R1", {"Catch": False})
    w.rules.set_actions("R1", {"Catch": True})    # a pulse between two ticks still counts
    events = w.run_until(16.05)
    assert kinds(events) == [("caught", "thief1", "R1")], kinds(events)
    assert w.obj("thief1").state == GONE


def test_while_effects_act_as_soon_as_the_condition_holds():
    w = World()
    w.rules.set_actions("R3", {"CatchThief": True})
    events = w.run_until(16.0)
    caught = [e for e in events if e.kind == "caught"]
    # R3 at (10, 4): the thief comes within 2 m on its way down to the Gate
    assert len(caught) == 1 and caught[0].robot == "R3", kinds(events)
    assert np.hypot(caught[0].x - 10.0, caught[0].y - 4.0) <= 2.0


def test_all_applies_to_every_match(tmp_path):
    text = (f"regions: {DATA / 'rooms.regions.yaml'}\n"
            "robots: {R1: {pose: [3, 2, 0]}}\n"
            "objects:\n"
            "  - {id: a, type: waste, position: [3.5, 2]}\n"
            "  - {id: b, type: waste, position: [2.2, 2]}\n"
            "  - {id: c, type: waste, position: [5, 5]}\n"
            "effects:\n"
            "  - {robot: R1, action: Grab, do: pick, object: {within: 1.0}}\n"
            "  - {robot: R1, action: Sweep, do: remove, all: true, object: {type: waste}}\n")
    path = tmp_path / "s.yaml"
    path.write_text(text)
    w = World(path)
    w.run_until(0.05)
    w.rules.set_actions("R1", {"Grab": True})
    events = w.run_until(0.1)
    assert kinds(events) == [("picked", "a", "R1")]      # the nearest first, one per tick
    events = w.run_until(0.15)
    assert kinds(events) == [("picked", "b", "R1")]
    w.rules.set_actions("R1", {"Grab": False, "Sweep": True})
    events = w.run_until(0.2)
    assert sorted(kinds(events)) == [("removed", "a", "R1"), ("removed", "b", "R1"),
                                     ("removed", "c", "R1")]


def test_an_object_appears_near_a_robot_in_a_clear_direction(tmp_path):
    text = (f"regions: {DATA / 'rooms.regions.yaml'}\n"
            "robots: {R1: {pose: [3, 2, 0]}}\n"
            "objects:\n  - {id: w, type: waste, appear_at: 1, near: R1, distance: 0.6}\n")
    path = tmp_path / "s.yaml"
    path.write_text(text)
    w = World(path)
    w.xy["R1"] = (5.7, 2.0)                       # east of R1 (0.6 m) is the house wall
    blocked = {(round(5.7 + 0.6, 6), 2.0)}
    w.objects.is_clear = lambda x, y: (round(x, 6), round(y, 6)) not in blocked and x < 5.9
    events = w.run_until(1.0)
    assert kinds(events) == [("appeared", "w", "")]
    assert events[0].detail == "appeared near R1"
    obj = w.obj("w")
    assert (round(obj.x, 6), round(obj.y, 6)) == (5.7, 2.6), (obj.x, obj.y)   # north
    assert w.sensors("R1") == {}


@settings(max_examples=200, deadline=None)
@given(st.floats(-1, 13), st.floats(-1, 9))
def test_region_lookup_agrees_with_the_regions_module(x, y):
    regions = load_scenario(DATA / "rooms.scenario.yaml").regions
    index = RegionIndex(regions)
    want = regions.region_at(x, y) or ""
    assert index.region_at(x, y) == want
    for r in regions.regions:
        got = inside(x, y, r.polygon)
        assert got == bool(points_in_polygon(np.array([[x, y]]), r.polygon)[0])
