"""TLSF to GR(1) games: the sections' mapping, the semantics notes, and every instance of the
SYNTCOMP corpus yielding a game, except the one the manifest flags as outside GR(1), which
gets a positioned explanation."""

from pathlib import Path

import pytest
from tlsf_corpus import ROOT, ROWS, TLSF, load, needs_corpus

from mrs_synthesis.errors import Source, SpecErrors
from mrs_synthesis.logic.formula import to_text
from mrs_synthesis.tlsf import load_source, load_tlsf_games
from mrs_synthesis.tlsf.spec import environment_safety

DATA = Path(__file__).resolve().parent.parent / "data" / "tlsf"


def spec_of(main, semantics="Mealy"):
    text = (f'INFO {{ TITLE: "t" DESCRIPTION: "d" SEMANTICS: {semantics} TARGET: Mealy }}\n'
            f"MAIN {{\n{main}\n}}\n")
    return load_source(Source(text, "g.tlsf"))


ARBITER = ("INPUTS { r; } OUTPUTS { g; } INITIALLY { !r; } PRESET { !g; }\n"
           "REQUIRE { r && !g -> X r; } ASSUME { G F !r; }\n"
           "ASSERT { g -> X !g; } GUARANTEE { G F (r -> g); }")


def texts(conjuncts):
    return [to_text(c.formula) for c in conjuncts]


def test_sections_become_the_parts_of_the_game():
    game = spec_of(ARBITER, "Mealy,Strict").game
    assert (game.inputs, game.outputs) == (["r"], ["g"])
    assert texts(game.env_init) == ["!r"]
    assert texts(game.sys_init) == ["!g"]
    assert texts(game.env_safety) == ["r && !g -> X r"]
    assert texts(game.sys_safety) == ["g -> X !g"]
    assert texts(game.env_justice) == ["!r"]
    assert texts(game.sys_justice) == ["r -> g"]
    assert game.notes == [], game.notes       # strict: the GR(1) reading is TLSF's
    assert str(game.sys_safety[0].span) == "g.tlsf:5:10", game.sys_safety[0].span
    assert game.sys_safety[0].text == "g -> X !g"


def test_non_strict_environment_safety_is_noted():
    game = spec_of(ARBITER).game
    assert len(game.notes) == 1, game.notes
    assert game.notes[0].startswith("g.tlsf: non-strict semantics with environment safety "
                                    "(e.g. g.tlsf:4:11)"), game.notes[0]


def test_preset_and_guarantee_safety_are_noted_when_the_environment_has_safety():
    game = spec_of("INPUTS { r; } OUTPUTS { g; } REQUIRE { r -> X r; }\n"
                   "PRESET { G (g -> X g); } GUARANTEE { G (r -> g); }", "Strict,Mealy").game
    assert [n.split(": ", 1)[1][:40] for n in game.notes] == [
        "the safety guarantee at g.tlsf:4:38 hold",
        "the PRESET safety at g.tlsf:4:10 must ho"], game.notes


def test_no_note_without_environment_safety():
    game = spec_of("INPUTS { r; } OUTPUTS { g; } ASSERT { r -> g; } GUARANTEE { G (g -> X g); }").game
    assert game.notes == [], game.notes


def test_environment_safety_on_current_inputs_binds_the_next_move():
    # G p over current inputs is p now and X p at every step: the game then forbids the
    # environment's move that breaks p, instead of noticing it one step later.
    game = spec_of("INPUTS { a; b; } OUTPUTS { l; }\n"
                   "ASSUME { G (!a || !b); G ((a || b) && (l -> X a)); }\n"
                   "ASSERT { X a -> (X l <-> X b); }").game
    assert texts(game.env_init) == ["!a || !b", "a || b"], texts(game.env_init)
    assert texts(game.env_safety) == ["X(!a || !b)", "X(a || b)", "l -> X a"], texts(game.env_safety)
    assert {str(c.span) for c in game.env_safety} == {"g.tlsf:4:10", "g.tlsf:4:24"}


def test_rewrites_apply_and_auxiliary_outputs_are_listed():
    game = spec_of("INPUTS { r; } OUTPUTS { g; } GUARANTEE { G (r -> F g); }").game
    assert game.outputs[:1] == ["g"] and len(game.auxiliary) == 1, (game.outputs, game.auxiliary)
    assert game.outputs[1:] == game.auxiliary
    assert game.check_scopes() == []


def test_a_guarantee_about_inputs_only_is_allowed_in_tlsf():
    game = spec_of("INPUTS { r; } OUTPUTS { g; } GUARANTEE { G F r; }").game
    assert texts(game.sys_justice) == ["r"]


def test_not_gr1_is_explained_at_the_formula():
    spec = spec_of("INPUTS { r; } OUTPUTS { g; }\nGUARANTEE { F G g; }")
    with pytest.raises(SpecErrors) as info:
        _ = spec.game
    err = info.value.errors[0]
    assert "F G p (eventually always) is not GR(1)" in err.message, err.message
    assert (err.span.line, err.span.col) == (4, 13), str(err)


def test_load_tlsf_games_gives_one_game():
    games = load_tlsf_games(DATA / "features.tlsf")
    assert [g.name for g in games] == ["features"], games
    assert games[0].source == str(DATA / "features.tlsf")


# --- the corpus ---------------------------------------------------------------------------

# Assumptions like G(cancel -> X(go || X go)) are environment safety (with deeper X); the
# manifest's env_safety column counts them as none.
ENV_SAFETY_BEYOND_MANIFEST = {
    "expanded/lily__lilydemo04.basic.tlsf", "expanded/lily__lilydemo04_modified.basic.tlsf",
    "expanded/lily__lilydemo05.basic.tlsf", "expanded/lily__lilydemo06.basic.tlsf",
    "expanded/lily__lilydemo07.basic.tlsf",
}


@needs_corpus
@pytest.mark.parametrize("row", ROWS, ids=[r["expanded_file"].split("/")[-1] for r in ROWS])
def test_every_instance_yields_a_game_unless_the_manifest_flags_it(row):
    spec = load(row["expanded_file"])
    path = str(TLSF / row["expanded_file"])
    has_env_safety = bool(environment_safety(spec))
    expected = (row["env_safety"] == "True") != (row["expanded_file"] in ENV_SAFETY_BEYOND_MANIFEST)
    assert has_env_safety == expected, (has_env_safety, row["env_safety"])
    if "env_trans_X_output" in row["flags"].split():
        # the one instance outside GR(1): an assumption on the next output
        with pytest.raises(SpecErrors) as info:
            _ = spec.game
        for err in info.value.errors:
            assert err.span is not None and err.span.path == path, str(err)
            assert err.source_line.strip(), str(err)
            assert "this assumption constrains the next value of" in err.message, str(err)
        return
    game = spec.game
    assert game.inputs == spec.inputs
    assert game.outputs == spec.outputs + game.auxiliary
    assert game.check_scopes() == []
    noted = any("semantics with environment safety" in n for n in game.notes)
    assert noted == (has_env_safety and not spec.strict and bool(spec.sections["ASSERT"])), game.notes


# --- the README's examples -------------------------------------------------------------------

def _readme_block(section):
    text = (ROOT / "docs" / "language.md").read_text() + (ROOT / "docs" / "synthesis.md").read_text()
    body = text.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    return body.split("```python\n", 1)[1].split("```", 1)[0]


def test_readme_tlsf_and_export_examples_run(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    scope = {}
    exec(_readme_block("TLSF input"), scope)
    spec, game = scope["spec"], scope["game"]
    assert (spec.info.title, spec.semantics, spec.strict) == ("Arbiter", "Mealy", True)
    assert spec.inputs == ["r_0", "r_1", "r_2", "r_3"], spec.inputs
    assert len(game.sys_justice) == 4 and game.auxiliary, game
    scope["games"] = [game]
    monkeypatch.chdir(tmp_path)
    exec(_readme_block("Exports"), scope)
    assert load_tlsf_games(tmp_path / "R1.tlsf")[0].inputs == spec.inputs
    assert "[SYS_LIVENESS]" in (tmp_path / "R1.slugsin").read_text()
    assert (tmp_path / "out" / "arbiter.tlsf").is_file()
