"""Laws of ``ttr.join.join``: one Hypothesis test per law, named after it, each on
independently drawn pairs (nested record types included) and on related ones."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import CAPPED
from ttr.join import join
from ttr.meet import meet
from ttr.strategies import independent_pairs, record_types, related_pairs, subtypes_of
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import BOTTOM, TOP, Const, E, JoinType, Path, PType, RecordType, Singleton

R = RecordType.of
# checks of the strategies and of side properties: fewer examples than the laws
AUXILIARY = settings(max_examples=40)


@st.composite
def sibling_pairs(draw: st.DrawFn) -> tuple[RecordType, RecordType]:
    base = draw(record_types(min_fields=1))
    return draw(subtypes_of(base)), draw(subtypes_of(base))


pairs = st.one_of(independent_pairs(), related_pairs(max_depth=2), sibling_pairs())


@given(pairs)
def test_join_is_an_upper_bound(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    j = join(a, b)
    assert is_subtype(a, j) and is_subtype(b, j)


@given(st.data())
def test_join_is_the_least_upper_bound(data: st.DataObject) -> None:
    c = data.draw(record_types(max_depth=2))
    a = data.draw(subtypes_of(c))
    b = data.draw(subtypes_of(c))
    assert is_subtype(a, c) and is_subtype(b, c)  # antecedent, by construction
    assert is_subtype(join(a, b), c)


@CAPPED
@given(independent_pairs(), record_types(max_depth=2))
def test_join_is_the_least_upper_bound_on_independent_types(
    pair: tuple[RecordType, RecordType], c: RecordType
) -> None:
    a, b = pair
    for upper in (c, join(a, b), RecordType.EMPTY):
        if is_subtype(a, upper) and is_subtype(b, upper):
            assert is_subtype(join(a, b), upper)


@given(pairs)
def test_join_commutative(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    assert is_equivalent(join(a, b), join(b, a))


@given(record_types(max_depth=2))
def test_join_idempotent(a: RecordType) -> None:
    assert join(a, a) == a


@given(pairs)
def test_absorption(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    assert is_equivalent(meet(a, join(a, b)), a)
    assert is_equivalent(join(a, meet(a, b)), a)


@AUXILIARY
@given(record_types())
def test_join_bottom_and_top(a: RecordType) -> None:
    assert join(a, BOTTOM) == a and join(BOTTOM, a) == a
    assert join(a, TOP) == TOP and join(TOP, a) == TOP


def test_join_examples() -> None:
    o1, o2 = Singleton(E, Const("o1")), Singleton(E, Const("o2"))
    red = PType("red", (Path.of("x"),))
    assert join(R(("x", o1), ("p", red)), R(("x", o1), ("q", PType("sq", (Path.of("x"),))))) == R(
        ("x", o1)
    )
    j = join(R(("x", o1)), R(("x", o2)))
    assert j == R(("x", JoinType(o1, o2)))
    # a field that reads a label the join drops is dropped with it
    assert (
        join(R(("x", E), ("p", red)), R(("y", E), ("p", PType("red", (Path.of("y"),)))))
        == RecordType.EMPTY
    )
