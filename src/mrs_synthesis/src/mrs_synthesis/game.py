"""The GR(1) game: what every front end (.mrs, TLSF, slugsin) produces and the solver reads.

The game is the one of Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of Reactive(1)
designs", JCSS 78(3), 2012, as slugs implements it (../shared/DESIGN.md, "The GR(1) game"):

- ``env_init``   over inputs;
- ``sys_init``   over inputs and outputs;
- ``env_safety`` over inputs, outputs and next inputs (no next outputs);
- ``sys_safety`` over inputs, outputs, next inputs and next outputs;
- ``env_justice``/``sys_justice``: each conjunct is one justice condition (``GF j``); it
  may use next values.

Every part is a list of `Conjunct`, each keeping the formula, the source position and the
text it came from, so that diagnoses, minimal cores and the executor can point at the spec.
All variables are Boolean. A finite-domain variable (a robot's region) is an `IntVar`:
its bits are ordinary inputs or outputs, least significant first, and its values have
names. `defines` maps derived proposition names (``Yard`` = "the robot is in Yard") to
formulas over variables; formulas may use those names like variables.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from .logic.formula import Var, conj, substitute, variables

if TYPE_CHECKING:
    from .errors import SourceSpan
    from .logic.formula import Formula

INSIDE = "loc@inside"   # the fast/slow input "the robot is inside its sensed region" (spec.motion)
PARTS = ("env_init", "sys_init", "env_safety", "sys_safety", "env_justice", "sys_justice")


@dataclass
class Conjunct:
    """One conjunct of a part of the game.

    `span` is where it came from (None for generated conjuncts); `text` is its source text,
    or a description for generated ones; `origin` says what made it: ``"spec"`` for a
    user's formula, ``"topology"`` for region constraints, ``"rewrite"`` for a conjunct a
    rewrite to GR(1) produced (then `span` is the user formula's), ``"mutex"`` for the
    other robots' region exclusivity, and so on.
    """

    formula: Formula
    span: SourceSpan | None = None
    text: str = ""
    origin: str = "spec"

    def where(self) -> str:
        """``path:line:col`` of the conjunct, or its origin when generated."""
        return str(self.span) if self.span is not None else f"<{self.origin}>"


@dataclass
class IntVar:
    """A finite-domain variable encoded in binary by the Boolean variables `bits`.

    Value ``k`` (0-based) is the assignment with ``bits[i] == bool(k >> i & 1)``; `values`
    names the values (region names), so ``len(values) <= 2 ** len(bits)``. `owner` is
    ``"env"`` or ``"sys"``.
    """

    name: str
    bits: list[str]
    values: list[str]
    owner: str

    def value_formula(self, index: int, primed: bool = False) -> Formula:
        """The formula saying the variable has value number `index` (a conjunction of bits)."""
        from .logic.formula import Next, neg
        lits: list[Formula] = []
        for i, bit in enumerate(self.bits):
            v: Formula = Var(bit)
            if primed:
                v = Next(v)
            lits.append(v if (index >> i) & 1 else neg(v))
        return conj(lits)


@dataclass
class Game:
    """A GR(1) game; see the module docstring for what each part may mention.

    `inputs`/`outputs` are the Boolean variables of the environment and the system, in
    the order they were declared (bits of an `IntVar` included). `visible_inputs` and
    `visible_outputs` are the propositions a user wrote (for the automaton file), when
    they differ from the variables (derived region propositions, monitor variables).
    `notes` carries facts a front end wants reported with the verdict (for example a
    non-strict TLSF specification whose environment safety makes GR(1) semantics differ).
    `slow_outputs` are the outputs of slugs' ``[OUTPUT_S]`` section (``--IROSfastslow``):
    when there are any, every transition must also pass through a safe intermediate state
    in which the fast outputs have their new values and the slow ones their old values
    (`bdd.encoding.fastslow_safety`). `semantics` is how a .mrs robot's motion is
    modelled: ``"sync"`` (the paper's: a move between regions is one step, the region an
    output) or ``"fastslow"`` (`spec.motion`: a commanded region, output `command_var`,
    and a sensed one, input `sensed_var` with the input ``loc@inside``).
    """

    name: str
    inputs: list[str] = field(default_factory=list)
    outputs: list[str] = field(default_factory=list)
    env_init: list[Conjunct] = field(default_factory=list)
    sys_init: list[Conjunct] = field(default_factory=list)
    env_safety: list[Conjunct] = field(default_factory=list)
    sys_safety: list[Conjunct] = field(default_factory=list)
    env_justice: list[Conjunct] = field(default_factory=list)
    sys_justice: list[Conjunct] = field(default_factory=list)
    int_vars: list[IntVar] = field(default_factory=list)
    defines: dict[str, Formula] = field(default_factory=dict)
    visible_inputs: list[str] | None = None
    visible_outputs: list[str] | None = None
    auxiliary: list[str] = field(default_factory=list)
    source: str | None = None
    notes: list[str] = field(default_factory=list)
    slow_outputs: list[str] = field(default_factory=list)
    semantics: str = "sync"

    def parts(self) -> list[tuple[str, list[Conjunct]]]:
        """(part name, list of conjuncts) for the six parts, in the order of `PARTS`."""
        return [(name, getattr(self, name)) for name in PARTS]

    def expand(self, formula: Formula) -> Formula:
        """`formula` with every derived proposition of `defines` replaced by its definition."""
        if not self.defines:
            return formula
        return substitute(formula, self.defines)

    def region_var(self) -> IntVar | None:
        """The system `IntVar` of the robot's region (under fast/slow semantics its motion
        command), or None for a robot that does not move."""
        for v in self.int_vars:
            if v.owner == "sys":
                return v
        return None

    def sensed_var(self) -> IntVar | None:
        """The environment `IntVar` of the region the robot is sensed in (fast/slow
        semantics), or None."""
        for v in self.int_vars:
            if v.owner == "env":
                return v
        return None

    def check_scopes(self) -> list[tuple[Conjunct, str, str]]:
        """Who may mention what: a list of (conjunct, part, message) for each violation.

        The rules of the game (module docstring). Derived propositions count as the
        variables they are defined over. Undeclared names are reported too.
        """
        inputs, outputs = set(self.inputs), set(self.outputs)
        problems: list[tuple[Conjunct, str, str]] = []
        for part, conjuncts in self.parts():
            for c in conjuncts:
                now, nxt = variables(self.expand(c.formula))
                unknown = sorted((now | nxt) - inputs - outputs)
                if unknown:
                    problems.append((c, part, "undeclared variable " + ", ".join(unknown)))
                    continue
                msg = _scope_problem(part, now, nxt, inputs, outputs)
                if msg:
                    problems.append((c, part, msg))
        return problems

    def all_conjuncts(self) -> list[Conjunct]:
        return [c for _, cs in self.parts() for c in cs]


def _scope_problem(part: str, now: set[str], nxt: set[str], inputs: set[str],
                   outputs: set[str]) -> str | None:
    if part == "env_init":
        if nxt:
            return "an initial assumption cannot use X"
        if now & outputs:
            return "an initial assumption may mention inputs only, not " + ", ".join(sorted(now & outputs))
    elif part == "sys_init":
        if nxt:
            return "an initial guarantee cannot use X"
    elif part == "env_safety":
        if nxt & outputs:
            return ("an assumption cannot constrain the next value of outputs "
                    + ", ".join(sorted(nxt & outputs)))
    return None
