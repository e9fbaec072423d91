"""The compact automaton file (``<robot>.automaton.npz``): the automaton as columns.

The same automaton as the JSON file (docs/automaton.md, "The automaton file"), stored column by
column in NumPy's ``.npz`` layout (a zip archive of ``.npy`` arrays, deflated), so that
``numpy.load`` opens it and a reader never builds one Python object per state:

- ``header``: UTF-8 JSON (a uint8 array) holding every top-level key of the JSON form
  except ``states`` and ``initial`` (so ``format``, ``robot``, ``spec``, ``inputs``, ...,
  ``assumptions`` and any other key, e.g. ``semantics``), plus ``container``
  (``"mrs-columns/1"``), ``state_count`` and ``columns``, the list of per-state columns;
- ``initial``: the initial state ids;
- ``state.<field>``: one array per per-state field, row k for state k; ``columns`` lists
  each as ``{"field", "encoding"}`` (plus ``"names"``, the top-level key it refers to):
  ``bits`` (a ``{name: bool}`` object over the names of the top-level list ``names``,
  bit i of row k in byte i // 8, ``bitorder="little"``), ``name`` (an index into that
  list, -1 for null), ``int``, ``bool``. Any further per-state field maps to a column the
  same way (`Column`), so new fields need no new format;
- ``successors.count`` (per state) and ``successors.delta``: each state's successor ids
  in ascending order, stored as the first id then the differences (small numbers, which
  deflate well). State ids are the row numbers 0, 1, 2, ...

`AutomatonColumns` is the in-memory form: the strategy builds it from its arrays
(`strategy.explicit.automaton_columns`), `write_compact` writes it, `read_compact` reads
and checks it, and ``to_dict()`` gives the JSON form's dict. genbuf_8's 236,012-state
strategy: docs/automaton.md, "The automaton file".
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from typing import Any, NoReturn

import numpy as np

from .errors import FileError

Fail = Callable[[str], NoReturn]

CONTAINER = "mrs-columns/1"
ENCODINGS = ("bits", "name", "int", "bool")
# zlib level: 1 writes several times faster than the default 6 for a few percent more bytes
COMPRESSLEVEL = 1


class Column:
    """One per-state field: `encoding` (one of `ENCODINGS`), `values` (a numpy array, row k
    for state k; bool matrix states x names for ``bits``), `names` (the top-level key
    whose list it refers to, for ``bits`` and ``name``)."""

    __slots__ = ("encoding", "values", "names")

    def __init__(self, encoding: str, values: np.ndarray, names: str | None = None) -> None:
        if encoding not in ENCODINGS:
            raise ValueError(f"unknown column encoding `{encoding}`; the encodings are "
                             + ", ".join(ENCODINGS))
        self.encoding = encoding
        self.values = values
        self.names = names


class AutomatonColumns:
    """An automaton as arrays: `header` (top-level keys but ``states`` and ``initial``),
    `initial` (ids), `columns` ({field: Column}, in the order of a state's keys),
    `succ_ptr`/`succ` (CSR successor lists, each sorted)."""

    def __init__(self, header: dict[str, Any], initial: Any, columns: dict[str, Column], succ_ptr: Any,
                 succ: Any) -> None:
        self.header = header
        self.initial = np.asarray(initial, dtype=np.int64)
        self.columns = columns
        self.succ_ptr = np.asarray(succ_ptr, dtype=np.int64)
        self.succ = np.asarray(succ, dtype=np.int64)

    def __len__(self) -> int:
        return len(self.succ_ptr) - 1

    def to_dict(self) -> dict[str, Any]:
        """The automaton dict of the JSON form (one dict per state)."""
        n = len(self)
        fields = {name: _field_values(self.header, col, n) for name, col in self.columns.items()}
        ptr, succ = self.succ_ptr.tolist(), self.succ.tolist()
        states: list[Any] = [None] * n
        shared = [(name, table, rows) for name, (table, rows) in fields.items() if rows is not None]
        plain = [(name, table) for name, (table, rows) in fields.items() if rows is None]
        for k in range(n):
            state: dict[str, Any] = {"id": k}
            for name, table, rows in shared:
                value = table[rows[k]]
                state[name] = value.copy() if isinstance(value, dict) else value
            for name, table in plain:
                state[name] = table[k]
            state["successors"] = succ[ptr[k]:ptr[k + 1]]
            states[k] = state
        out = dict(self.header)
        out["initial"] = self.initial.tolist()
        out["states"] = states
        return out


def _field_values(header: dict[str, Any], col: Column, n: int) -> tuple[list[Any], list[int] | None]:
    """(table, rows): state k's value is ``table[rows[k]]`` (or ``table[k]`` when rows is None)."""
    if col.encoding == "bits":
        names = header[col.names]  # type: ignore[index]  # a bits column names its list
        if not names:
            return [{}], [0] * n
        packed = np.ascontiguousarray(np.packbits(col.values, axis=1))
        keys = packed.view(np.dtype((np.void, packed.shape[1]))).ravel()
        _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
        return [dict(zip(names, row)) for row in col.values[first].tolist()], inverse.ravel().tolist()
    if col.encoding == "name":
        names = list(header[col.names]) + [None]  # type: ignore[index]  # -1 picks None
        return names, col.values.tolist()
    if col.encoding == "bool":
        return col.values.astype(bool).tolist(), None
    return col.values.astype(np.int64).tolist(), None


def columns_from_dict(automaton: dict[str, Any]) -> AutomatonColumns:
    """The `AutomatonColumns` of an automaton dict (every per-state field becomes a column)."""
    states = automaton["states"]
    header = {k: v for k, v in automaton.items() if k not in ("states", "initial")}
    columns: dict[str, Column] = {}
    for field in [k for k in (states[0] if states else {}) if k not in ("id", "successors")]:
        values = [s[field] for s in states]
        columns[field] = _column_of(field, values, header)
    counts = np.array([len(s["successors"]) for s in states], dtype=np.int64)
    ptr = np.zeros(len(states) + 1, dtype=np.int64)
    np.cumsum(counts, out=ptr[1:])
    succ = np.array([t for s in states for t in sorted(s["successors"])], dtype=np.int64)
    return AutomatonColumns(header, automaton["initial"], columns, ptr, succ)


def _column_of(field: str, values: list[Any], header: dict[str, Any]) -> Column:
    if field in ("inputs", "outputs"):
        names = header[field]
        return Column("bits", np.array([[v[n] for n in names] for v in values], dtype=bool)
                      .reshape(len(values), len(names)), field)
    if all(isinstance(v, bool) for v in values):
        return Column("bool", np.array(values, dtype=bool))
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return Column("int", np.array(values, dtype=np.int64))
    if all(v is None or isinstance(v, str) for v in values):
        names = header.get("regions", [])
        index = {r: i for i, r in enumerate(names)}
        return Column("name", np.array([index.get(v, -1) if v is not None else -1 for v in values],
                                       dtype=np.int64), "regions")
    raise ValueError(f"per-state field `{field}` has values that no column encoding holds")


# --- writing --------------------------------------------------------------------------------------

def write_compact(data: AutomatonColumns | dict[str, Any], path: str) -> None:
    """Write `data` (an `AutomatonColumns`, or an automaton dict) to `path`, atomically."""
    if not isinstance(data, AutomatonColumns):
        data = columns_from_dict(data)
    n = len(data)
    header = dict(data.header)
    header.update({"container": CONTAINER, "state_count": n, "transitions": int(len(data.succ)),
                   "columns": [_column_entry(f, c) for f, c in data.columns.items()]})
    arrays = {"header": np.frombuffer(json.dumps(header).encode("utf-8"), dtype=np.uint8),
              "initial": _smallest(data.initial)}
    for field, col in data.columns.items():
        values = col.values
        if col.encoding == "bits":
            values = np.packbits(values.astype(bool).reshape(n, -1), axis=1, bitorder="little")
        elif col.encoding == "bool":
            values = values.astype(np.uint8)
        arrays[f"state.{field}"] = _smallest(values) if col.encoding in ("int", "name") else values
    counts = np.diff(data.succ_ptr)
    arrays["successors.count"] = _smallest(counts)
    arrays["successors.delta"] = _smallest(_deltas(data.succ, data.succ_ptr))
    import zipfile
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED, compresslevel=COMPRESSLEVEL) as zf:
            for name, arr in arrays.items():
                with zf.open(name + ".npy", "w", force_zip64=True) as f:
                    np.lib.format.write_array(f, np.ascontiguousarray(arr), allow_pickle=False)
        os.replace(tmp, path)
    except OSError as exc:
        raise FileError(path, f"cannot write the automaton: {exc.strerror or exc}") from None


def _column_entry(field: str, col: Column) -> dict[str, Any]:
    entry: dict[str, Any] = {"field": field, "encoding": col.encoding}
    if col.names is not None:
        entry["names"] = col.names
    return entry


def _deltas(succ: np.ndarray, ptr: np.ndarray) -> np.ndarray:
    """Each row's first id, then the differences to the previous id (rows sorted)."""
    out = np.diff(succ, prepend=0)
    starts = ptr[:-1][np.diff(ptr) > 0]
    out[starts] = succ[starts]
    return out


def _undeltas(delta: np.ndarray, ptr: np.ndarray) -> np.ndarray:
    """The inverse of `_deltas`."""
    total = np.cumsum(delta, dtype=np.int64)
    counts = np.diff(ptr)
    before = np.where(ptr[:-1] > 0, total[np.maximum(ptr[:-1] - 1, 0)], 0) if len(total) else ptr[:-1]
    return total - np.repeat(before, counts)


def _smallest(values: Any) -> np.ndarray:
    """`values` (integers) in the narrowest signed or unsigned dtype that holds them."""
    values = np.asarray(values)
    if values.size == 0:
        return values.astype(np.uint8)
    lo, hi = int(values.min()), int(values.max())
    for dtype in (np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32, np.int64):
        info = np.iinfo(dtype)
        if info.min <= lo and hi <= info.max:
            return values.astype(dtype)
    return values


# --- reading ---------------------------------------------------------------------------------------

def read_compact(path: str | os.PathLike[str]) -> AutomatonColumns:
    """The `AutomatonColumns` of the compact file at `path`, checked (`FileError` otherwise)."""
    path = os.fspath(path)
    arrays = _load_arrays(path)

    def fail(problem: str) -> NoReturn:
        raise FileError(path, problem)

    if "header" not in arrays:
        fail("not a compact automaton (no `header` array)")
    try:
        header = json.loads(arrays["header"].tobytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        fail(f"the header is not JSON ({exc})")
    if not isinstance(header, dict) or header.get("container") != CONTAINER:
        fail(f"the header does not name the container {CONTAINER!r}")
    n = header.get("state_count")
    if not isinstance(n, int) or n < 0:
        fail("`state_count` must be a non-negative integer")
    ptr, succ = _successors(arrays, n, fail)
    columns: dict[str, Column] = {}
    for entry in header.get("columns", []):
        field, col = _read_column(arrays, entry, header, n, fail)
        columns[field] = col
    initial = arrays.get("initial")
    if initial is None or initial.ndim != 1 or (len(initial) and (initial.min() < 0 or initial.max() >= n)):
        fail("`initial` lists an id that is not a state")
    for key in ("container", "state_count", "transitions", "columns"):
        header.pop(key, None)
    return AutomatonColumns(header, initial.astype(np.int64), columns, ptr, succ)


def _load_arrays(path: str) -> dict[str, np.ndarray]:
    import zipfile
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {name: npz[name] for name in npz.files}
    except FileNotFoundError:
        raise FileError(path, "no such file") from None
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise FileError(path, f"not a compact automaton (.npz): {exc}") from None
    odd = sorted(name for name, value in arrays.items() if not isinstance(value, np.ndarray))
    if odd:
        raise FileError(path, f"not a compact automaton (.npz): {', '.join(odd)} not .npy arrays")
    return arrays


def _successors(arrays: dict[str, np.ndarray], n: int, fail: Fail) -> tuple[np.ndarray, np.ndarray]:
    counts, delta = arrays.get("successors.count"), arrays.get("successors.delta")
    if counts is None or delta is None or counts.ndim != 1 or delta.ndim != 1 or len(counts) != n:
        fail("`successors.count` must have one entry per state, and `successors.delta` must exist")
    if len(counts) and counts.min() < 0:
        fail("a successor count is negative")
    ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=ptr[1:])
    if ptr[-1] != len(delta):
        fail(f"the successor counts add up to {ptr[-1]}, but {len(delta)} successors are stored")
    succ = _undeltas(delta.astype(np.int64), ptr)
    if len(succ) and (succ.min() < 0 or succ.max() >= n):
        fail("successors must be state ids")
    return ptr, succ


def _read_column(arrays: dict[str, np.ndarray], entry: dict[str, Any], header: dict[str, Any], n: int,
                 fail: Fail) -> tuple[str, Column]:
    field, encoding = entry.get("field"), entry.get("encoding")
    if not isinstance(field, str) or encoding not in ENCODINGS:
        fail(f"column {entry!r}: needs a `field` and an `encoding` among {', '.join(ENCODINGS)}")
    values = arrays.get(f"state.{field}")
    if values is None or len(values) != n:
        fail(f"column `{field}` must have one row per state")
    names: Any = entry.get("names")      # JSON: checked below
    if encoding in ("bits", "name") and not isinstance(header.get(names), list):
        fail(f"column `{field}` refers to `{names}`, which is not a top-level list")
    if encoding == "bits":
        width = len(header[names])
        if values.ndim != 2 or values.shape[1] != (width + 7) // 8:
            fail(f"column `{field}` must hold {width} bits per state")
        values = np.unpackbits(values, axis=1, count=width, bitorder="little").astype(bool)
    elif encoding == "name":
        if len(values) and (values.min() < -1 or values.max() >= len(header[names])):
            fail(f"column `{field}` holds an index that is not one of `{names}`")
    elif encoding == "bool":
        values = values.astype(bool)
    return field, Column(encoding, values, names)

