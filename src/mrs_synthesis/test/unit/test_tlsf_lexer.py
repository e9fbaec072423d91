"""The lexer's per-character dispatch: `_start_chars` reads the start characters of the
grammar's terminal regexes from `re`'s documented syntax, conservatively."""

import random
import re

import pytest

from mrs_synthesis.tlsf.syntax import _start_chars, grammar


@pytest.mark.parametrize("regex, want", [
    ("a|b", "ab"),
    (r"(?:SUM\[|\+\[)", "S+"),
    (r"\(\+\)", "("),
    (r"a\|b", "a"),
    (r"\\a", "\\"),
    ("a+b", "a"),
    ("[A-Ca_]x", "ABCa_"),
    ("[01*]+", "01*"),
    ("[.*+]", ".*+"),
    ("[]a]", "]a"),
    (r"[\]x]", "]x"),
    ("[a-]", "a-"),
    ("[-a]", "-a"),
    (r'"(\\.|[^"\\])*"', '"'),
    # None: tried at every character
    ("a?b", None), ("a*b", None), ("a{0,2}b", None), ("a{2}b", None),
    ("(?:ab|)", None), ("|a", None), ("", None),
    ("[^a]b", None), (r"\s+", None), (r"[\w]", None), (r"\x41", None),
    ("(?i:ab)", None), ("(?:a|b)*c", None), ("(?:a)(?:b)", None), ("(a)b", None),
    ("(?=a)b", None), ("^a", None), ("$", None), (".", None), ("[[a]", None), ("[a&&b]", None),
    (r"\s+|//[^\n]*", None),
])
def test_start_chars(regex, want):
    got = _start_chars(regex)
    assert got == (set(want) if want is not None else None), got


def test_every_terminal_dispatches_on_its_start_characters():
    """Each terminal of tlsf.lark gets a set (so the dispatch pays), and on random strings
    over the grammar's characters no match starts outside it."""
    terminals = [(t.name, t.pattern.to_regexp()) for t in grammar("start").terminals]
    alphabet = sorted({c for _, rx in terminals for c in rx} | set("aZ09_ \n\"'"))
    rng = random.Random(18)
    samples = ["".join(rng.choice(alphabet) for _ in range(rng.randint(1, 6))) for _ in range(4000)]
    samples += [rx.replace("\\", "") for _, rx in terminals]
    for name, rx in terminals:
        first = _start_chars(rx)
        assert first, (name, rx)
        compiled = re.compile(rx)
        wrong = [s for s in samples if (m := compiled.match(s)) and m.end() and s[0] not in first]
        assert not wrong, (name, rx, wrong[:3])
