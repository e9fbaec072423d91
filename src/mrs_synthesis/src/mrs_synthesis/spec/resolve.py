"""Name resolution and checks of a parsed .mrs file (docs/language.md "The specification language").

Every mistake is collected (`ErrorCollector`) before anything is raised: robots named
twice, unknown sections (with the closest valid one), declarations that are not names,
names declared twice, `Rk.p` where Rk or its p does not exist, a robot naming itself
through `R1.p`, undeclared names with the closest declared one, unknown regions, a region
of a robot that does not move. The games are then built by `games.build_game`.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING

from ..errors import ErrorCollector
from ..gr1 import Item
from ..logic.formula import Var, walk
from .model import Robot

if TYPE_CHECKING:
    from ..errors import SourceSpan
    from ..logic.formula import Formula
    from .parser import Block, Section, SpecFile

SECTIONS = ("env", "sys", "asm", "gar")
SECTION_ALIASES = {
    "inputs": "env", "input": "env", "environment": "env", "sensors": "env", "INPUTS": "env",
    "outputs": "sys", "output": "sys", "system": "sys", "actions": "sys", "OUTPUTS": "sys",
    "assume": "asm", "assumption": "asm", "assumptions": "asm", "ASSUME": "asm",
    "ASSUMPTIONS": "asm", "REQUIRE": "asm",
    "guarantee": "gar", "guarantees": "gar", "GUARANTEE": "gar", "GUARANTEES": "gar",
    "ASSERT": "gar", "INVARIANTS": "gar",
}
SECTION_HELP = "sections: env (inputs), sys (outputs), asm (assumptions), gar (guarantees)"


class Damage:
    """What syntax errors removed from a file (parse_spec(recover=True) leaves broken
    statements out of the tree), so that the name checks do not report its consequences.

    `declared`: per robot, the names in text skipped from its env or sys sections (or
    from between them): a use of one of these may be a declaration the error swallowed;
    `formulas`: robots with skipped text anywhere (a skipped formula may have mentioned a
    region); `outside`: the names in text skipped outside every block (a whole block may
    have been skipped: its robot's name is among them).
    """

    def __init__(self, spec_file: SpecFile | None = None) -> None:
        self.declared: dict[str, set[str]] = {}
        self.formulas: set[str] = set()
        self.outside: set[str] = set()
        if spec_file is None:
            return
        text = spec_file.source.text
        for start, end in spec_file.skipped:
            self._place(spec_file, _line_col(text, start), set(NAME_RE.findall(text[start:end])))

    def _place(self, spec_file: SpecFile, where: tuple[int, int], names: set[str]) -> None:
        for block in spec_file.blocks:
            if not _inside(block.span, where):
                continue
            self.formulas.add(block.name)
            section = next((s for s in block.sections if _inside(s.span, where)), None)
            if section is None or section.name not in ("asm", "gar"):
                self.declared.setdefault(block.name, set()).update(names)
            return
        self.outside |= names

    def may_declare(self, robot: str, name: str) -> bool:
        """Whether skipped text may have declared `name` in `robot`."""
        return name in self.declared.get(robot, ())

    def __bool__(self) -> bool:
        return bool(self.declared or self.formulas or self.outside)


NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*(?:\.[A-Za-z][A-Za-z0-9_]*)?")


def _line_col(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


def _inside(span: SourceSpan | None, where: tuple[int, int]) -> bool:
    if span is None:
        return False
    end = (span.end_line, span.end_col) if span.end_line is not None else (span.line, span.col)
    return (span.line, span.col) <= where <= end


def resolve(spec_file: SpecFile, region_names: Iterable[str] = (), damage: Damage | None = None,
            ) -> tuple[list[Robot], ErrorCollector, set[str], dict[str, set[str]]]:
    """(robots, errors, failed, bad): the `Robot`s of a parsed file (without games), the
    `ErrorCollector` of problems, the names of the robots that have problems, and per
    robot the names whose uses are errors (formulas naming them cannot be sorted).

    `region_names` are the regions of the map (empty without one); `damage` (a `Damage`)
    says what syntax errors may have removed: errors that may follow from it are not
    reported (the names are still counted as bad).
    """
    r = _Resolver(spec_file, list(region_names), damage or Damage())
    r.run()
    return r.robots, r.errors, r.failed, r.bad


class _Declared:
    """A robot's declarations as written: name -> span, and which are valid."""

    def __init__(self) -> None:
        self.own: dict[str, SourceSpan | None] = {}          # own sensors and actions: name -> span
        self.sensors: list[str] = []
        self.actions: list[str] = []
        self.remote: dict[str, SourceSpan | None] = {}       # "R2.Mail" -> span
        self.order: list[str] = []        # env names in declaration order
        self.bad: set[str] = set()       # declarations already reported (their uses are not)


class _Resolver:
    def __init__(self, spec_file: SpecFile, region_names: list[str], damage: Damage) -> None:
        self.damage = damage
        self.bad: dict[str, set[str]] = {}          # robot -> names whose uses are errors
        self.file = spec_file
        self.source = spec_file.source
        self.regions = region_names
        self.errors = ErrorCollector(self.source)
        self.robots: list[Robot] = []
        self.blocks: dict[str, Block] = {}
        self.decl: dict[str, _Declared] = {}
        # robot -> {name: first span} of the names in its formulas
        self.mentions: dict[str, dict[str, SourceSpan | None]] = {}
        self.failed: set[str] = set()

    def run(self) -> None:
        if not self.file.blocks and not self.damage:
            self.errors.add(self.source.span(1, 1), "no robot: a .mrs file has one or more "
                            "`main NAME { env {...} sys {...} asm {...} gar {...} }` blocks")
        for extra in self.file.maps[1:]:
            first = self.file.maps[0].span
            self.errors.add(extra.span, f"a file names one map; the first is at "
                            f"{first.line}:{first.col}")  # type: ignore[union-attr]  # a map statement has a span
        for block in self.file.blocks:
            before = len(self.errors.errors)
            self._declare(block)
            if len(self.errors.errors) > before:
                self.failed.add(block.name)
        for name in self.blocks:
            self._collect_mentions(name)
        self.mobile = {n for n, m in self.mentions.items() if any(x in self.regions for x in m)}
        for name, block in self.blocks.items():
            before = len(self.errors.errors)
            self.robots.append(self._robot(name, block))
            if len(self.errors.errors) > before:
                self.failed.add(name)

    # --- pass 1: blocks, sections, declarations ---
    def _declare(self, block: Block) -> None:
        if block.name in self.blocks:
            first = self.blocks[block.name].name_span
            self.errors.add(block.name_span, f"robot `{block.name}` is declared twice (first "
                            f"at {first.line}:{first.col})")
            return
        self.blocks[block.name] = block
        d = self.decl[block.name] = _Declared()
        for section in block.sections:
            kind = self._section_kind(section)
            if kind in ("env", "sys"):
                for st in section.statements:
                    for f in st.formulas:
                        self._declaration(block.name, d, kind, f)
            elif kind in ("asm", "gar"):
                for st in section.statements:
                    for extra in st.formulas[1:]:
                        self.errors.add(extra.span, "separate formulas with `;`, not `,`")

    def _section_kind(self, section: Section) -> str | None:
        name = section.name
        if name in SECTIONS:
            return name
        alias = SECTION_ALIASES.get(name)
        close = [alias] if alias else difflib.get_close_matches(name, SECTIONS, n=1, cutoff=0.5)
        hint = f"; did you mean `{close[0]}`?" if close else ""
        self.errors.add(section.name_span, f"unknown section `{name}`{hint} {SECTION_HELP}")
        return None

    def _declaration(self, robot: str, d: _Declared, kind: str, f: Formula) -> None:
        if not isinstance(f, Var):
            self.errors.add(f.span, f"a declaration in `{kind}` is a proposition name "
                            "(`Waste`, `R2.Mail`), not a formula")
            return
        name = f.name
        seen = d.own.get(name) or d.remote.get(name)
        if seen is not None:
            self.errors.add(f.span, f"`{name}` is declared twice in robot {robot} (first at "
                            f"{seen.line}:{seen.col})")
            return
        if "." in name:
            if kind == "sys":
                owner = name.split(".", 1)[0]
                self.errors.add(f.span, f"`{name}` belongs to robot {owner}: declare it in "
                                "env (an input of this robot), not in sys")
                return
            d.remote[name] = f.span
            d.order.append(name)
            return
        if name in self.regions:
            self.errors.add(f.span, f"`{name}` is a region of the map; a robot's location "
                            "propositions need no declaration")
            return
        d.own[name] = f.span
        if kind == "env":
            d.sensors.append(name)
            d.order.append(name)
        else:
            d.actions.append(name)

    def _formulas(self, robot: str) -> Iterator[tuple[str, Formula]]:
        """(kind, formula) of the asm and gar sections of `robot`, in order."""
        for section in self.blocks[robot].sections:
            if section.name in ("asm", "gar"):
                for st in section.statements:
                    for f in st.formulas[:1]:
                        yield section.name, f

    def _collect_mentions(self, robot: str) -> None:
        mentions: dict[str, SourceSpan | None] = {}
        for _, f in self._formulas(robot):
            for node in walk(f):
                if isinstance(node, Var) and node.name not in mentions:
                    mentions[node.name] = node.span
        self.mentions[robot] = mentions

    # --- pass 2: remote declarations and names in formulas ---
    def _robot(self, name: str, block: Block) -> Robot:
        d = self.decl[name]
        bad: set[str] = set()
        self.bad[name] = bad
        for remote, span in d.remote.items():
            message = self._remote_problem(name, remote)
            if message:
                if not self._may_be_damage(name, remote):
                    self.errors.add(span, message)
                d.bad.add(remote)
        for used, span in self.mentions[name].items():
            if used in d.bad:
                bad.add(used)
                continue
            message = self._use_problem(name, d, used)
            if message:
                bad.add(used)
                if not self._may_be_damage(name, used):
                    self.errors.add(span, message)
        robot = Robot(name, block.name_span, sensors=list(d.sensors), actions=list(d.actions),
                      mobile=name in self.mobile)
        robot.regions_used = [r for r in self.regions if r in self.mentions[name]]
        for kind, f in self._formulas(name):
            item = Item(f, f.span, self.source.text_at(f.span))
            (robot.assumptions if kind == "asm" else robot.guarantees).append(item)
        robot.remote_inputs = self._remote_inputs(name, d)
        robot.declared_inputs = list(d.order)
        return robot

    def _may_be_damage(self, robot: str, name: str) -> bool:
        """Whether a problem with `name` in `robot` may follow from a syntax error (what
        `self.damage` says was skipped) rather than be a mistake of its own."""
        damage = self.damage
        if damage.may_declare(robot, name):
            return True
        if "." not in name:
            return False
        owner, prop = name.split(".", 1)
        if owner not in self.blocks:
            return owner in damage.outside
        return damage.may_declare(owner, prop) or (owner in damage.formulas and prop in self.regions)

    def _remote_inputs(self, name: str, d: _Declared) -> list[str]:
        """Declared remote inputs in order, then the other robots' locations mentioned."""
        out = [n for n in d.order if "." in n]
        mentioned = set(self.mentions[name])
        for other in self.blocks:
            for region in self.regions:
                q = f"{other}.{region}"
                if q in mentioned and q not in d.remote:
                    out.append(q)
        return out

    def _remote_problem(self, robot: str, qname: str) -> str | None:
        owner, prop = qname.split(".", 1)
        if owner == robot:
            return (f"robot {robot} names itself through `{qname}`; write `{prop}`")
        if owner not in self.blocks:
            robots = list(self.blocks)
            return (f"no robot `{owner}` (in `{qname}`){_did_you_mean(owner, robots)}; "
                    f"robots: {', '.join(robots)}")
        od = self.decl[owner]
        if prop in od.own:
            return None
        if prop in self.regions:
            if owner in self.mobile:
                return None
            return (f"robot {owner} mentions no region, so it does not move: `{qname}` "
                    "cannot be its location")
        declared = od.sensors + od.actions
        candidates = declared + (self.regions if owner in self.mobile else [])
        hint = _did_you_mean(prop, candidates, prefix=f"{owner}.")
        listing = ", ".join(declared) if declared else "nothing"
        return f"`{qname}` names no proposition of {owner}{hint}; {owner} declares: {listing}"

    def _use_problem(self, robot: str, d: _Declared, name: str) -> str | None:
        if "." in name:
            if name in d.remote:
                return None
            message = self._remote_problem(robot, name)
            if message:
                return message
            if name.split(".", 1)[1] in self.regions:
                return None
            return (f"`{name}` is not declared in robot {robot}'s env; add `{name};` to "
                    "its env section")
        if name in d.own or name in self.regions:
            return None
        return self._undeclared(robot, d, name)

    def _undeclared(self, robot: str, d: _Declared, name: str) -> str:
        declared = d.order + d.actions
        candidates = declared + self.regions
        glued = _glued_prefix(name, set(candidates))
        if glued:
            return (f"`{name}` is read as a name; did you mean `{glued}`? (a prefix "
                    "operator is followed by a space or `(`)")
        if name.lower() in ("true", "false"):
            return f"undeclared proposition `{name}`; did you mean `{name.lower()}`?"
        hint = _did_you_mean(name, candidates)
        owners = [o for o in self.blocks if o != robot and name in self.decl[o].own]
        if owners and not hint:
            hint = (f" (`{name}` is a proposition of robot {owners[0]}: write "
                    f"`{owners[0]}.{name}` and declare it in env)")
        listing = ", ".join(declared) if declared else "nothing"
        message = f"undeclared proposition `{name}` in robot {robot}{hint}; declared: {listing}"
        if not self.regions and not hint:
            message = (f"undeclared proposition `{name}` in robot {robot}, and no map is "
                       f"named, so it is no region either; declared: {listing}")
        elif self.regions and not hint:
            message += f"; regions: {', '.join(self.regions)}"
        return message


def _did_you_mean(name: str, candidates: Iterable[str], prefix: str = "") -> str:
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    if not close:
        low = {c.lower(): c for c in candidates}
        close = [low[name.lower()]] if name.lower() in low else []
    return f" (did you mean `{prefix}{close[0]}`?)" if close else ""


def _glued_prefix(name: str, declared: set[str]) -> str | None:
    """`X a` when `name` is `Xa` and `a` is declared (also G, F, GF, XX...)."""
    ops = ""
    rest = name
    while rest[:1] in ("X", "G", "F") and len(rest) > 1:
        ops, rest = ops + rest[0], rest[1:]
        if rest in declared:
            return f"{' '.join(ops)} {rest}"
    return None
