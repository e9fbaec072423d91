"""The one backend interface (`mrs_synthesis.bdd.Backend`): the same checks run against
every backend, as dd's own tests do (tests/common.py)."""

import inspect

import pytest

from mrs_synthesis import bdd as bdd_module
from mrs_synthesis.bdd import BACKENDS, AutorefBackend, Backend, CuddBackend
from mrs_synthesis.errors import MrsError


def available():
    names = []
    for name in BACKENDS:
        try:
            bdd_module.import_dd(name)
        except ImportError:
            continue
        names.append(name)
    return names


@pytest.fixture(params=available())
def backend(request):
    backend = Backend(request.param)
    backend.bdd.declare("a", "a'", "b", "b'")
    backend.couple(["a", "b"])
    return backend


def test_the_name_picks_the_subclass():
    want = {"cudd": CuddBackend, "autoref": AutorefBackend}
    for name in available():
        got = Backend(name, reordering=False)
        assert type(got) is want[name] and got.name == name, (name, type(got))
    assert type(Backend()).name == bdd_module.default_backend()
    with pytest.raises(MrsError, match="unknown BDD backend `bdd`; the backends are cudd, autoref"):
        Backend("bdd")


def test_quantified_products(backend):
    bdd = backend.bdd
    u = bdd.add_expr(r"a /\ (b' \/ ~ a')")
    v = bdd.add_expr(r"a' \/ b")
    assert backend.and_exists(u, v, ["a'"]) == bdd.exist(["a'"], u & v)
    assert backend.or_forall(u, v, ["b'"]) == bdd.forall(["b'"], u | v)
    assert backend.exist(["a"], u) == bdd.exist(["a"], u)
    assert backend.forall(["b"], v) == bdd.forall(["b"], v)


def test_swap_exchanges_both_ways(backend):
    bdd = backend.bdd
    u = bdd.add_expr(r"a /\ ~ a' /\ b'")
    got = backend.swap(u, {"a": "a'", "b": "b'"})
    assert got == bdd.add_expr(r"a' /\ ~ a /\ b"), bdd.to_expr(got)
    assert backend.swap(got, {"a": "a'", "b": "b'"}) == u
    assert backend.swap(u, {}) == u
    assert backend.cofactor(u, {"a": True, "b'": True}) == bdd.add_expr("~ a'")


def test_order_and_counts(backend):
    bdd = backend.bdd
    u = bdd.add_expr(r"(a /\ b) \/ (a' /\ b')")
    assert isinstance(backend.reordering(False), bool)
    backend.reorder()
    assert bdd.add_expr(r"(a /\ b) \/ (a' /\ b')") == u
    assert backend.node_count([]) == 0
    assert backend.node_count([u]) == backend.node_count([u, ~u, None]) == len(u), len(u)
    assert backend.node_count([u, bdd.var("a")]) <= len(u) + 1
    assert backend.statistics()["nodes"] >= 1


def test_no_backend_names_or_private_dd_calls_in_the_operations():
    """One interface: no method asks which backend it is, none calls dd's private API."""
    source = inspect.getsource(bdd_module)
    for bad in (".name ==", ".name !=", "._swap", "._bdd", "._mod"):
        assert bad not in source, bad
