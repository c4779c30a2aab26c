"""ttr.checker: the machinery of ``is_subtype`` (its laws are in ``test_subtype.py``)."""

from __future__ import annotations

from ttr.checker import SubtypeChecker, conjunction, conjuncts
from ttr.parse import parse


def test_conjunction_of_record_types_and_lists() -> None:
    assert conjunction(parse("[x : e]"), parse("[y : e]")) == parse("[x : e|y : e]")
    assert conjunction(parse("list([x : e])"), parse("list([y : e])")) == parse(
        "list(([x : e] && [y : e]))"
    )
    assert conjunction(parse("e"), parse("t")) is None
    assert conjunction(parse("[z : e]"), parse("[x==z : e]")) is None  # z would be captured


def test_conjuncts_in_order() -> None:
    assert [str(c) for c in conjuncts(parse("(A && (B && C))"))] == ["A", "B", "C"]


def test_a_meet_below_what_only_both_sides_give() -> None:
    ch = SubtypeChecker()
    assert ch.check(parse("([x : e] && [y : e|z==y : e])"), parse("[x : e|y : e|z==y : e]"))
    # the right conjunct's x is an outer x, not the left's: no conjunction, no subtype
    assert not SubtypeChecker().check(parse("([x : e] && [y==x : e])"), parse("[x : e|y==x : e]"))
    assert SubtypeChecker().check(parse("[x : ([r : e] && [s : e])]"), parse("[x : [r : e|s : e]]"))
    # singletons of distinct constants met: uninhabited, below anything
    assert SubtypeChecker().check(parse("[x : (e_{o1} && e_{o2})]"), parse("[y : t]"))
