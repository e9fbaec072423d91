"""The SYNTCOMP GR(1) corpus (../shared/bench/tlsf, see tlsf_corpus.py): every file loads,
and every original read with the manifest's parameters equals SyFCo's expansion of it."""

import collections
import importlib.util
import sys
from pathlib import Path

import pytest

from mrs_synthesis.tlsf.evaluate import SECTIONS


def _corpus_module():
    """tlsf_corpus.py beside this file, imported once (pytest's importlib mode does not put
    the test directory on sys.path)."""
    if "tlsf_corpus" not in sys.modules:
        path = Path(__file__).with_name("tlsf_corpus.py")
        spec = importlib.util.spec_from_file_location("tlsf_corpus", path)
        sys.modules["tlsf_corpus"] = module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    return sys.modules["tlsf_corpus"]


_corpus = _corpus_module()
FILES = _corpus.FILES
ROWS = _corpus.ROWS
load = _corpus.load
needs_corpus = _corpus.needs_corpus
row_params = _corpus.row_params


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
