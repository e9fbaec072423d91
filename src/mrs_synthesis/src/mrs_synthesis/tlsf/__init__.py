"""TLSF input: the full format as SyFCo reads it, down to GR(1) games.

`load_tlsf(path, params=None) -> TlsfSpec` reads and evaluates a file (``params``
overrides PARAMETERS, like ``-P n=5``); `TlsfSpec.game` is its GR(1) game and
`load_tlsf_games(path, params=None)` the list of that one game. Errors are `SpecErrors`.
"""

from __future__ import annotations

from .spec import TlsfInfo, TlsfItem, TlsfSpec, load_source, load_tlsf, load_tlsf_games, parse_tlsf_formula

__all__ = ["TlsfInfo", "TlsfItem", "TlsfSpec", "load_source", "load_tlsf", "load_tlsf_games",
           "parse_tlsf_formula"]
