"""The errors of mrs_synthesis, each holding where it happened.

Two kinds of user errors:

- `SpecError`: a mistake at a position of a specification (`.mrs`, TLSF, slugsin).
  `str()` is ``path:line:col: error: message`` followed by the source line and a caret, as
  compilers print it. Several are collected into one `SpecErrors` before raising, so a user
  sees every mistake of a file at once.
- `FileError`: a file that is missing or malformed as a whole (a map, a regions file, an
  automaton): one line naming the file and the problem.

Both derive from `MrsError`; a CLI catches `MrsError` at its top, prints it and exits 2.
Any other exception is a bug (or a bound a reader missed): a CLI prints `internal_error`'s
one line for it and exits 2 too, never a traceback (unless MRS_DEBUG is set).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from typing import Self


class SourceSpan:
    """A range of a source file: 1-based line and column of its start (and end).

    ``end_line``/``end_col`` are inclusive-exclusive like lark's (``end_col`` is one past
    the last character); they may be None when only the start is known.
    """

    __slots__ = ("path", "line", "col", "end_line", "end_col")

    def __init__(self, path: object, line: int, col: int, end_line: int | None = None,
                 end_col: int | None = None) -> None:
        self.path = str(path) if path is not None else "<string>"
        self.line = line
        self.col = col
        self.end_line = end_line
        self.end_col = end_col

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.col}"

    def __repr__(self) -> str:
        return f"SourceSpan({self.path!r}, {self.line}, {self.col}, {self.end_line}, {self.end_col})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SourceSpan) and (
            (self.path, self.line, self.col, self.end_line, self.end_col)
            == (other.path, other.line, other.col, other.end_line, other.end_col))

    def __hash__(self) -> int:
        return hash((self.path, self.line, self.col))

    def to_json(self) -> str:
        """The ``path:line:col`` form used in automaton files and reports."""
        return str(self)


class Source:
    """The text of a source file, so errors can quote the offending line."""

    def __init__(self, text: str, path: str | os.PathLike[str] = "<string>") -> None:
        self.text = text
        self.path = str(path)
        # lines end at "\n" only, as the parsers count them (str.splitlines also ends a
        # line at \x0b, \x1c, \x85, \u2028, ...: the quoted line would not be the one named)
        self._lines = [line[:-1] if line.endswith("\r") else line for line in text.split("\n")]
        if self._lines and self._lines[-1] == "" and text.endswith("\n"):
            self._lines.pop()

    @classmethod
    def read(cls, path: str | os.PathLike[str]) -> Self:
        """Read a source file (a regular file of at most `limits.MAX_TEXT_BYTES`); a missing,
        unreadable or too large file is a `FileError`."""
        from .limits import MAX_TEXT_BYTES
        try:
            if os.path.exists(path) and not os.path.isfile(path):
                raise FileError(path, "not a regular file")
            if os.path.getsize(path) > MAX_TEXT_BYTES:
                raise FileError(path, f"the file has {os.path.getsize(path)} bytes; at most "
                                f"{MAX_TEXT_BYTES} are read")
            with open(path, encoding="utf-8") as f:
                return cls(f.read(), path)
        except FileNotFoundError:
            raise FileError(path, "no such file") from None
        except UnicodeDecodeError as exc:
            raise FileError(path, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
        except OSError as exc:
            raise FileError(path, exc.strerror or str(exc)) from None

    def line(self, number: int) -> str:
        """The text of 1-based line `number`, or '' when out of range."""
        if 1 <= number <= len(self._lines):
            return self._lines[number - 1]
        return ""

    def text_at(self, span: SourceSpan | None) -> str:
        """The text `span` covers (lines joined with newlines); '' without an end."""
        if span is None or span.end_line is None or span.end_col is None:
            return ""
        if span.line == span.end_line:
            return self.line(span.line)[span.col - 1:span.end_col - 1]
        parts = [self.line(span.line)[span.col - 1:]]
        parts += [self.line(n) for n in range(span.line + 1, span.end_line)]
        parts.append(self.line(span.end_line)[:span.end_col - 1])
        return "\n".join(parts)

    def span(self, line: int, col: int, end_line: int | None = None,
             end_col: int | None = None) -> SourceSpan:
        return SourceSpan(self.path, line, col, end_line, end_col)

    def end_span(self) -> SourceSpan:
        """The position just after the last character (where an unexpected EOF is)."""
        if not self._lines:
            return SourceSpan(self.path, 1, 1)
        last = len(self._lines)
        if self.text.endswith("\n"):
            return SourceSpan(self.path, last, len(self._lines[-1]) + 1)
        return SourceSpan(self.path, last, len(self._lines[-1]) + 1)


QUOTE_WIDTH = 160       # characters of a long source line quoted around the caret
MAX_SHOWN = 50          # errors of one file shown in its text


class MrsError(Exception):
    """Base of every error a user of mrs_synthesis can cause."""


class SpecError(MrsError):
    """A mistake at a position of a specification.

    `source_line` is the text of the offending line (for the caret display); pass the
    `Source` to `at()` to fill it in.
    """

    def __init__(self, message: str, span: SourceSpan | None = None,
                 source_line: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.span = span
        self.source_line = source_line

    @classmethod
    def at(cls, source: Source, span: SourceSpan | None, message: str) -> Self:
        """An error at `span` of `source` (a `Source`), quoting its line."""
        line = source.line(span.line) if span is not None else None
        return cls(message, span, line)

    def __str__(self) -> str:
        if self.span is None:
            return f"error: {self.message}"
        head = f"{self.span}: error: {self.message}"
        if not self.source_line:
            return head
        line = self.source_line.rstrip("\n")
        col = self.span.col
        width = 1
        if self.span.end_line == self.span.line and self.span.end_col:
            width = max(1, self.span.end_col - self.span.col)
        if len(line) > QUOTE_WIDTH:        # a window of the line around the caret
            start = max(0, col - 1 - QUOTE_WIDTH // 2)
            cut = line[start:start + QUOTE_WIDTH]
            line = ("..." if start else "") + cut + ("..." if start + QUOTE_WIDTH < len(line) else "")
            col = col - start + (3 if start else 0)
        line = "".join(c if c.isprintable() else "?" for c in line.expandtabs(1))
        width = min(width, max(1, len(line) - col + 1))
        caret = " " * (col - 1) + "^" + "~" * (width - 1)
        return f"{head}\n    {line}\n    {caret}"


class SpecErrors(MrsError):
    """Every error found in one specification, reported together, in source order; its text
    shows the first MAX_SHOWN of them (a mangled file can have thousands)."""

    def __init__(self, errors: Iterable[SpecError]) -> None:
        errors = sorted(errors, key=_error_order)
        self.errors = errors
        super().__init__(str(self))

    def __str__(self) -> str:
        shown = [str(e) for e in self.errors[:MAX_SHOWN]]
        if len(self.errors) > MAX_SHOWN:
            shown.append(f"(and {len(self.errors) - MAX_SHOWN} more errors)")
        return "\n".join(shown)

    def __iter__(self) -> Iterator[SpecError]:
        return iter(self.errors)

    def __len__(self) -> int:
        return len(self.errors)


def _error_order(error: SpecError) -> tuple[str, int, int]:
    span = error.span
    if span is None:
        return ("", 0, 0)
    return (span.path, span.line, span.col)


def did_you_mean(name: object, candidates: Iterable[object], quote: str = "`", prefix: str = "") -> str:
    """`` (did you mean `X`?)`` for the candidate closest to `name` (difflib, or the same
    name in another case), else ''. `quote` is the quote mark of the message."""
    import difflib
    candidates = [c for c in candidates if isinstance(c, str)]
    if not isinstance(name, str) or not candidates:
        return ""
    close = difflib.get_close_matches(name, candidates, n=1, cutoff=0.6)
    if not close:
        low = {c.lower(): c for c in candidates}
        close = [low[name.lower()]] if name.lower() in low else []
    return f" (did you mean {quote}{prefix}{close[0]}{quote}?)" if close else ""


def error_count_line(exc: BaseException) -> str | None:
    """The line that follows several errors of one file on a terminal (as compilers end
    their output): ``t.mrs: 4 errors``; None for an error that is not a list."""
    errors = getattr(exc, "errors", None)
    if not errors:
        return None
    first = errors[0]
    path = first.span.path if getattr(first, "span", None) is not None else getattr(first, "path", None)
    n = len(errors)
    return f"{printable(path) if path else 'error'}: {n} error{'s' if n != 1 else ''}"


def report(exc: BaseException) -> str:
    """The text a command prints for the `MrsError` `exc`: its errors, then the count line
    when there are several or they are a specification's."""
    text = str(exc)
    if not (": error: " in text or text.startswith("error: ")):
        text = f"error: {text}"
    count = error_count_line(exc)
    return text + ("\n" + count if count else "")


def printable(text: object) -> str:
    """`text` (a path, a name) with every non-printable character escaped (``\\x1c``), so a
    message stays one line that shows what the file system holds."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


class FileError(MrsError):
    """A file that is missing or malformed as a whole: one line, ``path: error: problem``."""

    def __init__(self, path: object, problem: str) -> None:
        super().__init__(f"{printable(path)}: error: {problem}")
        self.path = str(path)
        self.problem = problem


class ErrorCollector:
    """Collects `SpecError`s of one source; `raise_if_any()` raises them as `SpecErrors`."""

    def __init__(self, source: Source) -> None:
        self.source = source
        self.errors: list[SpecError] = []

    def add(self, span: SourceSpan | None, message: str) -> None:
        self.errors.append(SpecError.at(self.source, span, message))

    def extend(self, errors: Iterable[SpecError]) -> None:
        self.errors.extend(errors)

    def raise_if_any(self) -> None:
        if self.errors:
            raise SpecErrors(self.errors)

    def __bool__(self) -> bool:
        return bool(self.errors)


def internal_error(exc: BaseException, context: str) -> str:
    """One line for an exception that is not an `MrsError`, for a CLI's top boundary:
    ``error: internal error while CONTEXT: Type: message``; with the environment variable
    MRS_DEBUG set, the traceback follows."""
    text = " ".join(str(exc).split())
    if len(text) > 200:
        text = text[:197] + "..."
    line = f"error: internal error while {context}: {type(exc).__name__}" + (f": {text}" if text else "")
    if os.environ.get("MRS_DEBUG"):
        import traceback  # only then: it costs every command's start-up otherwise
        return line + "\n" + "".join(traceback.format_exception(exc)).rstrip()
    return line + " (set MRS_DEBUG=1 for the traceback)"
