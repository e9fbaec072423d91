"""Reading input files whole, safely: text, YAML and JSON.

Every problem is the project's error naming the file (and the line and column where there
is one), never a traceback, and no file can exhaust the stack, the memory or the time
(`mrs_synthesis.limits`):

- `read_text(path)`: at most MAX_TEXT_BYTES, UTF-8 (a bad byte is reported at its line
  and column);
- `load_yaml(path)`: (document, root node) as `yaml.safe_load` and `yaml.compose` give
  them, with the nesting at most MAX_YAML_DEPTH, no alias that refers to itself, at most
  MAX_YAML_NODES nodes with every alias expanded (a billion-laughs document is refused
  before anything is built), and a bad tag or value (``!!int x``, an integer of 5,000
  digits) reported at its position;
- `load_json(path)`: the document, with numbers of at most MAX_DIGITS digits, no NaN or
  Infinity, and a nesting deeper than the JSON decoder can follow reported as such.
"""

from __future__ import annotations

import json
import os
import reprlib
from collections.abc import Sequence
from typing import Any, NoReturn

import yaml

from .errors import FileError, MrsError
from .limits import MAX_DIGITS, MAX_INT, MAX_TEXT_BYTES, MAX_YAML_DEPTH, MAX_YAML_NODES


class TextFileError(FileError):
    """A problem in a text file (YAML, JSON, ...), one line: ``path[:line:col]: error: [key: ]problem``.

    `problem` is the problem, `detail` what the YAML library said about it (may be ""),
    `line`/`col` 1-based (None when unknown), `key` the key path of the value at fault.
    """

    def __init__(self, path: object, problem: str, key: str | None = None, line: int | None = None,
                 col: int | None = None, detail: str = "") -> None:
        where = f"{path}:{line}:{col}" if line else str(path)
        text = f"{key}: {problem}" if key else problem
        if detail:
            text += f": {detail}"
        MrsError.__init__(self, f"{where}: error: {text}")
        self.path = str(path)
        self.problem = problem
        self.detail = detail
        self.key = key
        self.line = line
        self.col = col

    def sentence(self) -> str:
        """The problem with its place in words (``... at line 3, column 5: ...``), for
        callers that name the file themselves."""
        at = f" at line {self.line}, column {self.col}" if self.line else ""
        return f"{self.problem}{at}" + (f": {self.detail}" if self.detail else "")


class TextFileErrors(TextFileError):
    """Every problem found in one text file (a scenario), one line each, sorted by line and
    column. It is a `TextFileError` with the place and problem of the first one, so a
    caller that handles one problem handles several; `errors` lists them all."""

    def __init__(self, errors: Sequence[TextFileError]) -> None:
        errors = sorted(errors, key=lambda e: (e.line or 0, e.col or 0))
        first = errors[0]
        super().__init__(first.path, first.problem, first.key, first.line, first.col, first.detail)
        self.errors = errors
        MrsError.__init__(self, "\n".join(str(e) for e in errors))

    def __len__(self) -> int:
        return len(self.errors)


def raise_all(errors: Sequence[TextFileError]) -> None:
    """Raise the `TextFileError`s `errors`: the one alone, or several as `TextFileErrors`;
    nothing when there are none."""
    if len(errors) == 1:
        raise errors[0]
    if errors:
        raise TextFileErrors(errors)


def read_bytes(path: str | os.PathLike[str], limit: int | None = MAX_TEXT_BYTES) -> bytes:
    """The bytes of the file at `path` (at most `limit`; None: no limit); `TextFileError`
    naming the file when it is missing, unreadable or too large."""
    path = str(path)
    try:
        if os.path.exists(path) and not os.path.isfile(path) and not os.path.isdir(path):
            raise TextFileError(path, "not a regular file")     # a FIFO or a terminal would block
        with open(path, "rb") as f:
            size = os.fstat(f.fileno()).st_size
            if limit is not None and size > limit:
                raise TextFileError(path, f"the file has {size} bytes; at most {limit} are read")
            data = f.read()
    except FileNotFoundError:
        raise TextFileError(path, "no such file") from None
    except IsADirectoryError:
        raise TextFileError(path, "a directory, not a file") from None
    except OSError as exc:
        raise TextFileError(path, exc.strerror or str(exc)) from None
    return data


def decode(path: str | os.PathLike[str], data: bytes) -> str:
    """`data` as UTF-8 text; a bad byte is a `TextFileError` at its line and column."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise TextFileError(str(path), f"not UTF-8 text (byte 0x{data[exc.start]:02x})",
                            line=line, col=col) from None


def read_text(path: str | os.PathLike[str], limit: int | None = MAX_TEXT_BYTES) -> str:
    """The UTF-8 text of the file at `path` (see `read_bytes` and `decode`)."""
    return decode(path, read_bytes(path, limit))


# --- YAML -----------------------------------------------------------------------------------

class _Refused(yaml.MarkedYAMLError):
    """What `_Loader` refuses (too deep, an alias bomb, a bad value), at a position."""

    def __init__(self, problem: str, mark: Any) -> None:     # PyYAML's Mark or libyaml's
        super().__init__(problem=problem, problem_mark=mark)


def _construct_object(self: yaml.constructor.BaseConstructor, node: yaml.Node, deep: bool = False) -> Any:
    """SafeConstructor.construct_object, with any failure of a constructor (`!!int x`,
    ...) and integers beyond MAX_INT reported at the node."""
    if isinstance(node, yaml.ScalarNode) and node.tag == "tag:yaml.org,2002:int":
        digits = sum(c.isdigit() for c in node.value)
        if digits > MAX_DIGITS:             # before int(), which refuses 4,300 digits anyway
            raise _Refused(f"an integer of {digits} digits; at most {MAX_DIGITS} are read",
                           node.start_mark)
    try:
        value = yaml.constructor.BaseConstructor.construct_object(self, node, deep)
    except yaml.YAMLError:
        raise
    except Exception as exc:
        raise _Refused(f"cannot read this {_tag(node)} value: {_short(str(exc))}",
                       node.start_mark) from None
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_INT:
        raise _Refused(f"an integer of {len(str(abs(value)))} digits; at most {MAX_DIGITS} are "
                       "read", node.start_mark)
    return value


class _Loader(yaml.SafeLoader):
    """PyYAML's pure-Python safe loader with a bound on nesting (its composer recurses)."""

    construct_object = _construct_object

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                mark = self.peek_event().start_mark
                raise _Refused(f"nested more than {MAX_YAML_DEPTH} levels deep", mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


if yaml.__with_libyaml__:
    class _CLoader(yaml.CSafeLoader):
        """libyaml's parser and composer (several times faster) with the same constructor;
        `_check_depth` reads the events first, since its composer recurses in C."""

        construct_object = _construct_object
else:                                   # pragma: no cover (Debian's python3-yaml has it)
    _CLoader = None  # type: ignore[misc, assignment]  # (then load_yaml uses _Loader)


def _check_depth(text: str) -> None:
    """`_Refused` at the first collection nested deeper than MAX_YAML_DEPTH (libyaml's
    events; iterative); syntax errors surface here as the YAMLError they are."""
    depth = 0
    for event in yaml.parse(text, Loader=yaml.CSafeLoader):
        if isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            depth += 1
            if depth > MAX_YAML_DEPTH:
                raise _Refused(f"nested more than {MAX_YAML_DEPTH} levels deep", event.start_mark)
        elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
            depth -= 1


def shown(value: object, width: int = 60) -> str:
    """`repr(value)` cut to `width` characters, for messages that quote a bad value."""
    text = _REPR.repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."


_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 60
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 6
_REPR.maxlevel = 3


def _tag(node: yaml.Node) -> str:
    return node.tag.rsplit(":", 1)[-1] if node.tag else "YAML"


def _short(text: str, n: int = 80) -> str:
    return text if len(text) <= n else text[:n - 3] + "..."


def load_yaml(path: str | os.PathLike[str]) -> tuple[Any, yaml.Node | None]:
    """(document, root node or None) of the YAML file at `path`; every problem is a
    `TextFileError` naming the file, with the line and column where there is one."""
    path = str(path)
    text = read_text(path)
    try:
        if _CLoader is not None:
            _check_depth(text)
        loader = (_CLoader or _Loader)(text)  # type: ignore[truthy-function]  # None without libyaml
    except yaml.reader.ReaderError as exc:        # a character YAML does not allow
        raise _reader_error(path, text, exc) from None
    except yaml.YAMLError as exc:
        raise _yaml_error(path, exc) from None
    try:
        node = loader.get_single_node()
        if node is None:
            return None, None
        _check_aliases(node)
        return loader.construct_document(node), node
    except yaml.reader.ReaderError as exc:
        raise _reader_error(path, text, exc) from None
    except yaml.YAMLError as exc:
        raise _yaml_error(path, exc) from None
    except RecursionError:              # a structure that even the bounds above let through
        raise TextFileError(path, "nested too deeply") from None
    finally:
        loader.dispose()


def _reader_error(path: str, text: str, exc: yaml.reader.ReaderError) -> TextFileError:
    line = text.count("\n", 0, exc.position) + 1
    col = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
    char = exc.character if isinstance(exc.character, str) else chr(exc.character or 0)
    return TextFileError(path, "not valid YAML", line=line, col=col,
                         detail=f"the character U+{ord(char):04X} is not allowed")


def _yaml_error(path: str, exc: yaml.YAMLError) -> TextFileError:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    if isinstance(exc, _Refused):
        problem, detail = exc.problem, ""
    else:
        problem, detail = "not valid YAML", getattr(exc, "problem", None) or str(exc)
    if mark is None:
        return TextFileError(path, problem, detail=detail)  # type: ignore[arg-type]  # a _Refused has its problem
    return TextFileError(path, problem, line=mark.line + 1, col=mark.column + 1, detail=detail)  # type: ignore[arg-type]


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


def _check_aliases(root: yaml.Node) -> None:
    """`_Refused` when an alias refers to a node that contains it, or when the document
    with every alias expanded has more than MAX_YAML_NODES nodes (iterative)."""
    size: dict[int, int] = {}
    on_path: set[int] = set()
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            on_path.discard(key)
            size[key] = 1 + sum(size[id(c)] for c in _children(node))
            if size[key] > MAX_YAML_NODES:
                raise _Refused(f"aliases expand the document to more than {MAX_YAML_NODES} nodes",
                               node.start_mark)
            continue
        if key in size:
            continue
        if key in on_path:
            raise _Refused("an alias refers to the node that contains it", node.start_mark)
        on_path.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in _children(node) if id(c) not in size)


# --- JSON -----------------------------------------------------------------------------------

class _BadNumber(ValueError):
    pass


def _int(text: str) -> int:
    if len(text.lstrip("-")) > MAX_DIGITS:
        raise _BadNumber(f"a number of {len(text.lstrip('-'))} digits; at most {MAX_DIGITS} are read")
    return int(text)


def _constant(text: str) -> NoReturn:
    raise _BadNumber(f"{text} is not a JSON number")


def load_json(path: str | os.PathLike[str], limit: int | None = MAX_TEXT_BYTES) -> Any:
    """The JSON document in the file at `path` (at most `limit` bytes; None: any size);
    every problem is a `FileError` naming the file."""
    path = str(path)
    return loads_json(read_text(path, limit), path)


def loads_json(text: str, path: str) -> Any:
    """The JSON document `text` read from `path` (see `load_json`)."""
    try:
        return json.loads(text, parse_int=_int, parse_constant=_constant)
    except json.JSONDecodeError as exc:
        raise FileError(path, f"not JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except _BadNumber as exc:
        raise FileError(path, f"not JSON the reader accepts: {exc}") from None
    except RecursionError:
        raise FileError(path, "not JSON the reader accepts: nested too deeply") from None
    except ValueError as exc:           # a float literal Python refuses, and the like
        raise FileError(path, f"not JSON the reader accepts: {_short(str(exc))}") from None
