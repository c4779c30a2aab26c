"""DyLan's formula operations on top of ttr (ds_grammar.engine.formulas): laws and DyLan's conventions."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.formulas import apply, conjoin, evaluate, freshen, merge, remove_head
from ttr.merge import merge as ttr_merge
from ttr.parse import parse as P
from ttr.alpha import alpha_equivalent
from ttr.types import RecordType

RECORDS = [
    "[x==john:e|head==x:e]",
    "[x:e|p==red(x):t|head==x:e]",
    "[e1==run:es|x:e|head==e1:es|p==subj(e1, x):t]",
    "[pred:cn|head==pred:cn|p1==class(pred):t]",
    "[x3:e|r:[x1==this:e|head==x1:e|p==subj(x1, head):t]]",
]


@given(st.sampled_from(RECORDS), st.integers(100, 150))
def test_freshen_is_alpha_equivalent(text: str, start: int) -> None:
    """Freshening renames labels only (never ``head``): the result is alpha-equivalent."""
    n = itertools.count(start)
    t = P(text)
    f = freshen(t, lambda root: f"{root}{next(n)}")
    assert alpha_equivalent(t, f)
    assert set(f.labels) & set(t.labels) <= {"head"}  # type: ignore[union-attr]


def test_freshen_numbers_labels_in_order() -> None:
    n = itertools.count(1)
    f = freshen(P("[x:e|head==x:e|p==red(x):t|x1:e]"), lambda root: f"{root}{next(n)}")
    assert str(f) == "[x1 : e|head==x1 : e|p2==red(x1) : t|x3 : e]"


@given(st.sampled_from(RECORDS), st.sampled_from(RECORDS))
def test_merge_without_clashes_is_ttr_merge(a: str, b: str) -> None:
    """When the sides share no label but ``head`` and no proposition, DyLan's ``++`` is TTR's
    ``++`` followed by head dereferencing (so: alpha-equivalent to it up to that)."""
    left = P(a)
    n = itertools.count(90)
    right = freshen(P(b), lambda root: f"{root}{next(n)}")
    assert isinstance(left, RecordType) and isinstance(right, RecordType)
    ours = merge(left, right)
    theirs = ttr_merge(left, right)
    assert set(ours.labels) == set(theirs.labels)  # type: ignore[union-attr]
    assert ours.get("head") == theirs.get("head")  # type: ignore[union-attr]


def test_merge_renames_a_clashing_right_label_apart() -> None:
    m = merge(P("[x:e|head==x:e|p==red(x):t]"), P("[x==o1:e|p1==red(x):t]"))  # type: ignore[arg-type]
    assert m == P("[x:e|head==x:e|p==red(x):t|x1==o1:e|p1==red(x1):t]")


def test_merge_right_head_wins_and_references_follow() -> None:
    inner = P("[x3:e|r:[x1==this:e|head==x1:e|p==subj(x1, head):t]]").get("r")  # type: ignore[union-attr]
    m = merge(P("[x3:e|head==x3:e]"), inner)  # type: ignore[arg-type]
    assert alpha_equivalent(m, P("[x3:e|x1==this:e|head==x1:e|p==subj(x1, x1):t]"))


def test_merge_keeps_one_copy_of_a_proposition() -> None:
    left = P("[e:es|p1==now(e):t]")
    right = P("[e:es|r:[p2==now(e):t|q==past(p2):t|head==e:es]]").get("r")  # type: ignore[union-attr]
    m = merge(left, right)  # type: ignore[arg-type]
    assert m == P("[e:es|p1==now(e):t|q==past(p1):t|head==e:es]")


def test_apply_substitutes_labels_and_evaluates_merges() -> None:
    f = P("R1^R2^(R1 ++ (R2 ++ [head==R2.head:e|p==subj(R1.head, head):t]))")
    r = apply(apply(f, P("[x3:e|head==x3:e]")), P("[x1==this:e|head==x1:e]"))
    # R2.head is the label x1, not the constant this (DyLan)
    assert alpha_equivalent(r, P("[x3:e|x1==this:e|head==x1:e|p==subj(x3, x1):t]"))


def test_apply_distributes_over_disjunction() -> None:
    f = P("R^(R ++ [p==red(R.head):t])")
    r = apply(f, P("([x:e|head==x:e] || [y:e|head==y:e])"))
    assert r == P("([x:e|head==x:e|p==red(x):t] || [y:e|head==y:e|p==red(y):t])")


def test_apply_rejects_non_functions_and_unresolved_paths() -> None:
    with pytest.raises(TypeError):
        apply(P("[x:e]"), P("[y:e]"))
    with pytest.raises(TypeError):
        apply(P("R^(R ++ [p==red(R.head):t])"), P("[x:e]"))


def test_evaluate_leaves_variable_merges() -> None:
    t = P("R^(R ++ ([x:e|head==x:e] ++ [p==red(head):t]))")
    assert evaluate(t) == P("R^(R ++ [x:e|head==x:e|p==red(x):t])")


def test_conjoin_identifies_heads_and_distributes_over_disjunction() -> None:
    c = conjoin(P("([x1:e|head==x1:e] || [x2:e|head==x2:e])"), P("[head:e|p==red(head):t]"))
    assert alpha_equivalent(c, P("([x1:e|head==x1:e|p==red(x1):t] || [x2:e|head==x2:e|p==red(x2):t])"))


def test_conjoin_without_a_left_head_keeps_the_right_one() -> None:
    c = conjoin(P("[p==red(head):t]"), P("[x:e|head==x:e]"))
    assert c == P("[p==red(x):t|x:e|head==x:e]")


def test_conjoin_inside_a_lambda() -> None:
    c = conjoin(P("R^(R ++ [head==R.head:e])"), P("[head:e|p==red(head):t]"))
    r = apply(c, P("[x:e|head==x:e]"))
    assert alpha_equivalent(r, P("[p==red(x):t|x:e|head==x:e]"))


def test_remove_head() -> None:
    assert remove_head(P("[x:e|head==x:e]")) == P("[x:e]")
    assert remove_head(P("[x:e|head==x:e|p==red(head):t]")) == P("[x:e|p==red(x):t]")
    assert remove_head(P("[head:es|p==now(head):t]")) == P("[p==now(head):t]")
