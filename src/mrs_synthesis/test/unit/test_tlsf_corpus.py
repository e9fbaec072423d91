"""The SYNTCOMP GR(1) corpus (../shared/bench/tlsf): every file loads, and every original
read with the manifest's parameters equals SyFCo's expansion of it.

The corpus lives outside the repository: ``$MRS_BENCH_DIR`` or ``../shared/bench`` beside
the workspace (or ``/work/shared/bench``); without it these tests are skipped.
"""

import collections
import csv
import os
from pathlib import Path

import pytest

from mrs_synthesis.tlsf import load_tlsf
from mrs_synthesis.tlsf.evaluate import SECTIONS


def _bench_dir():
    root = Path(__file__).resolve().parents[4]
    for candidate in (os.environ.get("MRS_BENCH_DIR"), root.parent / "shared" / "bench",
                      "/work/shared/bench"):
        if candidate and (Path(candidate) / "tlsf" / "manifest.csv").is_file():
            return Path(candidate)
    return None


BENCH = _bench_dir()
TLSF = BENCH / "tlsf" if BENCH else None
FILES = sorted(str(p.relative_to(TLSF)) for p in TLSF.rglob("*.tlsf")) if TLSF else []
ROWS = list(csv.DictReader(open(TLSF / "manifest.csv"))) if TLSF else []
needs_corpus = pytest.mark.skipif(TLSF is None, reason="the SYNTCOMP corpus (../shared/bench) is absent")

_loaded = {}


def load(rel, params=None):
    """Each (file, parameters) once per session: the corpus is large."""
    key = (rel, tuple(sorted((params or {}).items())))
    if key not in _loaded:
        _loaded[key] = load_tlsf(TLSF / rel, params)
    return _loaded[key]


def row_params(row):
    return {k: int(v) for k, v in (kv.split("=") for kv in row["parameters"].split(";") if kv)}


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
