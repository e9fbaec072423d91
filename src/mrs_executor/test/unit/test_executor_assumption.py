"""Three-valued evaluation of assumption exprs, and their checking."""

import pytest

from mrs_executor.assumption import Assumption, ExprError, broken, check_expr, evaluate

CASES = [
    # expr, current, next, value
    ("a", {"a": True}, {}, True),
    ("a", {}, {}, None),
    (["X", "a"], {"a": True}, {"a": False}, False),
    (["!", ["X", "a"]], {}, {"a": None}, None),
    (["&&", "a", ["X", "b"]], {"a": False}, {}, False),       # false whatever X b is
    (["&&", "a", ["X", "b"]], {"a": True}, {}, None),
    (["||", "a", "b"], {"a": None, "b": True}, {}, True),
    (["||", "a", "b"], {"a": None, "b": False}, {}, None),
    (["->", "a", "b"], {"a": False}, {}, True),
    (["->", "a", ["X", "b"]], {"a": True}, {"b": False}, False),
    (["->", "a", "b"], {"b": True}, {}, True),
    (["<->", "a", "b"], {"a": True, "b": True}, {}, True),
    (["<->", "a", "b"], {"a": True}, {}, None),
    (["^", "a", "b"], {"a": True, "b": True}, {}, False),
    (["&&", True, ["!", False]], {}, {}, True),
]


@pytest.mark.parametrize("expr,cur,nxt,want", CASES)
def test_kleene_values(expr, cur, nxt, want):
    got = evaluate(expr, cur, nxt)
    assert got is want, (expr, got)


def test_broken_keeps_file_order_and_kind():
    a1 = Assumption("safety", "G(!(X a && X b))", "s.mrs:3:5", "", ["!", ["&&", ["X", "a"], ["X", "b"]]])
    a2 = Assumption("safety", "G(c -> X !a)", "s.mrs:4:5", "", ["->", "c", ["X", ["!", "a"]]])
    a3 = Assumption("initial", "!a", "s.mrs:2:5", "", ["!", "a"])
    got = broken([a1, a2, a3], "safety", {"c": True}, {"a": True, "b": True})
    assert got == [a1, a2], got
    assert broken([a1, a2, a3], "safety", {"c": False}, {"a": True, "b": False}) == []
    assert broken([a1, a2, a3], "initial", {"a": True}, {}) == [a3]


@pytest.mark.parametrize("expr,fragment", [
    ("z", "unknown proposition 'z'"),
    ([], "is not a proposition, a constant or [operator, ...]"),
    (3, "is not a proposition"),
    (["G", "a"], "unknown operator 'G'; valid: !, X, ->"),
    (["!", "a", "b"], "'!' takes 1 operand(s), got 2"),
    (["&&"], "'&&' takes at least one operand"),
])
def test_bad_exprs(expr, fragment):
    with pytest.raises(ExprError) as info:
        check_expr(expr, {"a", "b"})
    assert fragment in str(info.value), str(info.value)


def test_depth():
    assert check_expr(["->", "a", ["X", ["X", "b"]]], {"a", "b"}) == 2
    assert check_expr(["&&", "a", True], {"a"}) == 0
