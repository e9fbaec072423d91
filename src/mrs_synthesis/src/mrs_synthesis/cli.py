"""The `synthesize` command line (filled in by the solver work; see issue 5)."""

import sys


def main(argv=None):
    print("ERROR: synthesize is not implemented yet", file=sys.stderr)
    return 2
