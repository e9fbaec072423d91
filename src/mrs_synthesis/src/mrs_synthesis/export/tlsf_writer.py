"""Writing a GR(1) game as a TLSF file in SyFCo's basic format.

The game becomes a ``Mealy,Strict`` specification, whose reading is exactly the GR(1)
game's (../shared/reference/TLSF.md): INITIALLY = env_init, PRESET = sys_init,
REQUIRE = env_safety, ASSERT = sys_safety (both sections put the ``G`` around), ASSUME =
``G F`` of each environment justice condition, GUARANTEE = ``G F`` of each system one.
Reading the file back (`mrs_synthesis.tlsf.load_tlsf`) gives the same game.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import MrsError
from ..logic.formula import Finally, Globally, to_text
from .common import game_parts, header_lines

if TYPE_CHECKING:
    from ..game import Game

# Game part -> (TLSF section, wrap in G F)
SECTION_OF = {
    "env_init": ("INITIALLY", False), "sys_init": ("PRESET", False),
    "env_safety": ("REQUIRE", False), "sys_safety": ("ASSERT", False),
    "env_justice": ("ASSUME", True), "sys_justice": ("GUARANTEE", True),
}
ORDER = ("INITIALLY", "PRESET", "REQUIRE", "ASSUME", "ASSERT", "GUARANTEE")


def tlsf_text(game: Game) -> str:
    """The TLSF text of `game`; `SpecErrors` when a part cannot be written."""
    if game.slow_outputs:
        raise MrsError(f"{game.source or game.name}: the game has slow outputs (slugs' "
                       "--IROSfastslow semantics: " + ", ".join(game.slow_outputs)
                       + "), which TLSF cannot express; export it as slugsin")
    parts, renaming = game_parts(game, "tlsf")
    sections: dict[str, list[tuple[str, str]]] = {name: [] for name in ORDER}
    for part, items in parts:
        section, liveness = SECTION_OF[part]
        for conjunct, f in items:
            where = (conjunct.where() + ": " + conjunct.text).replace("\n", " ")
            sections[section].append((where, to_text(Globally(Finally(f)) if liveness else f)))
    lines = ["// " + line.replace("\n", " ") for line in header_lines(game, renaming, "TLSF")]
    lines += [
        "INFO {",
        f'  TITLE:       "{_quote(game.name)}"',
        f'  DESCRIPTION: "GR(1) game {_quote(game.name)}'
        + (f" from {_quote(str(game.source))}" if game.source else "") + '"',
        "  SEMANTICS:   Mealy,Strict",
        "  TARGET:      Mealy",
        "}",
        "",
        "MAIN {",
    ]
    lines += _signals("INPUTS", [renaming(n) for n in game.inputs])
    lines += _signals("OUTPUTS", [renaming(n) for n in game.outputs])
    for name in ORDER:
        if sections[name]:
            lines.append(f"  {name} {{")
            for where, text in sections[name]:
                lines += [f"    // {where}", f"    {text};"]
            lines.append("  }")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _signals(section: str, names: list[str]) -> list[str]:
    return [f"  {section} {{"] + [f"    {n};" for n in names] + ["  }"]


def _quote(text: str) -> str:
    return text.replace("\\", "/").replace('"', "'")


def write_tlsf(game: Game, path: str) -> str:
    """Write `game` to `path` as TLSF (basic format, Mealy,Strict)."""
    text = tlsf_text(game)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path
