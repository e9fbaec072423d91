"""Reading and checking an automaton file (`<robot>.automaton.json`, format mrs-automaton/2).

The file is the strategy automaton A = (X, Y, Q, Q0, gamma, delta) of Zhao et al.,
*Controller Synthesis for ROS-based Multi-Robot Collaboration*, Section III.B: inputs X,
outputs Y, states Q labelled with their input and output values (gamma), initial states Q0
and successors (delta). The format is the contract of README.md, "The automaton file"; this
reader is independent of the writer in mrs_synthesis, so it checks everything: an unknown
format, missing or mistyped fields, duplicate ids, unknown successor ids, successors with
equal inputs and inputs the robot cannot observe are each one line naming the file
(`FileError`). It shares only the format's constants (`FORMAT`, `KEYS`, ...) with
mrs_synthesis.automaton, and is the one reader of automaton files above mrs_synthesis: the
executor, the mission runner (its cache, plan and monitor) and `mission_report` read them
through `load_automaton`.

Besides the paper's successor lists, every state gets an index from the input valuation
(an int, bit i = input i) to its successor, so a step of the executor is one dict lookup
instead of the paper's scan over the successors (`successor` vs `scan_successor`). Under
fast/slow semantics (`semantics` "fastslow") the region a robot is sensed in and whether
it is inside it are inputs too: they follow the propositions in the key (`input_key`).
"""

from __future__ import annotations

import collections
import os
import re
from collections.abc import Callable, Collection, Mapping, Sequence
from typing import Any, NoReturn

from mrs_synthesis.automaton import FASTSLOW_STATE_KEYS, FORMAT, FORMAT_V1, KEYS, SEMANTICS
from mrs_synthesis.automaton import STATE_KEYS as STATE_KEY_ORDER
from mrs_synthesis.errors import FileError
from mrs_synthesis.files import load_json, shown

from .assumption import KINDS, Assumption, ExprError, check_expr

TOP_KEYS = KEYS                  # the format's keys and constants are mrs_synthesis.automaton's
STATE_KEYS = frozenset(STATE_KEY_ORDER)
ASSUMPTION_KEYS = ("kind", "text", "location", "formula", "expr")
IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
INPUT_RE = re.compile(rf"(?:({IDENT})\.)?({IDENT})(@in)?\Z")
CERTAIN = "@in"      # suffix of a fast/slow reading "Rk is certainly in region p"
Fail = Callable[[str], NoReturn]    # a reader's `fail(problem)`: raises FileError naming the file


class State:
    """One state: its label (input and output values in the file's order), region, goal."""

    __slots__ = ("id", "inputs", "outputs", "region", "goal", "successors", "key", "next",
                 "inside", "goto")

    def __init__(self, sid: int, inputs: tuple[bool, ...], outputs: tuple[bool, ...],
                 region: str | None, goal: int, successors: tuple[int, ...], key: int,
                 inside: bool = True, goto: str | None = None) -> None:
        self.id = sid
        self.inputs = inputs          # tuple of bool, in Automaton.inputs order
        self.outputs = outputs        # tuple of bool, in Automaton.outputs order
        self.region = region          # region name, or None for a robot that does not move
        self.goal = goal              # index of the system justice condition pursued
        self.successors = successors  # tuple of state ids, as in the file
        self.key = key                # the input valuation as an int (`Automaton.input_key`)
        self.next: dict[int, State] | None = None   # {input key: successor State}, set by the loader
        self.inside = inside          # fast/slow: sensed inside `region` (else True)
        self.goto = goto if goto is not None else region   # fast/slow: the commanded region

    def __repr__(self) -> str:
        return f"State({self.id}, region={self.region!r}, goal={self.goal})"


class Automaton:
    """A checked automaton file. States are looked up by id in `states`."""

    def __init__(self, path: str, robot: str, spec: dict[str, Any], inputs: tuple[str, ...],
                 outputs: tuple[str, ...], auxiliary: frozenset[str], regions: tuple[str, ...],
                 initial: tuple[int, ...], states: Mapping[int, State],
                 assumptions: tuple[Assumption, ...], semantics: str = "sync") -> None:
        self.path = path
        self.robot = robot
        self.semantics = semantics          # "sync" or "fastslow"
        self.spec = spec                    # {"path": str, "sha256": str}, as in the file
        self.inputs = inputs                # tuple of names
        self.outputs = outputs              # tuple of names: actions, then auxiliary
        self.auxiliary = auxiliary          # frozenset of names
        self.actions = tuple(n for n in outputs if n not in auxiliary)
        self.regions = regions              # tuple of names; () for a robot that does not move
        self.initial = initial              # tuple of state ids
        self.states = states                # {id: State}
        self.assumptions = assumptions      # tuple of Assumption
        self._by_key: dict[int, list[State]] | None = None

    @property
    def mobile(self) -> bool:
        return bool(self.regions)

    @property
    def sensed(self) -> bool:
        """Whether the robot's region and `inside` are inputs (fast/slow and mobile)."""
        return self.semantics == "fastslow" and self.mobile

    def input_key(self, values: Mapping[str, bool], region: str | None = None,
                  inside: bool = True) -> int:
        """The int key of an input valuation given as {name: bool} (every input present),
        with the sensed `region` and `inside` of a fast/slow robot (ignored otherwise)."""
        key = 0
        bit = 1
        for name in self.inputs:
            if values[name]:
                key |= bit
            bit <<= 1
        if self.sensed:
            key |= (self.regions.index(region) << 1 | bool(inside)) * bit
        return key

    def valuation(self, key: int) -> dict[str, bool]:
        """The {name: bool} of an input key (its propositions; not a sensed region)."""
        return {name: bool(key >> i & 1) for i, name in enumerate(self.inputs)}

    def successor(self, state: State, key: int) -> State | None:
        """The successor of `state` whose inputs have `key`, or None: one dict lookup."""
        # the loader (`_index`) sets every state's `next`
        return state.next.get(key)  # type: ignore[union-attr]

    def scan_successor(self, state: State, values: tuple[bool, ...]) -> State | None:
        """The paper's Algorithm 1 lookup: scan the successors for inputs equal to `values`.

        `values` is the tuple of input values in `inputs` order. O(successors).
        """
        states = self.states
        for sid in state.successors:
            candidate = states[sid]
            if candidate.inputs == values:
                return candidate
        return None

    def initial_states(self, key: int, region: str | None = None) -> list[State]:
        """Initial states with input key `key` (and `region`, unless None), by id."""
        found = [self.states[i] for i in self.initial if self.states[i].key == key]
        if region is not None and not self.sensed:
            found = [s for s in found if s.region == region]
        return sorted(found, key=lambda s: s.id)

    def states_with_inputs(self, key: int) -> list[State]:
        """Every state whose inputs have `key`, by id (index built on first use)."""
        if self._by_key is None:
            by_key: dict[int, list[State]] = {}
            for sid in sorted(self.states):
                by_key.setdefault(self.states[sid].key, []).append(self.states[sid])
            self._by_key = by_key
        return list(self._by_key.get(key, ()))

    def action_values(self, state: State) -> dict[str, bool]:
        """{action: bool} of `state`, auxiliary outputs left out."""
        return {n: v for n, v in zip(self.outputs, state.outputs) if n not in self.auxiliary}


def load_automaton(path: str | os.PathLike[str], robot: str | None = None,
                   robots: Collection[str] | None = None,
                   sensors: Collection[str] | None = None) -> Automaton:
    """Read and check the automaton file at `path`.

    `robot`: the robot the file must be for. `robots`: the team (robot names), if known, so
    an input `Rk.p` of an unknown robot is rejected. `sensors`: the robot's own sensor names,
    if known. Raises FileError (one line naming the file) on any problem.
    """
    path = str(path)
    if path.endswith(".npz"):                     # the compact form (columns)
        from .compact import load_compact_automaton
        return load_compact_automaton(path, robot=robot, robots=robots, sensors=sensors)
    doc = load_json(path, limit=None)       # automata of millions of transitions are large
    return parse_automaton(doc, path, robot=robot, robots=robots, sensors=sensors)


def parse_automaton(doc: Any, path: str = "<automaton>", robot: str | None = None,
                    robots: Collection[str] | None = None,
                    sensors: Collection[str] | None = None) -> Automaton:
    """Check an automaton given as parsed JSON; see `load_automaton`."""
    def fail(problem: str) -> NoReturn:
        raise FileError(path, problem)

    if not isinstance(doc, dict):
        fail("the top level must be a JSON object")
    if "format" not in doc:
        fail(f"no 'format' key; expected \"format\": \"{FORMAT}\"")
    if doc["format"] == FORMAT_V1 and "semantics" not in doc:
        doc = dict(doc, semantics="sync")      # written before fast/slow semantics existed
    elif doc["format"] != FORMAT:
        fail(f"unknown format {_short(doc['format'])}; this executor reads {FORMAT!r}")
    missing = [k for k in TOP_KEYS if k not in doc]
    if missing:
        fail(f"missing top-level key(s): {', '.join(missing)}")
    name = doc["robot"]
    if not isinstance(name, str) or not re.fullmatch(IDENT, name):
        fail(f"'robot' must be a robot name, got {_short(name)}")
    if robot is not None and name != robot:
        fail(f"the automaton is for robot {name}, not {robot}")
    spec = doc["spec"]
    if not isinstance(spec, dict) or not all(isinstance(spec.get(k), str) for k in ("path", "sha256")):
        fail("'spec' must be {\"path\": str, \"sha256\": str}")
    inputs = _names(doc, "inputs", fail)
    outputs = _names(doc, "outputs", fail)
    auxiliary = _names(doc, "auxiliary", fail)
    regions = _names(doc, "regions", fail)
    semantics = doc["semantics"]
    if semantics not in SEMANTICS:
        fail(f"'semantics' must be one of {', '.join(SEMANTICS)}, got {_short(semantics)}")
    _check_names(name, inputs, outputs, auxiliary, regions, robots, sensors, fail)
    sensed = semantics == "fastslow" and bool(regions)
    states = _states(doc["states"], inputs, outputs, regions, sensed, fail)
    initial = _initial(doc["initial"], states, fail)
    _index(states, fail)
    names = set(inputs) | set(outputs) | set(regions)
    if sensed:
        names |= {f"{r}@{v}" for r in regions for v in ("loc", "goto")} | {"loc@inside"}
    assumptions = _assumptions(doc["assumptions"], names, fail)
    return Automaton(path, name, dict(spec), inputs, outputs, frozenset(auxiliary), regions,
                     initial, states, assumptions, semantics)


def _names(doc: Mapping[str, Any], key: str, fail: Fail) -> tuple[str, ...]:
    value = doc[key]
    if not isinstance(value, list) or not all(isinstance(n, str) and n for n in value):
        fail(f"'{key}' must be a list of names, got {_short(value)}")
    dup = sorted(n for n, k in collections.Counter(value).items() if k > 1)
    if dup:
        fail(f"'{key}' lists {', '.join(dup)} more than once")
    return tuple(value)


def _check_names(robot: str, inputs: Sequence[str], outputs: Sequence[str],
                 auxiliary: Sequence[str], regions: Sequence[str],
                 robots: Collection[str] | None, sensors: Collection[str] | None,
                 fail: Fail) -> None:
    """Inputs must be observable by `robot`: own sensors or another robot's propositions."""
    both = sorted(set(inputs) & set(outputs))
    if both:
        fail(f"{', '.join(both)} listed as both input and output")
    extra = sorted(set(auxiliary) - set(outputs))
    if extra:
        fail(f"auxiliary {', '.join(extra)} not among the outputs")
    for name in inputs:
        m = INPUT_RE.match(name)
        if not m or (m.group(3) and (m.group(1) is None or m.group(2) not in regions)):
            fail(f"input {name!r} is neither a sensor name nor ROBOT.proposition "
                 "(or ROBOT.region@in)")
        owner, prop, _ = m.groups()
        if owner == robot:
            fail(f"input {name} is {robot}'s own proposition; {robot} cannot observe it as an input")
        if owner is None and name in regions:
            fail(f"input {name} is one of {robot}'s regions; its location is an output")
        if owner is not None and robots is not None and owner not in robots:
            fail(f"input {name}: {robot} cannot observe robot {owner}, not in the team "
                 f"({', '.join(sorted(robots)) or 'none'})")
        if owner is None and sensors is not None and name not in sensors:
            fail(f"input {name}: {robot} has no sensor {name} (sensors: "
                 f"{', '.join(sorted(sensors)) or 'none'})")
    clash = sorted(set(outputs) & set(regions))
    if clash:
        fail(f"{', '.join(clash)} listed as both output and region")


def _states(items: Any, inputs: tuple[str, ...], outputs: tuple[str, ...],
            regions: tuple[str, ...], sensed: bool, fail: Fail) -> dict[int, State]:
    if not isinstance(items, list) or not items:
        fail("'states' must be a non-empty list")
    input_set, output_set, region_set = set(inputs), set(outputs), set(regions)
    keys = STATE_KEYS | set(FASTSLOW_STATE_KEYS) if sensed else STATE_KEYS
    states: dict[int, State] = {}
    for pos, st in enumerate(items):
        where = f"states[{pos}]"
        if not isinstance(st, dict):
            fail(f"{where} is not an object")
        if st.keys() != keys:
            lacking = sorted(keys - st.keys())
            unknown = sorted(st.keys() - keys)
            fail(f"{where}: " + "; ".join(
                ([f"missing {', '.join(lacking)}"] if lacking else [])
                + ([f"unknown key(s) {', '.join(unknown)}"] if unknown else [])))
        sid = st["id"]
        if not _is_int(sid):
            fail(f"{where}: 'id' must be an integer, got {_short(sid)}")
        where = f"state {sid}"
        if sid in states:
            fail(f"duplicate state id {sid}")
        ins = _valuation(st["inputs"], inputs, input_set, f"{where}: 'inputs'", fail)
        outs = _valuation(st["outputs"], outputs, output_set, f"{where}: 'outputs'", fail)
        region = st["region"]
        if region is not None and not isinstance(region, str):
            fail(f"{where}: region {_short(region)} is neither a region name nor null")
        if regions and region not in region_set:
            fail(f"{where}: region {_short(region)} is not one of {', '.join(regions)}")
        if not regions and region is not None:
            fail(f"{where}: region {_short(region)} but the robot has no regions (expected null)")
        if not _is_int(st["goal"]) or st["goal"] < 0:
            fail(f"{where}: 'goal' must be an integer >= 0, got {_short(st['goal'])}")
        succ = st["successors"]
        if type(succ) is not list or not all(type(i) is int for i in succ):
            fail(f"{where}: 'successors' must be a list of state ids")
        key = sum(1 << i for i, v in enumerate(ins) if v)
        inside, goto = True, None
        if sensed:
            inside, goto = st["inside"], st["goto"]
            if type(inside) is not bool:
                fail(f"{where}: 'inside' must be true or false, got {_short(inside)}")
            if goto not in region_set:
                fail(f"{where}: goto {_short(goto)} is not one of {', '.join(regions)}")
            key |= (regions.index(region) << 1 | inside) << len(inputs)
        states[sid] = State(sid, ins, outs, region, st["goal"], tuple(succ), key, inside, goto)
    return states


def _valuation(value: Any, names: Sequence[str], name_set: set[str], where: str,
               fail: Fail) -> tuple[bool, ...]:
    if not isinstance(value, dict):
        fail(f"{where} must be an object {{name: bool}}")
    if value.keys() != name_set:
        lacking = sorted(name_set - value.keys())
        unknown = sorted(value.keys() - name_set)
        fail(f"{where}: " + "; ".join(
            ([f"no value for {', '.join(lacking)}"] if lacking else [])
            + ([f"unknown name(s) {', '.join(unknown)}"] if unknown else [])))
    out = tuple([value[n] for n in names])
    if not all(type(v) is bool for v in out):
        n, v = next((n, v) for n, v in zip(names, out) if type(v) is not bool)
        fail(f"{where}: {n} must be true or false, got {_short(v)}")
    return out


def _initial(value: Any, states: Mapping[int, State], fail: Fail) -> tuple[int, ...]:
    if not isinstance(value, list) or not all(_is_int(i) for i in value):
        fail("'initial' must be a list of state ids")
    if not value:
        fail("'initial' is empty: the automaton has no initial state")
    unknown = sorted({i for i in value if i not in states})
    if unknown:
        fail(f"initial state(s) {', '.join(map(str, unknown))} not among the states")
    return tuple(dict.fromkeys(value))


def _index(states: Mapping[int, State], fail: Fail) -> None:
    """Set each state's {input key: successor}; successors must have distinct inputs."""
    for state in states.values():
        try:
            nxt = {t.key: t for t in [states[sid] for sid in state.successors]}
        except KeyError as exc:
            fail(f"state {state.id}: successor {exc.args[0]} is not a state")
        if len(nxt) != len(state.successors) and len(nxt) != len(set(state.successors)):
            seen: dict[int, int] = {}       # input key -> the first successor with it
            for sid in state.successors:
                other = seen.setdefault(states[sid].key, sid)
                if other != sid:
                    fail(f"state {state.id}: successors {other} and {sid} have equal inputs")
        state.next = nxt


def _assumptions(items: Any, names: Collection[str], fail: Fail) -> tuple[Assumption, ...]:
    if not isinstance(items, list):
        fail("'assumptions' must be a list")
    out: list[Assumption] = []
    for pos, item in enumerate(items):
        where = f"assumptions[{pos}]"
        if not isinstance(item, dict):
            fail(f"{where} is not an object")
        lacking = [k for k in ASSUMPTION_KEYS if k not in item]
        if lacking:
            fail(f"{where}: missing {', '.join(lacking)}")
        if not isinstance(item["kind"], str) or item["kind"] not in KINDS:
            fail(f"{where}: kind {_short(item['kind'])}; valid: {', '.join(KINDS)}")
        for k in ("text", "location", "formula"):
            if not isinstance(item[k], str):
                fail(f"{where}: '{k}' must be a string")
        try:
            depth = check_expr(item["expr"], names)
        except ExprError as exc:
            fail(f"{where} ({item['location']}): expr: {exc}")
        limit = 0 if item["kind"] == "initial" else 1
        if depth > limit:
            fail(f"{where} ({item['location']}): expr nests X {depth} deep; "
                 f"{item['kind']} assumptions allow {limit}")
        out.append(Assumption(item["kind"], item["text"], item["location"], item["formula"],
                              item["expr"]))
    return tuple(out)


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _short(value: object) -> str:
    return shown(value, 40)
