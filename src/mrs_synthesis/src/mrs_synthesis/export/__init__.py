"""Exports of GR(1) games: TLSF (SyFCo's basic format) and slugs' input format.

`write_tlsf(game, path)` and `write_slugsin(game, path)` write one game;
`export_games(games, directory, fmt)` writes ``<game.name>.tlsf`` or
``<game.name>.slugsin`` for each game (``fmt`` is ``"tlsf"`` or ``"slugsin"``) and
returns the paths. A game that cannot be written raises `SpecErrors` at the offending
conjunct's position. Names the target cannot spell are renamed, the mapping recorded in
the file's header comment.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

from ..errors import FileError
from .slugsin_writer import slugsin_text, write_slugsin
from .tlsf_writer import tlsf_text, write_tlsf

if TYPE_CHECKING:
    from ..game import Game

FORMATS = {"tlsf": (".tlsf", write_tlsf), "slugsin": (".slugsin", write_slugsin)}


def export_games(games: Iterable[Game], directory: str | os.PathLike[str], fmt: str) -> list[str]:
    """Write every game of `games` into `directory` (created if missing) in format `fmt`."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown export format {fmt!r}; formats: {', '.join(sorted(FORMATS))}")
    suffix, write = FORMATS[fmt]
    try:
        os.makedirs(directory, exist_ok=True)
    except OSError as exc:
        raise FileError(directory, f"cannot create the export directory ({exc.strerror})") from None
    paths: list[str] = []
    for game in games:
        path = os.path.join(str(directory), _file_name(game.name) + suffix)
        try:
            write(game, path)
        except OSError as exc:
            raise FileError(path, f"cannot write ({exc.strerror})") from None
        paths.append(path)
    return paths


def _file_name(name: object) -> str:
    return "".join(c if c.isalnum() or c in "._-@" else "_" for c in str(name)) or "game"


__all__ = ["export_games", "slugsin_text", "tlsf_text", "write_slugsin", "write_tlsf"]
