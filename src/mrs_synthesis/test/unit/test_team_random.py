"""The team check against a brute-force explicit product written here, on random small
two-robot specs: the same reachable team states and the same findings.

The brute force follows the README's definitions literally: plain dicts and sets, the
formula module's `evaluate`, successors found by scanning, components by forward and
backward reachability, and the compassion refinement by recursion.
"""

import itertools
import random

import pytest

from mrs_synthesis.logic.formula import evaluate, variables
from mrs_synthesis.solver import solve
from mrs_synthesis.spec import loads_mrs
from mrs_synthesis.strategy import explicit_strategy
from mrs_synthesis.team import check_team

SPECS = 30

ASM = {
    "A": ["!s", "!B.b", "GF !s", "GF B.b", "GF(!B.b || a)", "G(B.b -> X B.b)", "G(a -> X !B.b)",
          "G(s -> X !s)", "G(!a -> X !B.b)", "GF(s || B.b)", "GF !B.b",
          "G(s && a -> X false)"],
    "B": ["!t", "!A.a", "GF A.a", "GF(!A.a || b)", "G(A.a && !b -> X A.a)", "G(b -> X !A.a)",
          "GF !t", "G(t -> X t)", "GF !A.a"],
}
GAR = {
    "A": ["!a", "G(X s -> X a)", "GF a", "GF !a", "G(B.b -> X !a)", "G(a -> X !a)",
          "G(X B.b -> X c)", "GF c", "G(a && !B.b -> X a)", "!c", "a"],
    "B": ["!b", "G(X A.a -> X b)", "GF b", "GF !b", "G(t -> b)", "G(b && A.a -> X b)",
          "G(X t -> X !b)", "b"],
}


def random_spec(rng):
    parts = {}
    for r in ("A", "B"):
        parts[r] = ("; ".join(rng.sample(ASM[r], rng.randint(1, 3))),
                    "; ".join(rng.sample(GAR[r], rng.randint(1, 3))))
    return (f"main A {{ env {{ s; B.b; }} sys {{ a; c; }} asm {{ {parts['A'][0]}; }} "
            f"gar {{ {parts['A'][1]}; }} }}\n"
            f"main B {{ env {{ t; A.a; }} sys {{ b; }} asm {{ {parts['B'][0]}; }} "
            f"gar {{ {parts['B'][1]}; }} }}\n")


# Besides the random ones: a reader that could, without compassion, read B only while b
# holds (B toggles b for ever), and a handshake as the home-service spec has.
CHOSEN = [
    "main A { env { s; B.b; } sys { a; c; } asm { GF !B.b; } gar { GF a; } }\n"
    "main B { env { t; A.a; } sys { b; } asm { !t; } gar { GF b; GF !b; } }\n",
    "main A { env { s; B.b; } sys { a; c; } asm { !B.b; G(B.b && !a -> X B.b); GF(!B.b || !a); } "
    "gar { !a; G(a -> B.b); G(a && X B.b -> X a); GF(!B.b || a); } }\n"
    "main B { env { t; A.a; } sys { b; } asm { !t; !A.a; G(t && !b -> X t); GF(!t || !b); } "
    "gar { !b; G(X b <-> X t || b && !A.a); } }\n",
]


def realizable_specs():
    rng = random.Random(20261213)
    found = []
    chosen = list(CHOSEN)
    while len(found) < SPECS + len(CHOSEN):
        text = chosen.pop(0) if chosen else random_spec(rng)
        spec = loads_mrs(text, "random.mrs")
        solutions = [solve(r.game) for r in spec.robots]
        if all(s.realizable for s in solutions):
            found.append((text, spec, {s.game.name: explicit_strategy(s) for s in solutions}))
    return found


CASES = realizable_specs()


# --- the brute force ------------------------------------------------------------------------

class Robot:
    def __init__(self, game, automaton, other):
        self.game, self.a, self.other = game, automaton, other
        self.remote = [n for n in automaton["inputs"] if n.startswith(other + ".")]
        self.sensors = [n for n in automaton["inputs"] if n not in self.remote]
        self.env = [(part, c) for part in ("env_init", "env_safety", "env_justice")
                    for c in getattr(game, part)]

    def mixed(self, c):
        now, nxt = variables(c.formula)
        return bool((now | nxt) & set(self.remote))

    def val(self, s):
        st = self.a["states"][s]
        return {**st["inputs"], **st["outputs"]}

    def publish(self, s):
        st = self.a["states"][s]
        return {f"{self.a['robot']}.{k}": v for k, v in {**st["inputs"], **st["outputs"]}.items()}


def brute_force(spec, automata):
    ga, gb = spec.robots[0].game, spec.robots[1].game
    robots = [Robot(ga, automata["A"], "B"), Robot(gb, automata["B"], "A")]
    findings = set()
    starts = _brute_initial(robots, findings)
    seen, todo, edges = set(starts), list(starts), []
    while todo:
        S = todo.pop()
        for k, r in enumerate(robots):
            o = robots[1 - k]
            pub = o.publish(S[1 - k])
            now = r.val(S[k])
            legal = 0
            for bits in itertools.product((False, True), repeat=len(r.sensors)):
                nxt = {**dict(zip(r.sensors, bits)), **{n: pub[n] for n in r.remote}}
                if not all(evaluate(c.formula, now, nxt) for p, c in r.env
                           if p == "env_safety" and not r.mixed(c)):
                    continue
                legal += 1
                broken = [c for p, c in r.env if p == "env_safety" and r.mixed(c)
                          and not evaluate(c.formula, now, nxt)]
                for c in broken:
                    findings.add(("safety", r.a["robot"], c.where()))
                succ = [t for t in r.a["states"][S[k]]["successors"]
                        if r.a["states"][t]["inputs"] == nxt]
                if not succ and not broken:
                    findings.add(("deadlock", r.a["robot"], r.a["robot"]))
                for t in succ:
                    T = (t, S[1]) if k == 0 else (S[0], t)
                    edges.append((S, k, T))
                    if T not in seen:
                        seen.add(T)
                        todo.append(T)
            if not legal:
                findings.add(("deadlock", r.a["robot"], r.a["robot"]))
    _brute_justice(robots, seen, edges, findings)
    return seen, findings


def _brute_initial(robots, findings):
    for k, r in enumerate(robots):
        o = robots[1 - k]
        for so in o.a["initial"]:
            pub = o.publish(so)
            for bits in itertools.product((False, True), repeat=len(r.sensors)):
                now = {**dict(zip(r.sensors, bits)), **{n: pub[n] for n in r.remote}}
                if not all(evaluate(c.formula, now) for p, c in r.env
                           if p == "env_init" and not r.mixed(c)):
                    continue
                broken = [c for p, c in r.env if p == "env_init" and r.mixed(c)
                          and not evaluate(c.formula, now)]
                for c in broken:
                    findings.add(("initial", r.a["robot"], c.where()))
                if not broken and not any(r.a["states"][s]["inputs"] == now for s in r.a["initial"]):
                    findings.add(("deadlock", r.a["robot"], r.a["robot"]))
    return {(x, y) for x in robots[0].a["initial"] for y in robots[1].a["initial"]
            if _reads_right(robots, (x, y))}


def _reads_right(robots, S):
    return all(robots[k].a["states"][S[k]]["inputs"][n] == robots[1 - k].publish(S[1 - k])[n]
               for k in (0, 1) for n in robots[k].remote)


def _stale(robots, S):
    """{(robot, remote input)} that robot has not read yet in team state S."""
    return {(k, n) for k in (0, 1) for n in robots[k].remote
            if robots[k].a["states"][S[k]]["inputs"][n] != robots[1 - k].publish(S[1 - k])[n]}


def _brute_justice(robots, states, edges, findings):
    for k, r in enumerate(robots):
        for c in r.game.env_justice:
            if not r.mixed(c):
                continue
            kept = [(S, j, T) for S, j, T in edges
                    if j != k or not evaluate(c.formula, r.val(S[k]), r.val(T[k]))]
            if _fair_exists(robots, set(states), kept):
                findings.add(("justice", r.a["robot"], c.where()))


def _fair_exists(robots, nodes, edges):
    edges = [e for e in edges if e[0] in nodes and e[2] in nodes]
    left = set(nodes)
    while left:
        v = next(iter(left))
        comp = _reach(v, edges, 0, 2) & _reach(v, edges, 2, 0)
        left -= comp
        inner = [e for e in edges if e[0] in comp and e[2] in comp]
        if not inner or not _just(robots, inner):
            continue
        bad = {x for S in comp for x in _stale(robots, S)
               if not any(j == x[0] and x in _stale(robots, S2) for S2, j, _ in inner)}
        if not bad:
            return True
        if _fair_exists(robots, {S for S in comp if not (_stale(robots, S) & bad)}, inner):
            return True
    return False


def _just(robots, inner):
    for k, r in enumerate(robots):
        mine = [(S, T) for S, j, T in inner if j == k]
        if not mine:
            return False
        for c in r.game.env_justice:
            if not r.mixed(c) and not any(evaluate(c.formula, r.val(S[k]), r.val(T[k]))
                                          for S, T in mine):
                return False
    return True


def _reach(v, edges, a, b):
    out, todo = {v}, [v]
    while todo:
        u = todo.pop()
        for e in edges:
            if e[a] == u and e[b] not in out:
                out.add(e[b])
                todo.append(e[b])
    return out


@pytest.mark.parametrize("case", range(SPECS + len(CHOSEN)))
def test_the_check_agrees_with_the_brute_force_product(case):
    text, spec, automata = CASES[case]
    states, want = brute_force(spec, automata)
    report = check_team(spec, automata, cones=False)
    got = {(f.kind, f.robot, f.location) for f in report.findings}
    assert got == want, (text, str(report))
    assert report.products[0].states == len(states), text


def test_the_random_specs_cover_every_kind_of_verdict():
    assert [text for text, _, _ in CASES[:len(CHOSEN)]] == CHOSEN      # all realizable
    kinds = set()
    for _, spec, automata in CASES:
        kinds |= {f.kind for f in check_team(spec, automata).findings} or {"ok"}
    assert kinds >= {"ok", "justice", "safety", "initial", "deadlock"}, kinds
