"""Exports read back: every game of the .mrs examples and of the SYNTCOMP corpus, written as
TLSF and as slugsin, says the same thing part by part (compared as BDDs over the current
and next values of the variables)."""

import random

import pytest

try:
    from dd import cudd as _bdd
except ImportError:           # the pure-Python backend; same interface, slower
    from dd import autoref as _bdd

from export_helpers import SLUGS_PARTS, slugs_value, slugsin_sections
from tlsf_corpus import ROOT, ROWS, TLSF, load, needs_corpus

from mrs_synthesis.errors import Source, SpecErrors
from mrs_synthesis.export import slugsin_text, tlsf_text
from mrs_synthesis.export.common import Renaming
from mrs_synthesis.logic.formula import And, Const, Iff, Implies, Next, Not, Or, Var, Xor, evaluate, to_text
from mrs_synthesis.spec import load_mrs_games
from mrs_synthesis.tlsf import load_source

# fig6.mrs reproduces the paper's Fig. 6 with its mistakes, on purpose: it has no games.
MRS_SPECS = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "specs").rglob("*.mrs")
                   if p.name != "fig6.mrs")


# The eight robot_grid instances (150 kB each) share one structure: the first stands for all.
EXPANDED = sorted(r["expanded_file"] for r in ROWS
                  if "robot_grid" not in r["file"] or r["file"].endswith("gr_1.tlsf"))


class Encoder:
    """Formulas (Boolean, X depth <= 1) as BDDs; ``a`` now is ``a``, next is ``a'``."""

    def __init__(self, names):
        self.bdd = _bdd.BDD()
        if len(names) <= BDD_LIMIT:
            self.bdd.declare(*[n for name in names for n in (name, name + "'")])

    def __call__(self, f, primed=False):
        b = self.bdd
        if isinstance(f, Const):
            return b.true if f.value else b.false
        if isinstance(f, Var):
            return b.var(f.name + ("'" if primed else ""))
        if isinstance(f, Next):
            return self(f.arg, True)
        if isinstance(f, Not):
            return ~self(f.arg, primed)
        if isinstance(f, (And, Or)):
            parts = [self(a, primed) for a in f.args]
            r = parts[0]
            for p in parts[1:]:
                r = (r & p) if isinstance(f, And) else (r | p)
            return r
        left, right = self(f.left, primed), self(f.right, primed)
        if isinstance(f, Implies):
            return ~left | right
        if isinstance(f, Iff):
            return left.equiv(right)
        if isinstance(f, Xor):
            return ~left.equiv(right)
        raise TypeError(type(f).__name__)

    def of(self, x):
        """The BDD of a formula or of a slugsin line."""
        return self.prefix(x) if isinstance(x, str) else self(x)

    def all(self, bdds):
        r = self.bdd.true
        for u in bdds:
            r &= u
        return r

    def prefix(self, line):
        """A slugsin line as a BDD, read as slugs reads it."""
        tokens = iter(line.split())
        b = self.bdd

        def rec(memory):
            t = next(tokens)
            if t == "!":
                return ~rec(memory)
            if t in ("&", "|", "^"):
                x, y = rec(memory), rec(memory)
                return {"&": x & y, "|": x | y, "^": ~x.equiv(y)}[t]
            if t in ("0", "1"):
                return b.true if t == "1" else b.false
            if t == "$":
                cells = []
                for _ in range(int(next(tokens))):
                    cells.append(rec(cells))
                return cells[-1]
            if t == "?":
                return memory[int(next(tokens))]
            return b.var(t)

        return rec([])


# Bigger games are compared on random steps (and TLSF exports also conjunct by conjunct):
# BDDs of the big AMBA and robot-grid instances take seconds each, too long for a unit test.
BDD_LIMIT = 30
SAMPLES = 25


def same_parts(want, got, names, enc=None):
    """`want`/`got`: {part: [formula or slugsin line]} over `names`; equal per part?"""
    if enc is not None and len(names) <= BDD_LIMIT:
        for part in want:
            w, g = [enc.of(x) for x in want[part]], [enc.of(x) for x in got[part]]
            if part.endswith("justice"):    # the same conditions, in the same order
                assert [int(u) for u in g] == [int(u) for u in w], part
            else:
                assert enc.all(g) == enc.all(w), part
        return
    rng = random.Random(len(names))
    for _ in range(SAMPLES):
        now = {n: rng.random() < 0.5 for n in names}
        nxt = {n: rng.random() < 0.5 for n in names}
        for part in want:
            w = [value(x, now, nxt) for x in want[part]]
            g = [value(x, now, nxt) for x in got[part]]
            if part.endswith("justice"):
                assert g == w, part
            else:
                assert all(g) == all(w), (part, now, nxt)


def value(x, now, nxt):
    """A formula or a slugsin line evaluated at one step."""
    if isinstance(x, str):
        return slugs_value(x, now, nxt)
    return evaluate(x, now, nxt)


def renamed_parts(game, rename):
    return {part: [rename.apply(game.expand(c.formula)) for c in conjuncts]
            for part, conjuncts in game.parts()}


def tlsf_round_trip(game):
    rename = Renaming(list(game.inputs) + list(game.outputs), "tlsf")
    back = load_source(Source(tlsf_text(game), f"{game.name}.tlsf")).game
    assert back.inputs == [rename(n) for n in game.inputs], back.inputs
    assert back.outputs == [rename(n) for n in game.outputs], back.outputs
    assert back.auxiliary == [], back.auxiliary       # nothing needed a rewrite the second time
    names = back.inputs + back.outputs
    got = {part: [back.expand(c.formula) for c in conjuncts] for part, conjuncts in back.parts()}
    want = renamed_parts(game, rename)
    same_parts(want, got, names, Encoder(names))
    if len(names) > BDD_LIMIT:      # printing and reading back keeps every conjunct
        for part in want:
            if part.endswith("justice"):
                assert list(map(to_text, want[part])) == list(map(to_text, got[part])), part
            else:
                assert sorted(map(to_text, split(want[part]))) == \
                    sorted(map(to_text, split(got[part]))), part


def split(formulas):
    """Top-level conjuncts, as a TLSF reader splits them (xor read back as !(a <-> b))."""
    out = []
    for f in formulas:
        f = substitute_xor(f)
        out.extend(f.args if isinstance(f, And) else [f])
    return out


def substitute_xor(f):
    if isinstance(f, Xor):
        return Not(Iff(substitute_xor(f.left), substitute_xor(f.right)))
    if not f.children:
        return f
    kids = [substitute_xor(c) for c in f.children]
    return type(f)(kids) if isinstance(f, (And, Or)) else type(f)(*kids)


def slugsin_round_trip(game):
    rename = Renaming(list(game.inputs) + list(game.outputs), "slugsin")
    sections = slugsin_sections(slugsin_text(game))
    assert sections["INPUT"] == [rename(n) for n in game.inputs]
    assert sections["OUTPUT"] == [rename(n) for n in game.outputs]
    names = sections["INPUT"] + sections["OUTPUT"]
    got = {part: sections.get(SLUGS_PARTS[part], []) for part in SLUGS_PARTS}
    same_parts(renamed_parts(game, rename), got, names, Encoder(names))


@pytest.mark.parametrize("spec", MRS_SPECS)
def test_mrs_robot_games_round_trip(spec):
    games = load_mrs_games(ROOT / spec)
    assert games, spec
    for game in games:
        tlsf_round_trip(game)
        slugsin_round_trip(game)


@needs_corpus
@pytest.mark.parametrize("rel", EXPANDED)
def test_corpus_games_round_trip(rel):
    try:
        game = load(rel).game
    except SpecErrors as e:         # not GR(1) with the current rewrites: said where
        assert e.errors[0].span.path == str(TLSF / rel), str(e)
        return
    tlsf_round_trip(game)
    slugsin_round_trip(game)
