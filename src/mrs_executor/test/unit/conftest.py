"""Lets this directory's test modules import their helper modules (``fuzz_readers``).

pytest runs with ``--import-mode=importlib`` (pyproject.toml), which does not put test
directories on ``sys.path``.
"""

import sys
from pathlib import Path

_HERE = str(Path(__file__).resolve().parent)
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)
