"""Every input reader on a few hundred mutated real input files (`fuzz_readers`): none may
crash (a traceback, or its worker dying under the memory cap) or hang, and every error
names a file of the case. The cases are seeded, so a failure here is reproducible
(`fuzz_readers.case_bytes`); `bench/run fuzz N` runs many more. And the fuzzer itself
tells crashes, hangs, deaths and unnamed errors apart."""

import os

import pytest
from fuzz_readers import Reader, _copy, fuzz, readers, table_lines

from mrs_synthesis.errors import MrsError

CASES = 150          # per reader
SEED = 14
NAMES = sorted(readers())


@pytest.fixture(scope="module")
def results():
    return fuzz(cases=CASES, seed=SEED, workers=2, timeout=30.0, memory=2 << 30)


@pytest.mark.parametrize("name", NAMES)
def test_a_reader_survives_its_fuzzed_cases(results, name):
    r = results[name]
    report = "\n".join(table_lines({name: r}) + [f"{k}: cases {v[:5]}" for k, v in r.findings.items()])
    assert r.cases == CASES, report
    assert (r.counts["crash"], r.counts["hang"], r.counts["unnamed"]) == (0, 0, 0), report
    assert r.findings == {}, report
    if name == "mission_cache":        # the runner recovers from every bad cache itself
        assert r.counts["accepted"] == CASES, report
    else:                              # the cases reach the errors and the readers' insides
        assert r.counts["rejected"] >= CASES // 3 and r.counts["accepted"] >= 1, report


def _raise(directory, name):
    return 1 / 0


def _spin(directory, name):
    while True:         # a hang burns CPU time, which is what the fuzzer measures
        pass


def _die(directory, name):
    os._exit(3)


def _bomb(directory, name):
    return bytearray(64 << 30)


def _named(directory, name):
    raise MrsError(f"{os.path.join(directory, name)}: error: bad")


def _unnamed(directory, name):
    raise MrsError("error: bad")


def test_the_fuzzer_tells_crashes_hangs_deaths_and_unnamed_errors_apart():
    table = {r.name: r for r in (
        Reader(name, ("x.txt",), _copy(("x.txt", b"a b c\n")), load)
        for name, load in (("raises", _raise), ("spins", _spin), ("dies", _die),
                           ("bomb", _bomb), ("named", _named), ("unnamed", _unnamed)))}
    got = fuzz(cases=2, seed=1, workers=2, timeout=2.0, memory=512 << 20, table=table)
    assert {n: dict(r.counts) for n, r in got.items()} == {
        "raises": {"crash": 2}, "spins": {"hang": 2}, "dies": {"crash": 2},
        "bomb": {"crash": 2}, "named": {"rejected": 2}, "unnamed": {"unnamed": 2}}
    line = _raise.__code__.co_firstlineno + 1
    assert list(got["raises"].findings) == [
        f"crash: ZeroDivisionError at src/mrs_mission/test/unit/test_fuzz.py:{line}: division by zero"]
    assert list(got["dies"].findings) == ["crash: worker died (exit status 3)"]
    assert list(got["bomb"].findings)[0].startswith("crash: MemoryError at ")
    assert list(got["spins"].findings) == ["hang: over 2 s"]
