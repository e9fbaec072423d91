"""The .mrs multi-robot specification language: one `main NAME { ... }` block per robot.

`load_mrs(path, map_path=None) -> MrsSpec` parses, checks and builds one GR(1) game per
robot; `load_mrs_games(path, map_path=None)` gives just the games; `loads_mrs(text, ...)`
does the same for a string; `parse_formula(text, path)` reads one formula. Errors are
`SpecErrors` (all collected) or `FileError` (docs/language.md "The specification language").
"""

from __future__ import annotations

from .load import load_mrs, load_mrs_games, loads_mrs
from .model import MrsSpec, Robot
from .parser import parse_formula

__all__ = ["load_mrs", "load_mrs_games", "loads_mrs", "parse_formula", "MrsSpec", "Robot"]
