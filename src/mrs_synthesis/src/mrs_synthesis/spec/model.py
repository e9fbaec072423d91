"""What loading a .mrs file gives: the specification, its robots and their games."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..errors import Source, SourceSpan
    from ..game import Game


@dataclass
class Robot:
    """One `main NAME { ... }` block, resolved.

    `sensors`: its own inputs (``Waste``); `actions`: its outputs; `remote_inputs`: the
    other robots' propositions and locations it reads (``R2.Mail``, ``R2.Yard``), in the
    order of `game.inputs`; `mobile`: whether it mentions a region of its own (then
    `regions_used` lists them and its location is the `loc` variable of its game);
    `declared_inputs`: its env section in order; `assumptions`/`guarantees`: the
    `gr1.Item`s of its asm and gar sections.
    """

    name: str
    span: SourceSpan | None
    sensors: list[str] = field(default_factory=list)
    actions: list[str] = field(default_factory=list)
    remote_inputs: list[str] = field(default_factory=list)
    declared_inputs: list[str] = field(default_factory=list)
    mobile: bool = False
    regions_used: list[str] = field(default_factory=list)
    assumptions: list[Any] = field(default_factory=list)
    guarantees: list[Any] = field(default_factory=list)
    game: Game = None  # type: ignore[assignment]  # set by spec.resolve before a spec is returned

    @property
    def inputs(self) -> list[str]:
        """The user-level inputs, in game order (sensors and remote inputs interleaved as
        declared, then other robots' locations)."""
        return list(self.game.inputs) if self.game is not None else []


@dataclass
class MrsSpec:
    """A loaded .mrs file: `path`, `source` (errors.Source), `robots` in file order,
    `occupancy` (OccupancyMap or None), `regions` (RegionMap with adjacency, or None),
    `map_path` (the map_server file used, or None), `semantics` (``sync`` or
    ``fastslow``, how motion is modelled: `spec.motion`)."""

    path: str
    source: Source
    robots: list[Robot]
    occupancy: Any = None
    regions: Any = None
    map_path: str | None = None
    semantics: str = "sync"

    @property
    def games(self) -> list[Game]:
        """One GR(1) game per robot, in file order."""
        return [r.game for r in self.robots]

    def robot(self, name: str) -> Robot:
        """The robot called `name`; KeyError listing the robots when there is none."""
        for r in self.robots:
            if r.name == name:
                return r
        raise KeyError(f"no robot {name!r}; robots: {', '.join(r.name for r in self.robots)}")
