"""Loading a .mrs file: parse, read its map, resolve names, build one game per robot."""

import os

from ..errors import FileError, MrsError, Source, SpecError, SpecErrors, printable
from .games import build_game
from .model import MrsSpec
from .motion import SEMANTICS
from .parser import parse_spec
from .resolve import resolve


def load_mrs(path, map_path=None, semantics="sync"):
    """The `MrsSpec` of the .mrs file at `path`. `map_path` (a map_server YAML file, its
    regions beside it) overrides the file's `map` statement; `semantics` is ``sync`` (the
    paper's: a move is one step) or ``fastslow`` (`spec.motion`). Raises `SpecErrors`
    (every problem of the spec) or `FileError` (a missing or malformed spec, map or regions
    file).
    """
    return loads_mrs(Source.read(path), map_path=map_path, semantics=semantics)


def loads_mrs(text, path="<string>", map_path=None, semantics="sync"):
    """`load_mrs` of `text` (a str, or an `errors.Source`); a relative `map` statement is
    relative to the directory of `path`."""
    if semantics not in SEMANTICS:
        raise MrsError(f"unknown semantics `{semantics}`; the semantics are "
                       + ", ".join(SEMANTICS))
    source = text if isinstance(text, Source) else Source(text, path)
    spec_file = parse_spec(source)
    map_file = _map_file(spec_file, source, map_path)
    occupancy = regions = None
    if map_file is not None:
        from ..maps.world import load_world       # numpy and scipy: only for a spec with a map
        try:
            occupancy, regions = load_world(map_file)
        except FileError as exc:
            if exc.path != map_file or exc.problem != "no such map file" or map_path is not None:
                raise
            decl = spec_file.maps[0]                  # the spec names a map that is not there
            raise SpecErrors([SpecError.at(source, decl.span, f"no such map file {printable(map_file)} "
                                           "(a relative path is relative to the spec's folder)")]) from None
    robots, errors, failed = resolve(spec_file, regions.names if regions else ())
    for robot in robots:
        if robot.name in failed:
            continue
        try:
            robot.game = build_game(robot, regions, source, semantics)
        except SpecErrors as exc:
            errors.extend(exc.errors)
    errors.raise_if_any()
    return MrsSpec(source.path, source, robots, occupancy, regions, map_file, semantics)


def load_mrs_games(path, map_path=None, semantics="sync"):
    """The games of `load_mrs(path, map_path, semantics)`, one per robot in file order."""
    return load_mrs(path, map_path, semantics).games


def _map_file(spec_file, source, map_path):
    if map_path is not None:
        return str(map_path)
    if not spec_file.maps:
        return None
    named = spec_file.maps[0].path
    if os.path.isabs(named) or source.path.startswith("<"):
        return named
    return os.path.join(os.path.dirname(source.path), named)
