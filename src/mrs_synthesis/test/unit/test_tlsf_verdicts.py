"""SYNTCOMP's recorded status against the GR(1) verdict of the corpus instances that yield a
game (`mrs_synthesis.solver`).

A verdict may differ from SYNTCOMP's only where `game.notes` explains why the GR(1) reading
differs from the TLSF one (non-strict semantics with environment safety, or safety in
PRESET/GUARANTEE), and then only in the direction the note says; or where
``data/tlsf/status_disagreements.csv`` records the verdict and why SYNTCOMP's status is
not the TLSF file's. Every instance yields a game except the one the manifest flags as
outside GR(1). Only games with at most `MAX_VARIABLES` variables (inputs, outputs and the
rewrites' fresh variables) are solved here, to keep the test short; bench/tlsf_verdicts.py
solves all of them under a time limit.
"""

import csv
from pathlib import Path

import pytest
from tlsf_corpus import ROWS, load, needs_corpus

from mrs_synthesis import solver
from mrs_synthesis.errors import SpecErrors

MAX_VARIABLES = 40
KNOWN = [r for r in ROWS if r["expected_realizability"] in ("realizable", "unrealizable")]
DISAGREEMENTS = {r["expanded_file"]: r for r in csv.DictReader(
    open(Path(__file__).resolve().parent.parent / "data" / "tlsf" / "status_disagreements.csv"))}


@needs_corpus
@pytest.mark.parametrize("row", KNOWN, ids=[r["expanded_file"].split("/")[-1] for r in KNOWN])
def test_known_status_is_the_gr1_verdict(row):
    if "env_trans_X_output" in row["flags"].split():
        # outside GR(1) (an assumption on the next output); test_tlsf_games checks the error
        with pytest.raises(SpecErrors):
            _ = load(row["expanded_file"]).game
        pytest.skip("not GR(1): an assumption on the next output (manifest flag env_trans_X_output)")
    game = load(row["expanded_file"]).game
    if len(game.inputs) + len(game.outputs) > MAX_VARIABLES:
        pytest.skip(f"more than {MAX_VARIABLES} variables")
    got = "realizable" if solver.is_realizable(game) else "unrealizable"
    if row["expanded_file"] in DISAGREEMENTS:
        # a recorded disagreement pins the verdict exactly
        assert got == DISAGREEMENTS[row["expanded_file"]]["gr1_verdict"], got
        return
    want = row["expected_realizability"]
    if got == want:
        return
    # a difference is allowed only in the direction a note warns about
    artifact = "UNREALIZABLE here may be an artifact" if got == "unrealizable" else \
        "REALIZABLE here may be an artifact"
    assert any(artifact in n for n in game.notes), (got, want, game.notes)


@needs_corpus
def test_recorded_disagreements_name_known_instances_and_differ_from_their_status():
    status = {r["expanded_file"]: r["expected_realizability"] for r in KNOWN}
    for rel, rec in DISAGREEMENTS.items():
        assert rel in status, rel
        assert rec["gr1_verdict"] in ("realizable", "unrealizable"), rec
        assert rec["gr1_verdict"] != status[rel], (rel, status[rel])
        assert rec["why"].strip(), rel
