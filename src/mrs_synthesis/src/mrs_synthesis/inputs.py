"""Loading the games of a specification file, by its extension.

- ``.mrs``: one game per robot (`mrs_synthesis.spec.load_mrs_games`);
- ``.tlsf``: one game (`mrs_synthesis.tlsf.load_tlsf_games`, with parameters ``-P n=5``);
- ``.slugsin``: one game (`mrs_synthesis.slugsin.load_slugsin`);
- ``.structuredslugs``: one game (`mrs_synthesis.structuredslugs.load_structuredslugs`).

Each reader is imported when needed (the CLI on slugs files does not load the .mrs and
TLSF front ends).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

from .errors import FileError, MrsError

if TYPE_CHECKING:
    from .game import Game

EXTENSIONS = (".mrs", ".tlsf", ".slugsin", ".structuredslugs")


def load_games(path: str | os.PathLike[str], params: dict[str, int | str] | None = None,
               map_path: str | None = None, semantics: str | None = None) -> list[Game]:
    """The list of `Game` of the specification at `path`.

    `params` (dict name -> value string) are TLSF parameters; `map_path` overrides the
    map a .mrs file names; `semantics` (``sync``, the default, or ``fastslow``) is how a
    .mrs robot's motion is modelled. Errors are `MrsError` (`SpecErrors`, `FileError`).
    """
    path = str(path)
    ext = os.path.splitext(path)[1]
    if ext not in EXTENSIONS:
        raise FileError(path, f"unknown kind of specification `{ext or path}`; the kinds are "
                        + ", ".join(EXTENSIONS))
    if not os.path.exists(path):
        raise FileError(path, "no such file")
    if params and ext != ".tlsf":
        raise MrsError(f"-P parameters apply to TLSF specifications, not to {ext} files")
    if ext == ".mrs":
        from .spec import load_mrs_games
        return list(load_mrs_games(path, map_path=map_path, semantics=semantics or "sync"))
    if map_path is not None:
        raise MrsError(f"--map applies to .mrs specifications, not to {ext} files")
    if semantics is not None:
        raise MrsError(f"--semantics applies to .mrs specifications, not to {ext} files "
                       "(a slugsin file with an [OUTPUT_S] section has slugs' fast/slow semantics)")
    if ext == ".tlsf":
        from .tlsf import load_tlsf_games
        return list(load_tlsf_games(path, params or {}))
    if ext == ".slugsin":
        from .slugsin import load_slugsin
        return [load_slugsin(path)]
    from .structuredslugs import load_structuredslugs
    return [load_structuredslugs(path)]


def parse_params(items: Iterable[str] | None) -> dict[str, int | str]:
    """``["n=5", "m=x"]`` -> ``{"n": 5, "m": "x"}`` (integers parsed); malformed: `MrsError`."""
    params: dict[str, int | str] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise MrsError(f"-P expects name=value, got `{item}`")
        value = value.strip()
        try:
            params[name.strip()] = int(value)
        except ValueError:
            params[name.strip()] = value
    return params
