"""The bounds every reader keeps (docs/errors.md "Input limits and errors"), so that no
input file exhausts the stack, the memory or the time of the tools: each is checked where
the input is read and reported as the project's error at the offending position, never as
a traceback or a hang.

The bounds are far above what real inputs need (the SYNTCOMP and slugs corpora nest at most
56 levels deep and take at most 26,000 evaluation steps per TLSF file).
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

# Formulas (.mrs, TLSF, slugsin, structuredslugs), TLSF expressions and the `expr` of
# automaton files: nesting depth (parentheses do not count; a chain `a && b && c` is one
# level), so that everything downstream recurses within Python's default limit.
MAX_NESTING = 200
# A number written in a file has at most this many digits; TLSF arithmetic stays within
# +-MAX_INT (Python's int has no bound, and converting 4,300 digits or more raises).
MAX_DIGITS = 18
MAX_INT = 10 ** MAX_DIGITS
# Text inputs (specifications, YAML, JSON other than automata) are read whole.
MAX_TEXT_BYTES = 64 << 20
# YAML: nesting depth and the number of nodes with every alias expanded (billion laughs).
MAX_YAML_DEPTH = 100
MAX_YAML_NODES = 100_000
# TLSF evaluation: steps (expression evaluations, set elements built, big-operator
# iterations), nesting of evaluation (recursive definitions), the size of one set, the
# bits of one bus. X[n], G[a:b] and F[a:b] unfold at most MAX_NESTING steps.
MAX_EVAL_STEPS = 500_000
MAX_EVAL_DEPTH = 1000
MAX_SET_SIZE = 100_000
MAX_BUS_BITS = 4096
# A slugsin formula written out without its memory (`$`/`?` sharing) has at most this many
# nodes, since every consumer downstream of the reader (exports, automaton files) writes it
# out (the largest in the slugs corpus: 414,000).
MAX_EXPANDED_NODES = 10_000_000
# structuredslugs: terms of one sum (each `+` adds a ripple-carry adder whose carry chain
# deepens the formula; slugs' examples add one or two).
MAX_SUM_TERMS = 32
# Maps: cells of one map image (4096 x 4096), and the range of its resolution [m/cell] and
# of every coordinate [m] of maps, regions and scenarios.
MAX_MAP_CELLS = 1 << 24
MIN_RESOLUTION = 1e-4
MAX_RESOLUTION = 1e3
MAX_COORDINATE = 1e7
# Regions files: regions per file and points per polygon (each region is tested against
# every cell of the map); the overlap check samples at most MAX_OVERLAP_SAMPLES points per
# pair of regions (more coarsely than half a cell where it would need more).
MAX_REGIONS = 256
MAX_POLYGON_POINTS = 256
MAX_OVERLAP_SAMPLES = 1 << 22


def too_many_digits(text: str) -> bool:
    """Whether the numeral `text` (digits, perhaps a sign) is longer than MAX_DIGITS."""
    return len(text.lstrip("+-")) > MAX_DIGITS


@contextmanager
def recursion_limit(frames: int) -> Iterator[None]:
    """Python's recursion limit at least `frames` inside the block (for evaluators whose
    depth is bounded by a counter of their own, such as the TLSF evaluator's)."""
    old = sys.getrecursionlimit()
    if frames > old:
        sys.setrecursionlimit(frames)
    try:
        yield
    finally:
        if frames > old:
            sys.setrecursionlimit(old)
