"""The engine's local TTR operations (ds_grammar.ttr_ops): laws and DyLan's conventions."""

from __future__ import annotations

import itertools

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.ttr_ops import (
    alpha_equivalent,
    beta_reduce,
    conjoin,
    freshen,
    merge,
    parse_formula,
    remove_head,
)
from ttr.types import RecordType

P = parse_formula

RECORDS = [
    "[x==john:e|head==x:e]",
    "[x:e|p==red(x):t|head==x:e]",
    "[e1==run:es|x:e|head==e1:es|p==subj(e1, x):t]",
    "[pred:cn|head==pred:cn|p1==class(pred):t]",
]


@given(st.sampled_from(RECORDS))
def test_print_parse_round_trip(text: str) -> None:
    t = P(text)
    assert P(str(t)) == t


@given(st.sampled_from(RECORDS), st.integers(100, 150))
def test_freshen_is_alpha_equivalent(text: str, start: int) -> None:
    """Freshening renames labels only: the result is alpha-equivalent to the input."""
    n = itertools.count(start)
    t = P(text)
    f = freshen(t, lambda root: f"{root}{next(n)}")
    assert alpha_equivalent(t, f)
    assert set(f.labels) & set(t.labels) == {"head"}  # type: ignore[union-attr]


def test_alpha_equivalence_distinguishes_structure() -> None:
    assert alpha_equivalent(P("[x1:e|p==red(x1):t]"), P("[x7:e|p3==red(x7):t]"))
    assert not alpha_equivalent(P("[x1:e|x2:e|p==see(x1, x2):t]"), P("[x1:e|x2:e|p==see(x2, x2):t]"))
    assert alpha_equivalent(P("([x1:e] || [e1:es])"), P("([e4:es] || [x2:e])"))


def test_merge_right_head_wins_and_references_follow() -> None:
    inner = P("[x3:e|r:[x1==this:e|head==x1:e|p==subj(x1, head):t]]").get("r")
    m = merge(P("[x3:e|head==x3:e]"), inner)  # type: ignore[arg-type]
    assert alpha_equivalent(m, P("[x3:e|x1==this:e|head==x1:e|p==subj(x1, x1):t]"))


def test_merge_keeps_one_copy_of_a_proposition() -> None:
    left = P("[e:es|p1==now(e):t]")
    right = P("[e:es|r:[p2==now(e):t|head==e:es]]").get("r")
    m = merge(left, right)  # type: ignore[arg-type]
    assert len(m) == 3


def test_beta_reduce_substitutes_and_evaluates_merges() -> None:
    f = P("R1^R2^(R1 ++ (R2 ++ [head==R2.head:e|p==subj(R1.head, head):t]))")
    r = beta_reduce(beta_reduce(f, P("[x3:e|head==x3:e]")), P("[x1==this:e|head==x1:e]"))
    assert alpha_equivalent(r, P("[x3:e|x1==this:e|head==x1:e|p==subj(x3, x1):t]"))


def test_conjoin_identifies_heads_and_distributes_over_disjunction() -> None:
    c = conjoin(P("([x1:e|head==x1:e] || [x2:e|head==x2:e])"), P("[head:e|p==red(head):t]"))
    assert alpha_equivalent(c, P("([x1:e|head==x1:e|p==red(x1):t] || [x2:e|head==x2:e|p==red(x2):t])"))


def test_conjoin_inside_a_lambda() -> None:
    c = conjoin(P("R^(R ++ [head==R.head:e])"), P("[head:e|p==red(head):t]"))
    r = beta_reduce(c, P("[x:e|head==x:e]"))
    assert alpha_equivalent(r, P("[p==red(x):t|x:e|head==x:e]"))


def test_remove_head() -> None:
    assert remove_head(P("[x:e|head==x:e]")) == RecordType.of(*[(f.label, f.type) for f in P("[x:e]")])
