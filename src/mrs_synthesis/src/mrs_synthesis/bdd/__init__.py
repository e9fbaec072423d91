"""BDD managers for the solver: the backend choice and the few operations it needs.

Two backends of `dd` (tulip-control/dd): ``cudd`` (`dd.cudd`, CUDD in C, the default) and
``autoref`` (`dd.autoref`, pure Python, the fallback when the compiled module is missing).
`Backend` wraps a manager with the operations the fixpoints use, so that the solver does
not care which one runs: the relational product `and_exists`, its dual `or_forall`, and
renaming between current and next copies of variables (CUDD's `SwapVariables`).

`encoding.encode(game)` turns a `Game` into BDDs over such a manager.

`dd` is imported through `import_dd`, without networkx: `dd._utils` imports networkx when
it is installed (only `dd.bdd.to_nx` uses it), which costs 0.1-0.2 s of every run's
start-up, more than the rest of a small game's synthesis.
"""

import importlib
import sys
import warnings

from ..errors import MrsError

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


def import_dd(name):
    """The module `dd.<name>` (``cudd``, ``autoref``), imported without loading networkx.

    While `dd` is first imported, ``sys.modules["networkx"]`` is None, so `dd._utils`'s
    optional ``import networkx`` fails as if it were not installed; the entry is removed
    afterwards, so later imports of networkx (by other code) work as usual. Only dd's
    conversion to networkx graphs, which nothing here uses, is lost.
    """
    if "dd._utils" in sys.modules or "networkx" in sys.modules:
        return importlib.import_module(f"dd.{name}")
    sys.modules["networkx"] = None
    try:
        return importlib.import_module(f"dd.{name}")
    finally:
        if sys.modules.get("networkx", 0) is None:
            del sys.modules["networkx"]


def default_backend():
    """``cudd`` when `dd.cudd` imports, else ``autoref``."""
    try:
        import_dd("cudd")
    except ImportError:
        return "autoref"
    return "cudd"


class Backend:
    """A `dd` manager of backend `name` with the solver's operations.

    `reordering` enables dynamic variable reordering (group sifting, CUDD only) from the
    start; the encoder turns it on and off as it pays (see `encoding`).
    """

    def __init__(self, name=None, reordering=True):
        name = name or default_backend()
        if name not in BACKENDS:
            raise MrsError(f"unknown BDD backend `{name}`; the backends are {', '.join(BACKENDS)}")
        self.name = name
        if name == "cudd":
            try:
                cudd = import_dd("cudd")
            except ImportError:
                raise MrsError("the BDD backend `cudd` is not available (dd.cudd does not import); "
                               "use --backend autoref") from None
            self._mod = cudd
            self.bdd = cudd.BDD(memory_estimate=CUDD_MEMORY, initial_cache_size=CUDD_INITIAL_CACHE)
            self.bdd.configure(reordering=reordering, loose_up_to=CUDD_LOOSE_UP_TO, min_hit=CUDD_MIN_HIT,
                               max_growth=CUDD_MAX_GROWTH)
        else:
            autoref = import_dd("autoref")
            self._mod = autoref
            self.bdd = autoref.BDD()
            self.bdd.configure(reordering=False)
        self.true = self.bdd.true
        self.false = self.bdd.false

    # --- the operations the fixpoints use ------------------------------------------------

    def and_exists(self, u, v, qvars):
        """``exists qvars. u & v`` (the relational product)."""
        if self.name == "cudd":
            return self._mod.and_exists(u, v, qvars)
        return self.bdd.exist(qvars, u & v)

    def or_forall(self, u, v, qvars):
        """``forall qvars. u | v``."""
        if self.name == "cudd":
            return self._mod.or_forall(u, v, qvars)
        return self.bdd.forall(qvars, u | v)

    def exist(self, qvars, u):
        return self.bdd.exist(qvars, u)

    def forall(self, qvars, u):
        return self.bdd.forall(qvars, u)

    def swap(self, u, pairs):
        """`u` with each pair of variables of the dict `pairs` (a -> b) exchanged."""
        if self.name == "cudd":
            return self.bdd._swap(u, pairs)
        both = dict(pairs)
        both.update({b: a for a, b in pairs.items()})
        return self.bdd.let(both, u)

    def cofactor(self, u, values):
        """`u` with the variables of `values` (name -> bool) fixed."""
        return self.bdd.let(values, u)

    # --- housekeeping -------------------------------------------------------------------

    def reordering(self, on):
        """Turn dynamic reordering on or off (no-op for autoref); returns the old setting."""
        if self.name != "cudd":
            return False
        old = self.bdd.configure(reordering=on)["reordering"]
        return old

    def reorder(self):
        """One round of group sifting now (CUDD only)."""
        if self.name == "cudd":
            self._mod.reorder(self.bdd)

    def node_count(self, nodes):
        """The number of BDD nodes shared by `nodes` (a list of functions)."""
        nodes = [u for u in nodes if u is not None]
        if not nodes:
            return 0
        if self.name == "cudd":
            return self._mod.count_nodes(nodes)
        return len(self.bdd._bdd.descendants([u.node for u in nodes]))

    def statistics(self):
        if self.name == "cudd":
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")     # dd's note that `mem` is now in bytes
                s = self.bdd.statistics()
            return {"nodes": s.get("n_nodes"), "peak_nodes": s.get("peak_live_nodes"),
                    "reorderings": s.get("n_reorderings"), "reordering_s": s.get("reordering_time"),
                    "memory_bytes": s.get("mem")}
        return {"nodes": len(self.bdd)}
