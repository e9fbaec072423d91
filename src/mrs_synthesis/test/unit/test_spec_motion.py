"""The fast/slow game of a .mrs robot (spec.motion): its variables, the motion parts, how
region names are read, and what that means for realizability."""

import itertools
import os

import pytest

from mrs_synthesis.errors import MrsError
from mrs_synthesis.logic.formula import evaluate, to_text
from mrs_synthesis.solver import is_realizable
from mrs_synthesis.spec import load_mrs, loads_mrs, parse_formula
from mrs_synthesis.spec.motion import Reader, command_var, sensed_var

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
HOME = os.path.join(ROOT, "maps", "home.yaml")
REGIONS = ["Yard", "Gate", "Outside", "Postbox", "Dustbin"]


def spec(body, semantics="fastslow"):
    return loads_mrs(f'map "{HOME}";\n' + body, os.path.join(ROOT, "specs", "t.mrs"),
                     semantics=semantics)


def read(text, kind="guarantee", remote=("R2.Postbox",)):
    r = Reader(REGIONS, remote, sensed_var(REGIONS), command_var(REGIONS))
    f = getattr(r, kind)(parse_formula(text))
    return to_text(f), sorted(r.used)


# --- reading formulas --------------------------------------------------------------------------

READINGS = [
    # a region in a positive propositional part: every region the robot may really be in
    ("G(Drop -> Dustbin)", "G((Drop -> Dustbin@loc) && (Drop -> Dustbin@goto))"),
    ("G !Yard", "G(!Yard@loc && !Yard@goto)"),
    ("GF Yard", "G F(Yard@loc && Yard@goto)"),
    # the trigger of a response is negative: some region will do
    ("G(Yard -> F Drop)", "G(Yard@loc || Yard@goto -> F Drop)"),
    ("G(Drop -> F(Dustbin && Drop))", "G(Drop -> F(Dustbin@loc && Drop && Dustbin@goto && Drop))"),
    # X: the choice is made per step (4 instances for two steps)
    ("G(Yard -> X !Gate)",
     "G((Yard@loc -> X !Gate@loc) && (Yard@loc -> X !Gate@goto) && (Yard@goto -> X !Gate@loc)"
     " && (Yard@goto -> X !Gate@goto))"),
    ("G(Patrol <-> Yard)", "G((Patrol <-> Yard@loc) && (Patrol <-> Yard@goto))"),
    # without a region of its own a formula is unchanged
    ("G(X Waste -> X Pick)", "G(X Waste -> X Pick)"),
]


@pytest.mark.parametrize("text,want", READINGS, ids=[r[0] for r in READINGS])
def test_own_regions_are_read_over_the_sensed_and_the_commanded_region(text, want):
    got, used = read(text)
    assert (got, used) == (want, []), got


def test_another_robots_region_is_read_by_polarity():
    # negatively (a trigger): R2 may be in the postbox; positively: it certainly is
    assert read("G(X R2.Postbox -> X !Deliver)") == \
        ("G(X R2.Postbox -> X !Deliver)", ["R2.Postbox"])
    assert read("G(Deliver -> R2.Postbox)") == ("G(Deliver -> R2.Postbox@in)", ["R2.Postbox@in"])
    assert read("G(Fetch && X !R2.Postbox -> X Fetch)") == \
        ("G(Fetch && X !R2.Postbox@in -> X Fetch)", ["R2.Postbox@in"])
    got, used = read("G(a <-> R2.Postbox)")
    assert got == "G((a -> R2.Postbox@in) && (R2.Postbox -> a))" and used == \
        ["R2.Postbox", "R2.Postbox@in"], got


def test_assumptions_are_read_the_same_way():
    assert read("G(Postbox -> X !R2.Postbox)", "assumption") == \
        ("G((Postbox@loc -> X !R2.Postbox) && (Postbox@goto -> X !R2.Postbox))", ["R2.Postbox"])


def test_the_reading_is_sound_for_every_true_region():
    """A guarantee that holds on the game's reading holds wherever the robot really is in
    the state: in the sensed region or the commanded one (or between them, in no region)."""
    formulas = ["Drop -> Dustbin", "!Yard", "Patrol <-> Yard", "Drop -> Dustbin || Outside",
                "(Yard || Gate) && !Drop"]
    for text in formulas:
        got = Reader(REGIONS, (), sensed_var(REGIONS), command_var(REGIONS)).guarantee(
            parse_formula(text))
        f = parse_formula(text)
        for sensed, goto, drop, patrol in itertools.product(REGIONS, REGIONS, (0, 1), (0, 1)):
            vals = {"Drop": bool(drop), "Patrol": bool(patrol)}
            vals.update({f"{r}@loc": r == sensed for r in REGIONS})
            vals.update({f"{r}@goto": r == goto for r in REGIONS})
            if not evaluate(got, vals):
                continue
            for truth in {sensed, goto, None}:
                if truth is None and sensed == goto:
                    continue       # a robot told to stay stays inside its region
                world = {"Drop": bool(drop), "Patrol": bool(patrol)}
                world.update({r: r == truth for r in REGIONS})
                if truth is None and not evaluate(f, world):
                    continue       # between regions: only what holds in no region is claimed
                assert evaluate(f, world), (text, sensed, goto, truth, vals)


# --- the game ----------------------------------------------------------------------------------

def test_the_game_has_a_commanded_and_a_sensed_region():
    s = spec("main R1 { env { Waste; } sys { Pick; } asm { !Waste; } "
             "gar { Yard; !Pick; G(Pick -> Yard); GF Gate; } }")
    g = s.robot("R1").game
    assert g.semantics == "fastslow" and s.semantics == "fastslow"
    assert g.inputs == ["Waste", "loc@0", "loc@1", "loc@2", "loc@inside"], g.inputs
    assert g.outputs == ["Pick", "goto@0", "goto@1", "goto@2"], g.outputs
    assert (g.sensed_var().values, g.region_var().name) == (REGIONS, "goto")
    assert g.visible_inputs == ["Waste"] and g.visible_outputs == ["Pick"]
    # the start region is where the robot is placed: an initial assumption
    assert [(c.text, to_text(c.formula)) for c in g.env_init if c.origin == "spec"] == \
        [("!Waste", "!Waste"), ("Yard", "Yard@loc")]
    motion = [c.text for c in g.all_conjuncts() if c.origin == "motion"]
    assert "R1 leaves Yard only for the region it is commanded to (Gate), arriving inside it" \
        in motion
    assert "R1 keeps its motion command while it is between regions" in motion
    assert [c.text for c in g.env_justice] == \
        ["R1 gets inside the region it is commanded to, unless the command changes"]


def test_a_robot_cannot_evade_in_no_time():
    """Leaving the yard the instant a thief is seen is realizable in the paper's
    synchronous game and not when moving takes time."""
    body = ("main R1 { env { Thief; } sys { Beep; } asm { !Thief; GF !Thief; } "
            "gar { Yard; !Beep; G(X Thief -> X !Yard); GF Yard; } }")
    sync, slow = spec(body, "sync").robot("R1").game, spec(body).robot("R1").game
    assert is_realizable(sync, init="robotics") and not is_realizable(slow, init="robotics")


def test_an_action_tied_to_a_region_is_off_while_the_robot_moves():
    """`G(Patrol <-> Yard)` cannot hold at every instant of a move out of the yard (the
    action would have to switch exactly at the border): unrealizable when the robot must
    leave; `G(Patrol -> Yard)` is fine."""
    base = ("main R1 { sys { Patrol; } gar { Yard; Patrol; G(Patrol {op} Yard); GF Patrol; "
            "GF Gate; } }")
    assert not is_realizable(spec(base.replace("{op}", "<->")).robot("R1").game, init="robotics")
    assert is_realizable(spec(base.replace("{op}", "->")).robot("R1").game, init="robotics")
    assert is_realizable(spec(base.replace("{op}", "<->"), "sync").robot("R1").game,
                         init="robotics")


def test_other_robots_readings_become_inputs_with_their_mutex():
    s = load_mrs(os.path.join(ROOT, "specs", "home_service.mrs"), semantics="fastslow")
    g = s.robot("R1").game
    assert g.visible_inputs == ["Waste", "R2.InformR1_mail", "R3.InformR1_Thief",
                                "R2.Postbox", "R2.Postbox@in"], g.visible_inputs
    (mutex,) = [to_text(c.formula) for c in g.env_init if c.origin == "mutex"]
    assert mutex == "R2.Postbox@in -> R2.Postbox", mutex


def test_unknown_semantics_is_an_error():
    with pytest.raises(MrsError, match="unknown semantics `slow`; the semantics are sync, fastslow"):
        spec("main R1 { sys { a; } gar { GF a; } }", "slow")
