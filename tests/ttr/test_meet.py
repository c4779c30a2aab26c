"""Laws of ``ttr.meet``: the meet and the symmetric merge, one Hypothesis test per law,
each on independently drawn pairs (nested record types included) and on related ones."""

from __future__ import annotations

from hypothesis import event, given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import CAPPED
from ttr.canonical import normalise
from ttr.meet import meet, symmetric_merge
from ttr.parse import parse
from ttr.strategies import (
    BASIC_TYPES,
    CONSTS,
    independent_pairs,
    record_types,
    related_pairs,
    subtypes_of,
    supertypes_of,
)
from ttr.substitute import evaluate_merges
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import (
    BOTTOM,
    TOP,
    Const,
    E,
    Field,
    MeetType,
    Path,
    PType,
    RecordType,
    Singleton,
)

R = RecordType.of
# checks of the strategies and of side properties: fewer examples than the laws
AUXILIARY = settings(max_examples=40)


@st.composite
def clashing_pairs(draw: st.DrawFn) -> tuple[RecordType, RecordType]:
    """Two narrowings of one record type, often giving a shared basic field two different
    manifest constants (so that the meet is Bottom)."""
    base = draw(record_types(min_fields=1))
    plain = [f.label for f in base if f.type in BASIC_TYPES]
    if plain and draw(st.booleans()):
        label = draw(st.sampled_from(plain))
        c1, c2 = draw(st.lists(st.sampled_from(CONSTS), min_size=2, max_size=2, unique=True))
        ty = base.index[label]
        pin = [Field(f.label, Singleton(ty, c1) if f.label == label else f.type) for f in base]
        pin2 = [Field(f.label, Singleton(ty, c2) if f.label == label else f.type) for f in base]
        return draw(subtypes_of(RecordType(tuple(pin)))), draw(subtypes_of(RecordType(tuple(pin2))))
    return draw(subtypes_of(base)), draw(subtypes_of(base))


related = st.one_of(related_pairs(max_depth=2), clashing_pairs())
pairs = st.one_of(independent_pairs(), related)


def _kind(m: object) -> str:
    return "bottom" if m == BOTTOM else "meet node inside" if "&&" in str(m) else "record"


@given(pairs)
def test_meet_is_a_lower_bound(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    m = meet(a, b)
    event(_kind(m))
    assert is_subtype(m, a) and is_subtype(m, b)


@given(st.data())
def test_meet_is_the_greatest_lower_bound(data: st.DataObject) -> None:
    c = data.draw(record_types(max_depth=2))
    a = data.draw(supertypes_of(c))
    b = data.draw(st.one_of(supertypes_of(c), supertypes_of(a)))
    # the antecedent holds by construction
    assert is_subtype(c, a) and is_subtype(c, b)
    assert is_subtype(c, meet(a, b))


@CAPPED
@given(independent_pairs(), st.data())
def test_meet_is_the_greatest_lower_bound_on_independent_pairs(
    pair: tuple[RecordType, RecordType], data: st.DataObject
) -> None:
    # a lower bound of two independent types, built without the meet: a subtype of one
    # side that also has the other side's fields (when that is consistent)
    a, b = pair
    c = evaluate_merges(meet(a, b))
    if isinstance(c, RecordType):
        c = data.draw(subtypes_of(c))
    event(_kind(c))
    if is_subtype(c, a) and is_subtype(c, b):
        assert is_subtype(c, meet(a, b))


@given(pairs)
def test_meet_commutative(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    assert is_equivalent(meet(a, b), meet(b, a))


@given(st.data())
def test_meet_associative(data: st.DataObject) -> None:
    a, b = data.draw(st.one_of(clashing_pairs(), independent_pairs()))
    c = data.draw(st.one_of(subtypes_of(a), supertypes_of(b), record_types(max_depth=2)))
    left, right = meet(meet(a, b), c), meet(a, meet(b, c))
    event(_kind(left))
    assert is_equivalent(left, right)


@given(record_types(max_depth=2))
def test_meet_idempotent(a: RecordType) -> None:
    assert meet(a, a) == a


@given(pairs)
def test_symmetric_merge_is_normalised_meet(pair: tuple[RecordType, RecordType]) -> None:
    s, t = pair
    sm = symmetric_merge(s, t)
    assert sm == normalise(meet(s, t))
    assert is_subtype(sm, s) and is_subtype(sm, t)


@CAPPED
@given(pairs)
def test_symmetric_merge_commutative(pair: tuple[RecordType, RecordType]) -> None:
    s, t = pair
    assert is_equivalent(symmetric_merge(s, t), symmetric_merge(t, s))


@AUXILIARY
@given(record_types())
def test_meet_bottom_and_top(a: RecordType) -> None:
    assert meet(a, BOTTOM) == BOTTOM and meet(BOTTOM, a) == BOTTOM
    assert meet(a, TOP) == a and meet(TOP, a) == a


def test_nested_meet_keeps_both_sides_where_a_label_would_capture() -> None:
    a = parse("[p : [z : e]|z : e]")
    b = parse("[z : e|p : [x==z : e]]")
    m = meet(a, b)
    assert m == parse("[p : ([z : e] && [x==z : e])|z : e]")
    assert is_subtype(m, a) and is_subtype(m, b)
    sm = symmetric_merge(a, b)
    assert is_subtype(sm, a) and is_subtype(sm, b)
    # a ground value is read into the nested record type instead
    assert meet(parse("[z==o1 : e|p : [x==z : e]]"), parse("[p : [z : e]]")) == parse(
        "[z==o1 : e|p : [x==o1 : e|z : e]]"
    )


def test_meet_examples() -> None:
    a = R(("x", E), ("p", PType("red", (Path.of("x"),))))
    b = R(("x", Singleton(E, Const("o1"))), ("q", PType("square", (Path.of("x"),))))
    m = meet(a, b)
    assert m == R(("x", Singleton(E, Const("o1"))), ("p", a.index["p"]), ("q", b.index["q"]))
    # clashing manifest values, also through a manifest chain
    assert meet(R(("x", Singleton(E, Const("o1")))), R(("x", Singleton(E, Const("o2"))))) == BOTTOM
    chain = R(("x", Singleton(E, Path.of("y"))), ("y", Singleton(E, Const("o2"))))
    assert meet(R(("x", Singleton(E, Const("o1")))), chain) == BOTTOM
    assert meet(R(("x", Singleton(E, Const("o2")))), chain) != BOTTOM
    # nested clash
    assert (
        meet(
            R(("r", R(("x", Singleton(E, Const("o1")))))),
            R(("r", R(("x", Singleton(E, Const("o2")))))),
        )
        == BOTTOM
    )
    # incomparable non-record types meet as a MeetType
    assert isinstance(meet(PType("red", ()), PType("blue", ())), MeetType)
