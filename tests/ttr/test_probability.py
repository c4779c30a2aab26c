"""Laws of ``ttr.probability``: the rules of probabilistic TTR (Cooper, Dobnik, Lappin &
Larsson 2015), on records and models generated from a type, with random degrees."""

from __future__ import annotations

import math
from collections.abc import Hashable

import pytest
from hypothesis import event, given
from hypothesis import strategies as st

from tests.ttr.helpers import CAPPED, witnesses_of
from ttr.errors import TTRError
from ttr.judgement import DegreeTable, Model
from ttr.of_type import of_type
from ttr.parse import parse
from ttr.probability import conditional_probability, probability
from ttr.records import Record, Value
from ttr.restrict import restrict
from ttr.strategies import independent_pairs, record_types, subtypes_of, supertypes_of
from ttr.subtype import is_subtype
from ttr.types import BOTTOM, TOP, JoinType, MeetType, RecordType, Type


def close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


@st.composite
def uncertain(draw: st.DrawFn, t: Type, *others: Type) -> tuple[Value, Model]:
    """A value generated from ``t`` and a model in which the facts it needs (and some
    others) have degrees in [0, 1] instead of being certain."""
    r, m = draw(witnesses_of(t))
    degrees: dict[tuple[str, tuple[Hashable, ...]], float] = {}
    for fact in m.facts:
        degrees[fact] = draw(st.sampled_from([0.0, 0.1, 0.25, 0.5, 0.8, 1.0]))
    return r, Model.of(basic=m.basic, judges=[DegreeTable.of(degrees)])


@CAPPED
@given(st.data(), record_types(max_depth=1))
def test_probability_with_certain_degrees_is_the_judgement(
    data: st.DataObject, t: RecordType
) -> None:
    r, m = data.draw(witnesses_of(t))
    other = data.draw(record_types(max_depth=1))
    for u in (t, other, MeetType(t, other), JoinType(other, t)):
        assert probability(r, u, m) == (1.0 if of_type(r, u, m) else 0.0)


@CAPPED
@given(st.data(), independent_pairs(max_depth=1))
def test_meet_rule(data: st.DataObject, pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    r, m = data.draw(uncertain(a))
    pa, pab = probability(r, a, m), probability(r, MeetType(a, b), m)
    event("p(a) > 0" if pa > 0 else "p(a) == 0")
    assert close(pab, pa * conditional_probability(r, b, a, m))
    assert pab <= min(pa, probability(r, b, m)) + 1e-12


@CAPPED
@given(st.data(), independent_pairs(max_depth=1))
def test_join_rule(data: st.DataObject, pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    r, m = data.draw(uncertain(a))
    p = probability(r, JoinType(a, b), m)
    assert close(p, probability(r, a, m) + probability(r, b, m) - probability(r, MeetType(a, b), m))


@CAPPED
@given(st.data(), record_types(max_depth=1))
def test_meet_is_idempotent(data: st.DataObject, t: RecordType) -> None:
    r, m = data.draw(uncertain(t))
    assert close(probability(r, MeetType(t, t), m), probability(r, t, m))


@CAPPED
@given(st.data())
def test_independent_meets_multiply(data: st.DataObject) -> None:
    # b's fields are about other objects and other predicates than a's: independent events
    a = parse("[x : e|p==red(x) : t|q==square(x) : t]")
    b = parse("[y : e|c==man(y) : t]")
    ab = a.extend(*b.fields)
    r, m = data.draw(uncertain(ab))
    assert close(probability(r, ab, m), probability(r, a, m) * probability(r, b, m))


@CAPPED
@given(st.data(), record_types(max_depth=1))
def test_subtypes_are_no_more_probable(data: st.DataObject, t: RecordType) -> None:
    a, b = data.draw(subtypes_of(t)), data.draw(supertypes_of(t))
    assert is_subtype(a, t) and is_subtype(t, b)
    r, m = data.draw(uncertain(a))
    pa, pt, pb = probability(r, a, m), probability(r, t, m), probability(r, b, m)
    event("strict" if pa < pb else "equal")
    assert pa <= pt + 1e-12 and pt <= pb + 1e-12


@CAPPED
@given(st.data(), record_types(max_depth=1))
def test_records_follow_the_chain_rule(data: st.DataObject, t: RecordType) -> None:
    # p(r : [l1 : T1, ..., ln : Tn]) = prod_i p(r : [l1..li] | r : [l1..l(i-1)]), each prefix
    # closed under what its fields read
    r, m = data.draw(uncertain(t))
    labels: list[str] = []
    product, previous = 1.0, RecordType.EMPTY
    for f in t.fields:
        labels.append(f.label)
        prefix = restrict(t, labels, on_dependents="keep")
        product *= conditional_probability(r, prefix, previous, m)
        previous = prefix
    assert close(product, probability(r, t, m))


@CAPPED
@given(st.data(), record_types(max_depth=1))
def test_top_and_bottom(data: st.DataObject, t: RecordType) -> None:
    r, m = data.draw(uncertain(t))
    assert probability(r, TOP, m) == 1.0 and probability(r, BOTTOM, m) == 0.0
    assert 0.0 <= probability(r, t, m) <= 1.0


def test_examples() -> None:
    m = Model.of(basic={"e": {"o1", "o2"}}).with_judge(
        DegreeTable.of({("red", ("o1",)): 0.8, ("red", ("o2",)): 0.5, ("square", ("o1",)): 0.5})
    )
    r = Record.of(x="o1", y="o2", p="e1", q="e2")
    red_x = parse("[x : e|p==red(x) : t]")
    assert probability(r, red_x, m) == 0.8
    # one judgement stated twice is one event
    assert probability(r, parse("[x : e|p==red(x) : t|q==red(x) : t]"), m) == 0.8
    # a join of two records about one object: inclusion-exclusion
    both = parse("([x : e|p==red(x) : t] || [x : e|p==square(x) : t])")
    assert probability(r, both, m) == pytest.approx(0.8 + 0.5 - 0.4)
    # conditioning on the same judgement makes it certain
    assert conditional_probability(r, red_x, red_x, m) == 1.0
    # a record without the field, or a non-record, is not of the type
    assert probability(Record.of(x="o1"), red_x, m) == 0.0 and probability("o1", red_x, m) == 0.0
    # basic types and singletons are decided by the model
    assert probability(r, parse("[x==o2 : e]"), m) == 0.0
    with pytest.raises(TTRError):
        probability(r, parse("R^R"), m)


def test_dependent_fields_read_earlier_values() -> None:
    m = Model.of().with_judge(DegreeTable.of({("near", ("o1", "o2")): 0.3}))
    t = parse("[x : e|y : e|p==near(x, y) : t]")
    assert probability(Record.of(x="o1", y="o2", p="e"), t, m) == 0.3
    assert probability(Record.of(x="o2", y="o1", p="e"), t, m) == 0.0
