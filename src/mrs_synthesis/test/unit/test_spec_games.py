"""The games of .mrs robots: inputs and outputs in order, location variable, topology and
mutex conjuncts, and independence from the other robots' formulas."""

from pathlib import Path

from mrs_synthesis.logic.formula import to_text
from mrs_synthesis.spec import loads_mrs

DATA = Path(__file__).resolve().parent.parent / "data" / "spec"
ROOMS = str(DATA / "maps" / "rooms.yaml")

TWO = """
main M { env { go; } sys { beep; } gar { !beep; G(go -> X beep); GF C; } }
main W { env { M.beep; M.A; } sys { light; } gar { G(X M.B -> X light); G(M.C -> !light); } }
"""


def test_inputs_outputs_and_location_of_a_mobile_robot():
    spec = loads_mrs(TWO, map_path=ROOMS)
    m, w = spec.robots
    assert (m.mobile, w.mobile) == (True, False)
    assert m.game.inputs == ["go"] and m.game.outputs == ["beep", "loc@0", "loc@1"]
    assert m.game.region_var().values == ["A", "B", "C"]
    assert w.game.inputs == ["M.beep", "M.A", "M.B", "M.C"], w.game.inputs
    assert w.remote_inputs == ["M.beep", "M.A", "M.B", "M.C"]
    assert w.game.visible_outputs == ["light"] and m.game.visible_outputs == ["beep"]
    assert spec.regions.adjacency["B"] == {"A", "C"} and spec.map_path == ROOMS


def test_all_regions_mentioned_means_exactly_one_holds():
    w = loads_mrs(TWO, map_path=ROOMS).robot("W").game
    assert [(c.origin, to_text(c.formula)) for c in w.env_init] == [
        ("mutex", "!(M.A && M.B) && !(M.A && M.C) && !(M.B && M.C) && (M.A || M.B || M.C)")]
    assert [c.text for c in w.env_safety] == ["M is in exactly one of M.A, M.B, M.C"]


def test_topology_allows_only_adjacent_moves():
    m = loads_mrs(TWO, map_path=ROOMS).robot("M").game
    moves = [to_text(c.formula) for c in m.sys_safety if c.origin == "topology"]
    assert moves == ["!(X loc@0 && X loc@1)", "A -> X A || X B", "B -> X B || X A || X C",
                     "C -> X C || X B"], moves


def test_a_robot_that_mentions_no_region_does_not_move():
    spec = loads_mrs("main R { sys { a; } gar { GF a; } }", map_path=ROOMS)
    (r,) = spec.robots
    assert not r.mobile and r.game.outputs == ["a"] and r.game.int_vars == []


def test_a_game_depends_on_the_other_robots_only_through_names():
    changed = TWO.replace("G(X M.B -> X light); G(M.C -> !light);", "GF light;")
    before = loads_mrs(TWO, map_path=ROOMS).robot("M").game
    after = loads_mrs(changed, map_path=ROOMS).robot("M").game
    assert [(p, [to_text(c.formula) for c in cs]) for p, cs in before.parts()] == \
        [(p, [to_text(c.formula) for c in cs]) for p, cs in after.parts()]
