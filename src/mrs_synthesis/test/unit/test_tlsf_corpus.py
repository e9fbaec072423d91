"""The SYNTCOMP GR(1) corpus (../shared/bench/tlsf, see tlsf_corpus.py): every file loads,
and every original read with the manifest's parameters equals SyFCo's expansion of it."""

import collections

import pytest
from tlsf_corpus import FILES, ROWS, load, needs_corpus, row_params

from mrs_synthesis.tlsf.evaluate import SECTIONS


@needs_corpus
def test_the_corpus_is_all_there():
    assert len(FILES) == 269, len(FILES)
    assert len(ROWS) == 155, len(ROWS)
    assert {r["file"] for r in ROWS} | {r["expanded_file"] for r in ROWS} == set(FILES)


@needs_corpus
@pytest.mark.parametrize("rel", FILES)
def test_every_file_loads(rel):
    spec = load(rel)
    rows = [r for r in ROWS if rel in (r["file"], r["expanded_file"])]
    assert rows, rel
    names = {k for r in rows for k in row_params(r)} if not rel.startswith("expanded/") else set()
    assert names <= set(spec.parameters), (names, spec.parameters)
    if not names:
        counts = {(int(r["n_inputs"]), int(r["n_outputs"])) for r in rows}
        assert counts == {(len(spec.inputs), len(spec.outputs))}, counts


@needs_corpus
@pytest.mark.parametrize("row", ROWS, ids=[r["expanded_file"].split("/")[-1] for r in ROWS])
def test_original_with_parameters_equals_syfcos_expansion(row):
    params = row_params(row)
    original = load(row["file"], params or None)
    expanded = load(row["expanded_file"])
    assert original.parameters.items() >= params.items(), original.parameters
    # SyFCo lists signals in its own order; the sets must agree, and the manifest's counts
    assert sorted(original.inputs) == sorted(expanded.inputs)
    assert sorted(original.outputs) == sorted(expanded.outputs)
    assert (len(expanded.inputs), len(expanded.outputs)) == (int(row["n_inputs"]), int(row["n_outputs"]))
    for section in SECTIONS:
        got = collections.Counter(i.formula for i in original.sections[section])
        want = collections.Counter(i.formula for i in expanded.sections[section])
        assert got == want, (section, [str(f) for f in got - want][:2], [str(f) for f in want - got][:2])
    words = set(row["semantics"].split(","))
    assert {expanded.semantics} | ({"Strict"} if expanded.strict else set()) == words, words
    assert (original.semantics, original.strict) == (expanded.semantics, expanded.strict)
