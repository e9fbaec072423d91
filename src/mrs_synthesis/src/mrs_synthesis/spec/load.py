"""Loading a .mrs file: parse, read its map, resolve names, build one game per robot."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Collection
from typing import TYPE_CHECKING

from ..errors import FileError, MrsError, Source, SpecError, SpecErrors, printable
from ..logic.formula import Var, walk
from .games import build_game
from .model import MrsSpec
from .motion import SEMANTICS
from .parser import parse_spec
from .resolve import Damage, resolve

if TYPE_CHECKING:
    from ..game import Game
    from ..gr1 import Item
    from .model import Robot
    from .parser import SpecFile


def load_mrs(path: str | os.PathLike[str], map_path: str | os.PathLike[str] | None = None,
             semantics: str = "sync") -> MrsSpec:
    """The `MrsSpec` of the .mrs file at `path`. `map_path` (a map_server YAML file, its
    regions beside it) overrides the file's `map` statement; `semantics` is ``sync`` (the
    paper's: a move is one step) or ``fastslow`` (`spec.motion`). Raises `SpecErrors`
    (every problem of the spec) or `FileError` (a missing or malformed spec, map or regions
    file).
    """
    return loads_mrs(Source.read(path), map_path=map_path, semantics=semantics)


def loads_mrs(text: str | Source, path: str = "<string>", map_path: str | os.PathLike[str] | None = None,
              semantics: str = "sync") -> MrsSpec:
    """`load_mrs` of `text` (a str, or an `errors.Source`); a relative `map` statement is
    relative to the directory of `path`."""
    if semantics not in SEMANTICS:
        raise MrsError(f"unknown semantics `{semantics}`; the semantics are "
                       + ", ".join(SEMANTICS))
    source = text if isinstance(text, Source) else Source(text, path)
    spec_file = parse_spec(source, recover=True)
    damage = Damage(spec_file)
    map_file = _map_file(spec_file, source, map_path)
    occupancy = regions = None
    if map_file is not None:
        from ..maps.world import load_world  # numpy and scipy: only for a spec with a map
        try:
            occupancy, regions = load_world(map_file)
        except FileError as exc:
            raise _map_error(exc, spec_file, source, map_file, map_path) from None
    robots, errors, failed, bad = resolve(spec_file, regions.names if regions else (), damage)
    errors.extend(spec_file.syntax_errors)
    for robot in robots:
        if robot.name in damage.declared:
            continue             # its inputs and outputs may be incomplete: no ownership checks
        sortable = _without(robot, bad.get(robot.name, ())) if robot.name in failed else robot
        try:
            game = build_game(sortable, regions, source, semantics)
        except SpecErrors as exc:
            errors.extend(exc.errors)
            continue
        if robot.name not in failed:
            robot.game = game
    errors.raise_if_any()
    return MrsSpec(source.path, source, robots, occupancy, regions, map_file, semantics)


def _without(robot: Robot, bad_names: Collection[str]) -> Robot:
    """`robot` without the assumptions and guarantees that name one of `bad_names` (their
    names are errors already), so that the others are still sorted and checked."""
    def keep(items: list[Item]) -> list[Item]:
        return [i for i in items if not any(isinstance(n, Var) and n.name in bad_names
                                             for n in walk(i.formula))]
    return dataclasses.replace(robot, assumptions=keep(robot.assumptions),
                               guarantees=keep(robot.guarantees))


def _map_error(exc: FileError, spec_file: SpecFile, source: Source, map_file: str,
               map_path: str | os.PathLike[str] | None) -> FileError | SpecErrors:
    """The error to raise for the map's `FileError` `exc`: at the spec's `map` statement
    when the spec names a map that is not there, or when syntax errors are to be reported
    with it; else `exc` itself."""
    if map_path is not None or not spec_file.maps:
        return exc
    decl = spec_file.maps[0]
    if exc.path == map_file and exc.problem == "no such map file":
        message = (f"no such map file {printable(map_file)} (a relative path is relative to "
                   "the spec's folder)")
    elif spec_file.syntax_errors:
        message = f"the map cannot be read: {exc}"
    else:
        return exc
    return SpecErrors([SpecError.at(source, decl.span, message)] + spec_file.syntax_errors)


def load_mrs_games(path: str | os.PathLike[str], map_path: str | os.PathLike[str] | None = None,
                   semantics: str = "sync") -> list[Game]:
    """The games of `load_mrs(path, map_path, semantics)`, one per robot in file order."""
    return load_mrs(path, map_path, semantics).games


def _map_file(spec_file: SpecFile, source: Source, map_path: str | os.PathLike[str] | None) -> str | None:
    if map_path is not None:
        return str(map_path)
    if not spec_file.maps:
        return None
    named = spec_file.maps[0].path
    if os.path.isabs(named) or source.path.startswith("<"):
        return named
    return os.path.join(os.path.dirname(source.path), named)
