"""`python -m mrs_synthesis synthesize FILE ...`: the same CLI as `rosrun mrs_synthesis synthesize`."""

import sys

from .cli import main

sys.exit(main(sys.argv[1:]))
