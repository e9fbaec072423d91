"""Golden specs: each test/data/spec/golden/NAME.mrs with its GR(1) parts recorded in
NAME.gr1 beside it (written once, checked by hand), in the text form of `render`."""

from pathlib import Path

import pytest

from mrs_synthesis.logic.formula import to_text
from mrs_synthesis.spec import load_mrs

GOLDEN = Path(__file__).resolve().parent.parent / "data" / "spec" / "golden"
CASES = sorted(p.stem for p in GOLDEN.glob("*.mrs"))


def render(game):
    """Every part of `game`, one conjunct per line with its position and origin."""
    lines = [f"robot {game.name}",
             "inputs: " + " ".join(game.inputs),
             "outputs: " + " ".join(game.outputs),
             "auxiliary: " + " ".join(game.auxiliary)]
    for v in game.int_vars:
        lines.append(f"int {v.name} ({v.owner}): bits {' '.join(v.bits)}; values "
                     + " ".join(v.values))
    for name in sorted(game.defines):
        lines.append(f"define {name} = {to_text(game.defines[name])}")
    for part, conjuncts in game.parts():
        lines.append(f"{part}:")
        for c in conjuncts:
            where = f"{c.span.line}:{c.span.col}" if c.span is not None else "-"
            lines.append(f"  {to_text(c.formula)}    [{where} {c.origin}] {c.text}")
    return "\n".join(lines) + "\n"


def render_spec(spec):
    return "\n".join(render(g) for g in spec.games)


def test_every_golden_spec_has_its_expected_parts():
    assert CASES == ["fig2", "rewrites", "rooms", "sorting"], CASES
    assert all((GOLDEN / f"{c}.gr1").exists() for c in CASES)


@pytest.mark.parametrize("case", CASES)
def test_golden_spec_gives_the_recorded_game(case):
    got = render_spec(load_mrs(GOLDEN / f"{case}.mrs"))
    want = (GOLDEN / f"{case}.gr1").read_text()
    assert got == want, got
