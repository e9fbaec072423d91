"""GR(1) extraction: sorting formulas into the parts of a game, and the documented rewrites
(monitor and delay variables) that bring common non-GR(1) shapes into it.

`sort_into_game(name, inputs, outputs, assumptions, guarantees, *, source, ...)` is used
by every front end (.mrs, TLSF); `Item` is one assumption or guarantee.
"""

from __future__ import annotations

from .sort import Item, sort_into_game

__all__ = ["Item", "sort_into_game"]
