"""The SYNTCOMP corpus for the TLSF tests: where it is, its manifest, and a per-session
cache of loaded files (the corpus is large; several test modules read the same files).

The corpus lives outside the repository: ``$MRS_BENCH_DIR`` or ``../shared/bench`` beside
the workspace (or ``/work/shared/bench``); without it the corpus tests are skipped.
"""

import csv
from pathlib import Path

import pytest
from solver_helpers import bench_dir

from mrs_synthesis.tlsf import load_tlsf

ROOT = Path(__file__).resolve().parents[4]    # the workspace
_BENCH = bench_dir("tlsf")
TLSF = _BENCH / "tlsf" if _BENCH else None
FILES = sorted(str(p.relative_to(TLSF)) for p in TLSF.rglob("*.tlsf")) if TLSF else []
ROWS = list(csv.DictReader(open(TLSF / "manifest.csv"))) if TLSF else []
needs_corpus = pytest.mark.skipif(TLSF is None, reason="the SYNTCOMP corpus (../shared/bench) is absent")

_loaded = {}


def load(rel, params=None):
    """The `TlsfSpec` of corpus file `rel` with `params`, loaded once per session."""
    key = (rel, tuple(sorted((params or {}).items())))
    if key not in _loaded:
        _loaded[key] = load_tlsf(TLSF / rel, params or None)
    return _loaded[key]


def row_params(row):
    """The parameters of a manifest row (``n=3;u=2``) as a dict."""
    return {k: int(v) for k, v in (kv.split("=") for kv in row["parameters"].split(";") if kv)}


def family(rel):
    """The benchmark family of a corpus file: its name up to the first ``__``."""
    return Path(rel).name.split("__")[0]
