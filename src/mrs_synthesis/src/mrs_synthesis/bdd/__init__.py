"""BDD managers for the solver: the backend choice and the few operations it needs.

Two backends of `dd` (tulip-control/dd): ``cudd`` (`dd.cudd`, CUDD in C, the default) and
``autoref`` (`dd.autoref`, pure Python, the fallback when the compiled module is missing).
`Backend` is the one interface to them: ``Backend(name)`` builds the subclass of that
backend (`CuddBackend`, `AutorefBackend`), which wraps a manager with the operations the
fixpoints use, so that the solver does not care which one runs: the relational product
`and_exists`, its dual `or_forall`, renaming between current and next copies of variables
(`swap`), and the variable order (`couple`, `reordering`, `reorder`).

`encoding.encode(game)` turns a `Game` into BDDs over such a manager.

`dd` is imported through `import_dd`, without networkx: `dd._utils` imports networkx when
it is installed (only `dd.bdd.to_nx` uses it), which costs 0.1-0.2 s of every run's
start-up, more than the rest of a small game's synthesis.
"""

from __future__ import annotations

import importlib
import sys
import warnings
from collections.abc import Iterable, Mapping, Sequence
from types import ModuleType
from typing import Any

from ..errors import MrsError

# A BDD node of a backend's manager (dd.cudd.Function, dd.autoref.Function) and a manager:
# dd has no type information, so both are Any to mypy.
Bdd = Any
Manager = Any

BACKENDS = ("cudd", "autoref")

# CUDD settings (measured on ../shared/bench/gr1 beside slugs; README, Benchmarks):
# - the memory estimate is 256 MiB instead of dd's 1 GiB: CUDD's set-up takes time in
#   proportion to it (60-70 ms for 1 GiB, 15-20 ms for 256 MiB, on this machine); the
#   unique table's "loose up to" bound, which 1 GiB would give, is set explicitly, so
#   the table still grows as fast up to 6.7 million nodes;
# - the computed table starts at 2^16 slots instead of dd's 2^18: allocating and clearing
#   2^18 slots costs 16-20 ms of every run, more than a small game's whole synthesis, and
#   CUDD grows the table by itself while it pays;
# - MIN_HIT: the hit rate [%] above which CUDD grows that table, slugs' 1 instead of
#   CUDD's 30, so mid-size games get the large table early;
# - MAX_GROWTH: how much a BDD may grow while sifting moves one variable (group), 1.1
#   instead of CUDD's 1.2: reordering was most of the time of mid-size games (genbuf_8,
#   factory 5x3 and 7x3), and with the tighter bound it is about half as long and finds
#   orders as good.
CUDD_MEMORY = 2 ** 28
CUDD_LOOSE_UP_TO = 6_710_886
CUDD_INITIAL_CACHE = 2 ** 16
CUDD_MIN_HIT = 1
CUDD_MAX_GROWTH = 1.1


def import_dd(name: str) -> ModuleType:
    """The module `dd.<name>` (``cudd``, ``autoref``), imported without loading networkx.

    While `dd` is first imported, ``sys.modules["networkx"]`` is None, so `dd._utils`'s
    optional ``import networkx`` fails as if it were not installed; the entry is removed
    afterwards, so later imports of networkx (by other code) work as usual. Only dd's
    conversion to networkx graphs, which nothing here uses, is lost.
    """
    if "dd._utils" in sys.modules or "networkx" in sys.modules:
        return importlib.import_module(f"dd.{name}")
    # None in sys.modules makes the import fail (documented: the import system, "The module
    # cache"), which typeshed's dict[str, ModuleType] does not express
    sys.modules["networkx"] = None  # type: ignore[assignment]
    try:
        return importlib.import_module(f"dd.{name}")
    finally:
        if sys.modules.get("networkx", 0) is None:
            del sys.modules["networkx"]


def default_backend() -> str:
    """``cudd`` when `dd.cudd` imports, else ``autoref``."""
    try:
        import_dd("cudd")
    except ImportError:
        return "autoref"
    return "cudd"


class Backend:
    """A `dd` manager with the solver's operations: the interface every backend implements.

    ``Backend(name, reordering)`` returns an instance of the subclass for `name`
    (`CuddBackend`, `AutorefBackend`; None picks `default_backend`), so the choice is made
    once, here, and no operation asks which backend it runs on. `reordering` enables
    dynamic variable reordering (group sifting, CUDD only) from the start; the encoder
    turns it on and off as it pays (see `encoding`). Everything goes through `dd`'s public
    API: the methods of `dd._abc.BDD` and `Function`, and `dd.cudd`'s module functions.

    The defaults below are the generic formulations over `dd._abc.BDD`; a subclass
    overrides what its library does better.
    """

    name: str = ""
    # True when `minterms.node_table` can walk this backend's DAG: `int(u)` carries the
    # complement bit of the edge in bit 0 (dd.cudd's node ids are CUDD's tagged pointers);
    # otherwise minterms are enumerated with `pick_iter`
    tagged_dag = False

    def __new__(cls, name: str | None = None, reordering: bool = True) -> Backend:
        chosen: type[Backend] = cls
        if cls is Backend:
            name = name or default_backend()
            if name not in _CLASSES:
                raise MrsError(f"unknown BDD backend `{name}`; the backends are {', '.join(BACKENDS)}")
            chosen = _CLASSES[name]
        return super().__new__(chosen)

    def __init__(self, name: str | None = None, reordering: bool = True) -> None:
        if name is not None and name != self.name:
            raise AssertionError(f"{type(self).__name__} built for backend `{name}`")
        self.bdd = self._manager(reordering)
        self.true = self.bdd.true
        self.false = self.bdd.false

    def _manager(self, reordering: bool) -> Manager:
        """A new `dd` BDD manager of this backend, configured."""
        raise NotImplementedError

    # --- the operations the fixpoints use ------------------------------------------------

    def and_exists(self, u: Bdd, v: Bdd, qvars: Iterable[str]) -> Bdd:
        """``exists qvars. u & v`` (the relational product)."""
        return self.bdd.exist(qvars, u & v)

    def or_forall(self, u: Bdd, v: Bdd, qvars: Iterable[str]) -> Bdd:
        """``forall qvars. u | v``."""
        return self.bdd.forall(qvars, u | v)

    def exist(self, qvars: Iterable[str], u: Bdd) -> Bdd:
        return self.bdd.exist(qvars, u)

    def forall(self, qvars: Iterable[str], u: Bdd) -> Bdd:
        return self.bdd.forall(qvars, u)

    def swap(self, u: Bdd, pairs: Mapping[str, str]) -> Bdd:
        """`u` with each pair of variables of the dict `pairs` (a -> b) exchanged.

        A simultaneous renaming by `let` (CUDD: `Cudd_bddVectorCompose`). dd's private
        `_swap` (`Cudd_bddSwapVariables`) was measured against it on genbuf_8, genbuf_16
        and AMBA synt15_10 (2026-12-23): the runs do the same work (same node counts,
        reorderings and strategy files), the renamings take 0.05-0.3 s of CPU time per run
        either way, and renaming every iterate of a solved game 5-35 ms either way.
        """
        if not pairs:
            return u
        both = dict(pairs)
        both.update({b: a for a, b in pairs.items()})
        return self.bdd.let(both, u)

    def cofactor(self, u: Bdd, values: Mapping[str, bool]) -> Bdd:
        """`u` with the variables of `values` (name -> bool) fixed."""
        return self.bdd.let(values, u)

    # --- variable order -----------------------------------------------------------------

    def couple(self, names: Sequence[str]) -> None:
        """Keep each variable of `names` next to the one declared after it (``v``, ``v'``)
        while reordering; no-op where the backend does not reorder."""

    def reordering(self, on: bool) -> bool:
        """Turn dynamic reordering on or off; returns the old setting (False where the
        backend does not reorder)."""
        return False

    def reorder(self) -> None:
        """One round of group sifting now (no-op where the backend does not reorder)."""

    # --- housekeeping -------------------------------------------------------------------

    def node_count(self, nodes: Iterable[Bdd | None]) -> int:
        """The number of BDD nodes shared by `nodes` (a list of functions; None skipped),
        the constant included."""
        seen: set[int] = set()
        stack = [u for u in nodes if u is not None]
        while stack:
            u = stack.pop()
            if u.negated:
                u = ~u
            key = int(u)
            if key in seen:
                continue
            seen.add(key)
            if u.var is not None:
                stack.append(u.low)
                stack.append(u.high)
        return len(seen)

    def statistics(self) -> dict[str, Any]:
        return {"nodes": len(self.bdd)}


class CuddBackend(Backend):
    """CUDD through `dd.cudd`: relational products, group sifting, shared node counts in C."""

    name = "cudd"
    tagged_dag = True

    def _manager(self, reordering: bool) -> Manager:
        try:
            self._cudd = import_dd("cudd")
        except ImportError:
            raise MrsError("the BDD backend `cudd` is not available (dd.cudd does not import); "
                           "use --backend autoref") from None
        bdd = self._cudd.BDD(memory_estimate=CUDD_MEMORY, initial_cache_size=CUDD_INITIAL_CACHE)
        bdd.configure(reordering=reordering, loose_up_to=CUDD_LOOSE_UP_TO, min_hit=CUDD_MIN_HIT,
                      max_growth=CUDD_MAX_GROWTH)
        return bdd

    def and_exists(self, u: Bdd, v: Bdd, qvars: Iterable[str]) -> Bdd:
        return self._cudd.and_exists(u, v, qvars)

    def or_forall(self, u: Bdd, v: Bdd, qvars: Iterable[str]) -> Bdd:
        return self._cudd.or_forall(u, v, qvars)

    def couple(self, names: Sequence[str]) -> None:
        if len(self.bdd.vars) > 0:
            for name in names:
                self.bdd.group({name: 2})

    def reordering(self, on: bool) -> bool:
        return self.bdd.configure(reordering=on)["reordering"]

    def reorder(self) -> None:
        self._cudd.reorder(self.bdd)

    def node_count(self, nodes: Iterable[Bdd | None]) -> int:
        roots = [u for u in nodes if u is not None]
        return self._cudd.count_nodes(roots) if roots else 0

    def statistics(self) -> dict[str, Any]:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")     # dd's note that `mem` is now in bytes
            s = self.bdd.statistics()
        return {"nodes": s.get("n_nodes"), "peak_nodes": s.get("peak_live_nodes"),
                "reorderings": s.get("n_reorderings"), "reordering_s": s.get("reordering_time"),
                "memory_bytes": s.get("mem")}


class AutorefBackend(Backend):
    """dd's pure-Python BDDs (`dd.autoref`), without dynamic reordering; every operation
    is the generic one of `Backend`."""

    name = "autoref"

    def _manager(self, reordering: bool) -> Manager:
        bdd = import_dd("autoref").BDD()
        bdd.configure(reordering=False)
        return bdd


_CLASSES: dict[str, type[Backend]] = {cls.name: cls for cls in (CuddBackend, AutorefBackend)}
