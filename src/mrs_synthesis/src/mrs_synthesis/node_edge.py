"""What every node shares at its ROS edge, without importing ROS (docs/packaging.md,
"Packages").

- `ParamError`: a bad `~param`, ``node: ~name: problem`` (the problem names the value and
  what is expected); a node prints it as one line and exits 2.
- `read_params(cls, given, node)`: the `~params` of a frozen dataclass, read once from
  `given` (the dict ``rospy.get_param("~", {})``): each field is a parameter of its name
  (after `prefix`), converted to the field's type (bool, int, float, str, or a tuple for a
  list of names) and checked against the range its `param(...)` metadata gives; a class
  with a `check()` method (the cores' configs) is checked as a whole too, its ValueError
  becoming a `ParamError` naming the parameter its message mentions first.
- `parameter_warnings`: one line per private parameter a node was given but does not read,
  naming the known name nearest to it (`difflib`), or saying what the node does instead.
- `RosoutHandler`, `route_to_rosout`: the cores log with `logging.getLogger(__name__)`;
  the handler forwards each record to rosout at its level (DEBUG -> logdebug, INFO ->
  loginfo, WARNING -> logwarn, ERROR -> logerr, CRITICAL -> logfatal), with the traceback
  of a record logged with `exc_info`.
- `bug_text`: the line and traceback a node logs for an exception that is not the
  project's (a bug), at its error boundary.
- `drop_rospy_clock(ros)`: ends rospy's own `/clock` subscription, for a process that
  sets ROS time itself from another source (the bridge, which publishes the clock; nodes
  and the runner that take their time from stamps).
- `load_library(name, setup)`: one of the project's C libraries (`libmrs_mcl.so`,
  `libmrs_raycast.so`), loaded through ctypes once per process from LD_LIBRARY_PATH,
  where catkin's `setup.bash` puts the devel space's `lib`.

No ROS is imported: a node passes rospy to `route_to_rosout` and `drop_rospy_clock`, so
this module, and
mrs_synthesis, load and are tested without ROS.
"""

from __future__ import annotations

import ctypes
import dataclasses
import difflib
import logging
import math
import re
import traceback
import typing
from collections.abc import Callable, Iterable, Mapping
from typing import Any, TypeVar

from .errors import MrsError

T = TypeVar("T")


class ParamError(MrsError):
    """A bad node parameter: ``node: ~name: problem`` (``node: problem`` without a name)."""

    def __init__(self, name: str | None, problem: str, node: str = "") -> None:
        head = f"{node}: " if node else ""
        where = f"~{name}: " if name else ""
        super().__init__(f"{head}{where}{problem}")
        self.node = node
        self.name = name
        self.problem = problem


# -- parameters ---------------------------------------------------------------------------

KINDS = {bool: "true or false", int: "an integer", float: "a number", str: "a string",
         tuple: "a list of names"}


def param(default: Any = dataclasses.MISSING, *, at_least: float | None = None,
          above: float | None = None, at_most: float | None = None,
          choices: Iterable[str] | None = None, required: str | None = None,
          kind: str | None = None) -> Any:
    """A dataclass field that is a `~param`: its `default` and its range (`at_least` <=
    value, `above` < value, value <= `at_most`, one of `choices`; `required`: the
    parameter must be given and not empty, the text says what it is); `kind` names what
    is expected in an error ("a list of topic names"; by default the type's "a number")."""
    meta = {"at_least": at_least, "above": above, "at_most": at_most,
            "choices": tuple(choices) if choices is not None else None, "required": required,
            "kind": kind}
    return dataclasses.field(default=default, metadata={"param": meta})


def read_params(cls: type[T], given: Mapping[str, Any], node: str, *, prefix: str = "",
                defaults: Mapping[str, Any] | None = None, fixed: Mapping[str, Any] | None = None,
                check: bool = True) -> T:
    """An instance of the dataclass `cls` from the private parameters `given`.

    Field f is the parameter ``prefix + f.name``; when it is not given, f's value is
    ``defaults[f.name]`` (a default computed at start-up) or f's default. Fields in `fixed`
    are not parameters: they take the value given there. With `check`, a `check()` method
    of the instance is called. Raises `ParamError` naming the first bad parameter.
    """
    hints = typing.get_type_hints(cls)
    values = {}
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]  # cls is a dataclass
        if fixed is not None and f.name in fixed:
            values[f.name] = fixed[f.name]
            continue
        name = prefix + f.name
        meta = f.metadata.get("param")
        raw = given.get(name, dataclasses.MISSING)
        if name in given:
            value = convert(name, raw, hints[f.name], node, meta["kind"] if meta else None)
        elif defaults is not None and f.name in defaults:
            value = defaults[f.name]
        elif f.default is not dataclasses.MISSING:
            value = f.default
        elif f.default_factory is not dataclasses.MISSING:
            value = f.default_factory()
        else:
            required = meta["required"] if meta else None
            raise ParamError(name, "required" + (f": {required}" if required else ""), node)
        _check_range(name, value, meta, node, value if raw is dataclasses.MISSING else raw)
        values[f.name] = value
    config = cls(**values)
    if check and callable(getattr(config, "check", None)):
        checked(config, node, {f.name: prefix + f.name
                               for f in dataclasses.fields(cls)})  # type: ignore[arg-type]
    return config


def checked(config: T, node: str, names: Mapping[str, str]) -> T:
    """`config` after its `check()`; a ValueError of it is a `ParamError` naming the
    parameter (`names`: field -> parameter name) whose field its message mentions first."""
    try:
        config.check()  # type: ignore[attr-defined]  # callers pass a config with check()
    except ValueError as exc:
        raise ParamError(mentioned(str(exc), names), str(exc), node) from None
    return config


def mentioned(message: str, names: Mapping[str, str]) -> str | None:
    """The parameter (of `names`, field -> parameter) whose field name comes first in
    `message` as a whole word, or None."""
    found = []
    for field_name, name in names.items():
        m = re.search(rf"\b{re.escape(field_name)}\b", message)
        if m:
            found.append((m.start(), -len(field_name), name))
    return min(found)[2] if found else None


def param_names(cls: type, prefix: str = "", skip: Iterable[str] = ()) -> set[str]:
    """The parameter names `read_params(cls, ..., prefix=prefix)` reads (fields of `skip`
    left out: they are `fixed`)."""
    skip = set(skip)
    return {prefix + f.name for f in dataclasses.fields(cls) if f.name not in skip}


def convert(name: str, raw: Any, kind: Any, node: str = "", expected: str | None = None) -> Any:
    """`raw` as `kind` (bool, int, float, str, a tuple of names, or Any for as given);
    `ParamError` naming `~name`, the value and what is expected (`expected`, or the kind's
    "a number", ...) otherwise. Numbers may be given as text ("0.5"), booleans as
    "true"/"false" (or 0/1); floats must be finite; a list of names may be one name."""
    origin = typing.get_origin(kind) or kind
    if origin in (Any, object, dict):
        return raw
    try:
        if origin is bool:
            return _to_bool(raw)
        if origin is int:
            number = _to_number(raw)
            if number != int(number):
                raise ValueError
            return int(number)
        if origin is float:
            return float(_to_number(raw))
        if origin is str:
            if not isinstance(raw, str):
                raise ValueError
            return raw
        if origin in (tuple, list):
            items = [raw] if isinstance(raw, str) else raw
            if not isinstance(items, (list, tuple)) or \
                    not all(isinstance(item, str) and item for item in items):
                raise ValueError
            return tuple(item for item in items if item)
    except (TypeError, ValueError, OverflowError):
        what = expected or KINDS.get(origin, getattr(origin, "__name__", str(origin)))
        raise ParamError(name, f"must be {what}, got {raw!r}", node) from None
    raise AssertionError(f"~{name}: no conversion to {kind!r}")


def _to_bool(raw: Any) -> bool:
    if isinstance(raw, bool):
        return raw
    if isinstance(raw, str) and raw.lower() in ("true", "false"):
        return raw.lower() == "true"
    if isinstance(raw, int) and raw in (0, 1):
        return bool(raw)
    raise ValueError


def _to_number(raw: Any) -> float | int:
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        raise ValueError
    if isinstance(raw, str) and "_" in raw:    # Python's float("1_0") is 10; strtod, the
        raise ValueError                        # C++ nodes' reader, refuses it: so do we
    number = float(raw) if isinstance(raw, str) else raw
    if not math.isfinite(number):
        raise ValueError
    return number


def _check_range(name: str, value: Any, meta: Mapping[str, Any] | None, node: str,
                 shown: Any) -> None:
    """ParamError unless `value` is in the range of `meta`; `shown` is the value given."""
    if not meta:
        return
    if meta["required"] is not None and value in ("", (), None):
        raise ParamError(name, f"required: {meta['required']}", node)
    if meta["choices"] is not None and value not in meta["choices"]:
        raise ParamError(name, f"must be one of {', '.join(meta['choices'])}, got {shown!r}", node)
    for key, ok, op in (("at_least", lambda v, b: v >= b, ">="), ("above", lambda v, b: v > b, ">"),
                        ("at_most", lambda v, b: v <= b, "<=")):
        bound = meta[key]
        if bound is not None and not ok(value, bound):
            raise ParamError(name, f"must be {op} {bound:g}, got {shown!r}", node)


def nearest_name(name: str, known: Iterable[str]) -> str | None:
    """The name of `known` most similar to `name` (None when `known` is empty)."""
    matches = difflib.get_close_matches(name, sorted(known), n=1, cutoff=0.0)
    return matches[0] if matches else None


def unknown_parameters(given: Iterable[str], known: Iterable[str]) -> list[tuple[str, str | None]]:
    """[(name, nearest known name)] for every name of `given` not in `known`, sorted."""
    known = set(known)
    return [(name, nearest_name(name, known)) for name in sorted(given) if name not in known]


def parameter_warnings(node: str, given: Iterable[str], known: Iterable[str],
                       unimplemented: Mapping[str, str] | None = None) -> list[str]:
    """One line per name of `given` that the node `node` does not implement: an unknown
    one, naming the nearest known (or accepted) one, and one of `unimplemented` (name ->
    what the node does instead), which is accepted but has no effect."""
    unimplemented = dict(unimplemented or {})
    lines = []
    for name, near in unknown_parameters(given, set(known) | set(unimplemented)):
        hint = f"; the nearest known one is ~{near}" if near else ""
        lines.append(f"{node}: unknown parameter ~{name} (ignored){hint}")
    for name in sorted(set(given) & set(unimplemented) - set(known)):
        lines.append(f"{node}: ~{name} is accepted but not implemented (ignored): "
                     f"{unimplemented[name]}")
    return lines


# -- logging to rosout --------------------------------------------------------------------

LEVELS = ((logging.CRITICAL, "logfatal"), (logging.ERROR, "logerr"),
          (logging.WARNING, "logwarn"), (logging.INFO, "loginfo"))


class RosoutHandler(logging.Handler):
    """Forwards `logging` records to rosout through `ros`'s functions (rospy, or anything
    with logdebug, loginfo, logwarn, logerr and logfatal taking one string)."""

    def __init__(self, ros: Any) -> None:
        super().__init__()
        self.ros = ros

    def emit(self, record: logging.LogRecord) -> None:
        try:
            text = self.format(record)
            getattr(self.ros, rosout_function(record.levelno))(text)
        except Exception:      # logging's contract: a handler never raises into the caller
            self.handleError(record)


def rosout_function(levelno: int) -> str:
    """The rospy function of a logging level: logfatal, logerr, logwarn, loginfo, logdebug."""
    for level, function in LEVELS:
        if levelno >= level:
            return function
    return "logdebug"


def route_to_rosout(ros: Any, *names: str, level: int = logging.INFO) -> list[logging.Logger]:
    """Send the records (`level` and up) of the loggers `names` to rosout through `ros`
    (the node passes rospy), once each (no propagation to the root logger, whose handlers
    would print them a second time); returns the loggers."""
    loggers = []
    for name in names:
        logger = logging.getLogger(name)
        if not any(isinstance(h, RosoutHandler) for h in logger.handlers):
            logger.addHandler(RosoutHandler(ros))
        logger.setLevel(level)
        logger.propagate = False
        loggers.append(logger)
    return loggers


# -- the error boundary -------------------------------------------------------------------

def bug_text(node: str, exc: BaseException) -> str:
    """What a node logs for `exc`, an exception that is not the project's (a bug): one
    line ``node: internal error: Type: message`` and the traceback."""
    trace = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)).rstrip()
    return f"{node}: internal error: {type(exc).__name__}: {exc}\n{trace}"



def error_line(node: str, exc: MrsError) -> str:
    """The one line a node logs for the project's error `exc` at start-up, before it exits
    2: ``node: ...`` (a `ParamError` of `read_params` names its node already)."""
    if isinstance(exc, ParamError) and exc.node:
        return str(exc)
    return f"{node}: {exc}"


def run_node(ros: Any, node: str, logger: str, build: Callable[[dict[str, Any]], object],
             fatal: tuple[type[MrsError], ...] = (MrsError,)) -> None:
    """The `main` of a node through `ros` (rospy): `init_node(node)`, the records of
    `logger` to rosout, `build(its private parameters)`, then spin; a `fatal` error of
    `build` is one line (`error_line`) and exit status 2."""
    ros.init_node(node)
    route_to_rosout(ros, logger)
    try:
        build(ros.get_param("~", {}))
    except fatal as exc:
        ros.logfatal(error_line(node, exc))
        raise SystemExit(2) from None
    ros.spin()


_LIBRARIES: dict[str, Any] = {}


def drop_rospy_clock(ros: Any) -> bool:
    """End the `/clock` subscription `ros` (rospy) made at `init_node` under
    `/use_sim_time`, for a process that sets ROS time itself
    (`rospy.rostime._set_rostime`, as that subscription's callback does) from another
    source. rospy 1.15 keeps it in `rospy.impl.simtime._clock_sub`; returns whether there
    was one."""
    simtime = ros.impl.simtime
    sub = getattr(simtime, "_clock_sub", None)
    if sub is None:
        return False
    sub.unregister()
    simtime._clock_sub = None
    return True


def load_library(name: str, setup: Callable[[Any], None] = lambda lib: None) -> Any:
    """The C library `name` (``libmrs_mcl.so``), loaded once per process; the dynamic
    loader looks it up on LD_LIBRARY_PATH. `setup(lib)` declares its functions' types at
    the first load. FileNotFoundError when it is not built."""
    if name not in _LIBRARIES:
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            raise FileNotFoundError(f"{name} is not on LD_LIBRARY_PATH: build the "
                                    "workspace (catkin_make, or make setup)") from None
        setup(lib)
        _LIBRARIES[name] = lib
    return _LIBRARIES[name]
