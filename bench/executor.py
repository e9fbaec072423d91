"""Benchmark: time per executor step against automaton size, indexed lookup vs the paper's scan.

Algorithm 1 of Zhao et al. finds the next state by scanning the current state's successors
for the one whose inputs equal the observed ones; mrs_executor looks it up in a per-state
index on the input valuation. Both run here on the same random automata, in one run:

- sizes 10 to 100,000 states; an automaton of N states has k inputs and s successors per
  state (all distinct input valuations), growing with N as synthesized strategies do when
  propositions are added: (N, k, s) = (10, 2, 4), (100, 4, 16), (1000, 6, 32),
  (10000, 8, 64), (100000, 10, 64); four outputs, no regions (no navigation);
- a step is what the executor does per sensed input change: record the k inputs
  (`Runtime.observe`), Algorithm 1's lookup and transition (`Runtime.step`), and the end
  of the actions (`Runtime.actions_done`), along a random walk prepared beforehand;
- `step_us`: median over 5 repeats of the mean time per step [us]; `lookup_us`: the
  successor search alone (`Automaton.successor` / `scan_successor`) [us];
  `load_s`: reading and checking the file with `load_automaton` [s].

Rows: case `states=N,lookup=indexed|scan`, metrics `step_us`, `lookup_us`; case `states=N`,
metric `load_s`. Target: step_us under 50 us at 100,000 states, indexed.
Run: bench/run executor [--quick]
"""

import json
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

from common import Results  # bench/ is on the path: bench/run runs python bench/executor.py

from mrs_executor.automaton import load_automaton
from mrs_executor.runtime import Runtime
from mrs_synthesis.automaton import FORMAT

SIZES = [(10, 2, 4), (100, 4, 16), (1000, 6, 32), (10000, 8, 64), (100000, 10, 64)]
OUTPUTS = ["a0", "a1", "a2", "a3"]
REPEATS = 5


def random_automaton(n, k, s, rng):
    """An automaton-file document: n states, k inputs, s successors per state."""
    inputs = [f"R2.p{i}" for i in range(k)]
    keys = [i % (1 << k) for i in range(n)]
    rng.shuffle(keys)
    by_key = {}
    for sid, key in enumerate(keys):
        by_key.setdefault(key, []).append(sid)
    states = []
    for sid, key in enumerate(keys):
        succ = [rng.choice(by_key[x]) for x in rng.sample(range(1 << k), s)]
        states.append({
            "id": sid,
            "inputs": {name: bool(key >> i & 1) for i, name in enumerate(inputs)},
            "outputs": {name: rng.random() < 0.5 for name in OUTPUTS},
            "region": None, "goal": rng.randrange(2), "successors": succ})
    return {"format": FORMAT, "robot": "R1", "semantics": "sync",
            "spec": {"path": "random", "sha256": ""}, "inputs": inputs, "outputs": OUTPUTS,
            "auxiliary": [], "regions": [], "initial": [states[0]["id"]], "states": states,
            "assumptions": []}


def walk(automaton, start, steps, rng):
    """Input valuations of a random run from `start`, and the state it ends in."""
    state = automaton.states[start]
    run = []
    for _ in range(steps):
        state = automaton.states[rng.choice(state.successors)]
        run.append(automaton.valuation(state.key))
    return run, state.id


def started_runtime(automaton, lookup):
    rt = Runtime(automaton, lookup=lookup)
    first = automaton.states[automaton.initial[0]]
    for name, value in automaton.valuation(first.key).items():
        rt.observe(name, value, 0.0)
    rt.step(0.0, "start")
    rt.actions_done(True, "", 0.0)
    if rt.current is not first:
        raise AssertionError(f"runtime did not start in state {first.id}")
    return rt


def time_steps(automaton, lookup, run, end):
    """Median over REPEATS of the mean time of one executor step [us]."""
    per_repeat = len(run) // REPEATS
    times = []
    rt = started_runtime(automaton, lookup)
    for r in range(REPEATS):
        chunk = run[r * per_repeat:(r + 1) * per_repeat]
        observe, step, done = rt.observe, rt.step, rt.actions_done
        t0 = time.perf_counter()
        for values in chunk:
            for name, value in values.items():
                observe(name, value, 1.0)
            step(1.0, "input")
            done(True, "", 1.0)
        times.append((time.perf_counter() - t0) / len(chunk) * 1e6)
    if rt.current.id != end:
        raise AssertionError(f"{lookup}: the run ended in {rt.current.id}, expected {end}")
    return statistics.median(times)


def time_lookup(automaton, lookup, start, run):
    """Mean time of the successor search alone along `run` [us]."""
    states = [automaton.states[start]]
    for values in run[:-1]:
        states.append(automaton.successor(states[-1], automaton.input_key(values)))
    if lookup == "indexed":
        keys = [automaton.input_key(v) for v in run]
        search, args = automaton.successor, keys
    else:
        search, args = automaton.scan_successor, [tuple(v[n] for n in automaton.inputs) for v in run]
    t0 = time.perf_counter()
    for state, arg in zip(states, args):
        search(state, arg)
    return (time.perf_counter() - t0) / len(run) * 1e6


def main():
    quick = "--quick" in sys.argv
    steps = 2000 if quick else 20000
    rng = random.Random(1)
    results = Results("executor")
    for n, k, s in SIZES[:3] if quick else SIZES:
        doc = random_automaton(n, k, s, rng)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "R1.automaton.json"
            path.write_text(json.dumps(doc))
            del doc
            t0 = time.perf_counter()
            automaton = load_automaton(path, robot="R1")
            load_s = time.perf_counter() - t0
        start = automaton.initial[0]
        run, end = walk(automaton, start, steps, rng)
        step_us = {lk: time_steps(automaton, lk, run, end) for lk in ("indexed", "scan")}
        lookup_us = {lk: time_lookup(automaton, lk, start, run) for lk in ("indexed", "scan")}
        extra = {"inputs": k, "successors": s}
        for lk in ("indexed", "scan"):
            peer = {"peer": "scan", "peer_value": round(step_us["scan"], 3)} if lk == "indexed" else {}
            results.add(f"states={n},lookup={lk}", "step_us", round(step_us[lk], 3), "us",
                        **peer, **extra)
            results.add(f"states={n},lookup={lk}", "lookup_us", round(lookup_us[lk], 3), "us",
                        **extra)
        results.add(f"states={n}", "load_s", round(load_s, 3), "s", **extra)
        del automaton, run
    results.write()


if __name__ == "__main__":
    main()
