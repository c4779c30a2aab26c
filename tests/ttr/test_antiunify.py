"""Laws of ``ttr.antiunify``: the most specific common supertype modulo relabelling."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import nested_labels
from ttr.antiunify import anti_unify, most_specific_common_supertype
from ttr.strategies import (
    independent_pairs,
    record_types,
    relabelled,
    subtypes_of,
    supertypes_of,
)
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import Const, E, Path, PType, RecordType, Singleton
from ttr.unify import rename_top_labels

R = RecordType.of
# checks of the strategies and of side properties: fewer examples than the laws
AUXILIARY = settings(max_examples=40)


@st.composite
def siblings(draw: st.DrawFn) -> tuple[RecordType, RecordType]:
    base = draw(record_types(min_fields=1))
    a = draw(subtypes_of(base))
    b = draw(st.one_of(subtypes_of(base), record_types()))
    if draw(st.booleans()):
        b = draw(relabelled(b))
    return a, b


@given(st.one_of(siblings(), independent_pairs()))
def test_anti_unification_result_is_a_supertype_of_both(
    pair: tuple[RecordType, RecordType],
) -> None:
    a, b = pair
    au = anti_unify(a, b)
    assert is_subtype(a, au.type)
    if not set(au.right_labels.values()) & nested_labels(au.type):  # no capture by renaming
        assert is_subtype(b, rename_top_labels(au.type, au.right_labels))
    assert is_subtype(b, au.type, relabel=True)


@AUXILIARY
@given(siblings())
def test_anti_unification_deterministic(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    assert most_specific_common_supertype(a, b) == most_specific_common_supertype(a, b)


@given(st.data())
def test_anti_unification_of_related_types(data: st.DataObject) -> None:
    a = data.draw(record_types())
    assert most_specific_common_supertype(a, a) == a
    b = data.draw(supertypes_of(a))
    assert is_equivalent(most_specific_common_supertype(a, b), b)


def test_anti_unification_keeps_shared_structure_across_labels() -> None:
    a = R(
        ("x", Singleton(E, Const("o1"))),
        ("p", PType("red", (Path.of("x"),))),
        ("q", PType("square", (Path.of("x"),))),
    )
    b = R(
        ("y", Singleton(E, Const("o2"))),
        ("r", PType("square", (Path.of("y"),))),
        ("s", PType("red", (Path.of("y"),))),
    )
    r = most_specific_common_supertype(a, b)
    assert r == R(
        ("x", E), ("p", PType("red", (Path.of("x"),))), ("q", PType("square", (Path.of("x"),)))
    )
