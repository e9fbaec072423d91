"""`python -m mrs_synthesis synthesize FILE ...`: the same CLI as `rosrun mrs_synthesis synthesize`."""

from __future__ import annotations

import sys

from .cli import main

sys.exit(main(sys.argv[1:]))
