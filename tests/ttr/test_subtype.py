"""Laws and examples of ``ttr.subtype``: one Hypothesis test per law, named after it."""

from __future__ import annotations

from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import CAPPED
from ttr.canonical import normalise
from ttr.parse import parse
from ttr.strategies import (
    equivalents_of,
    independent_pairs,
    record_types,
    related_pairs,
    subtypes_of,
    supertypes_of,
)
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import (
    BOTTOM,
    CN,
    TOP,
    BasicType,
    Const,
    E,
    Field,
    FunctionType,
    JoinType,
    ListType,
    MeetType,
    Path,
    PType,
    RecordType,
    Singleton,
    T,
)

R = RecordType.of
# checks of the strategies and of side properties: fewer examples than the laws
AUXILIARY = settings(max_examples=40)


def man(*args: str) -> PType:
    return PType("man", tuple(Path.of(a) for a in args))


def ptype(pred: str, *args: str) -> PType:
    return PType(pred, tuple(Path.of(a) for a in args))


# ------------------------------------------------------------------------------ laws


@given(record_types(max_depth=2))
def test_reflexivity(a: RecordType) -> None:
    assert is_subtype(a, a)
    assert is_subtype(a, a, relabel=True)


@CAPPED
@given(independent_pairs(), record_types(max_depth=2))
def test_transitivity_on_independent_types(
    pair: tuple[RecordType, RecordType], c: RecordType
) -> None:
    a, b = pair
    for x, y, z in ((a, b, c), (a, c, b), (b, a, c)):
        if is_subtype(x, y) and is_subtype(y, z):
            event("antecedent true")
            assert is_subtype(x, z)


@given(st.data())
def test_ptype_fields_are_fields_of_type_t(data: st.DataObject) -> None:
    # DyLan: p==man(x) : t is a field of type t with a value, p : t the same without one
    a = data.draw(record_types(max_depth=1))
    ptypes = [f.label for f in a.fields if isinstance(f.type, PType)]
    assume(ptypes)
    label = data.draw(st.sampled_from(ptypes))
    b = RecordType(tuple(Field(f.label, T) if f.label == label else f for f in a.fields))
    assert is_subtype(a, b)
    assert not is_subtype(b, a)
    assert is_subtype(a, b, relabel=True)


@given(st.data())
def test_transitivity(data: st.DataObject) -> None:
    c = data.draw(record_types())
    b = data.draw(subtypes_of(c))
    a = data.draw(st.one_of(subtypes_of(b), equivalents_of(b)))
    # the antecedent holds by construction; check it, then the law
    assert is_subtype(a, b) and is_subtype(b, c)
    assert is_subtype(a, c)


@AUXILIARY
@given(related_pairs())
def test_transitivity_random_middle(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    for c in (RecordType.EMPTY, b):
        if is_subtype(a, b) and is_subtype(b, c):
            event("antecedent true")
            assert is_subtype(a, c)


@given(st.data())
def test_antisymmetry(data: st.DataObject) -> None:
    a = data.draw(record_types(max_depth=2))
    b = data.draw(st.one_of(equivalents_of(a), supertypes_of(a), subtypes_of(a)))
    if is_subtype(a, b) and is_subtype(b, a):
        event("mutual subtypes")
        assert normalise(a) == normalise(b)
    else:
        event("not mutual")
        assert normalise(a) != normalise(b)


@CAPPED
@given(independent_pairs())
def test_antisymmetry_on_independent_types(pair: tuple[RecordType, RecordType]) -> None:
    a, b = pair
    if is_subtype(a, b) and is_subtype(b, a):
        event("mutual subtypes")
        assert normalise(a) == normalise(b)


@AUXILIARY
@given(record_types())
def test_antisymmetry_equivalents_are_mutual_subtypes(a: RecordType) -> None:
    # the equivalence strategy really produces mutual subtypes (so the law above is exercised)
    assert is_equivalent(a, normalise(a))


@AUXILIARY
@given(record_types(max_depth=2))
def test_bottom_and_top(a: RecordType) -> None:
    assert is_subtype(BOTTOM, a)
    assert is_subtype(a, TOP)
    assert is_subtype(a, RecordType.EMPTY)
    assert not is_subtype(TOP, a)


@AUXILIARY
@given(st.data())
def test_subtypes_of_are_subtypes(data: st.DataObject) -> None:
    a = data.draw(record_types(max_depth=2))
    assert is_subtype(data.draw(subtypes_of(a)), a)
    assert is_subtype(a, data.draw(supertypes_of(a)))


@AUXILIARY
@given(st.data())
def test_independent_of_field_order(data: st.DataObject) -> None:
    a, b = data.draw(related_pairs())
    b2 = RecordType(tuple(data.draw(st.permutations(b.fields))))
    a2 = RecordType(tuple(data.draw(st.permutations(a.fields))))
    assert is_subtype(a, b) == is_subtype(a2, b2)


# -------------------------------------------------------------------------- examples


def test_dylan_t_fields() -> None:
    assert is_subtype(parse("[x==john : e|p==man(x) : t]"), parse("[x : e|p : t]"))
    assert not is_subtype(parse("[x : e|p : t]"), parse("[x==john : e|p==man(x) : t]"))
    assert is_subtype(parse("[x==john : e|p==man(x) : t]"), parse("[y : e|q : t]"), relabel=True)
    assert not is_subtype(parse("[p==man(x) : t]"), parse("[p : e]"))


def test_fig2_examples() -> None:
    t1, t2, t3 = BasicType("T1"), BasicType("T2"), BasicType("T3")
    r1 = R(("l1", t1), ("l2", Singleton(t2, Const("a"))), ("l3", ptype("p", "l2")))
    r2 = R(("l1", t1), ("l2", t2))
    r3 = RecordType.EMPTY
    assert is_subtype(r1, r2) and not is_subtype(r2, r1)
    assert is_subtype(r1, r3) and is_subtype(r2, r3)
    assert not is_subtype(r3, r2)
    _ = t3


def test_manifest_chain_resolution() -> None:
    left = R(
        ("x", Singleton(E, Const("john"))),
        ("head", Singleton(E, Path.of("x"))),
        ("p", man("head")),
    )
    assert is_subtype(left, R(("x", E), ("p", man("x"))))
    assert is_subtype(left, R(("head", E), ("p", PType("man", (Const("john"),)))))
    assert is_subtype(left, R(("head", Singleton(E, Const("john")))))
    assert not is_subtype(left, R(("head", Singleton(E, Const("mary")))))
    # dependent manifest without a constant
    assert is_subtype(
        R(("x", E), ("y", Singleton(E, Path.of("x")))),
        R(("x", Singleton(E, Path.of("y"))), ("y", E)),
    )
    assert not is_subtype(R(("x", E), ("y", E)), R(("x", Singleton(E, Path.of("y"))), ("y", E)))


def test_nested_record_types_and_paths() -> None:
    inner = R(("x", Singleton(E, Const("o1"))), ("p", ptype("red", "x")))
    left = R(("r", inner), ("q", ptype("square", "r.x")))
    assert is_subtype(left, R(("r", R(("x", E))), ("q", ptype("square", "r.x"))))
    assert is_subtype(left, R(("q", PType("square", (Const("o1"),)))))
    assert not is_subtype(left, R(("r", R(("y", E)))))
    # a nested path to an outer label is not captured by a nested label of the other side
    outer = R(("x", E), ("n", R(("p", ptype("red", "x")))))
    shadow = R(("x", E), ("n", R(("x", E), ("p", ptype("red", "x")))))
    assert not is_subtype(shadow, outer)


def test_function_list_meet_join() -> None:
    small, big = R(("x", E), ("y", E)), R(("x", E))
    assert is_subtype(FunctionType(big, T), FunctionType(small, T))
    assert not is_subtype(FunctionType(small, T), FunctionType(big, T))
    assert is_subtype(ListType(small), ListType(big))
    assert is_subtype(small, MeetType(big, R(("y", E))))
    assert is_subtype(MeetType(big, R(("y", E))), small)
    assert is_subtype(JoinType(small, R(("x", E), ("z", CN))), big)
    assert is_subtype(big, JoinType(E, big))
    assert not is_subtype(JoinType(E, big), big)
    assert is_subtype(R(("x", BOTTOM)), R(("z", E)))
