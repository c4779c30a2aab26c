"""Laws of ``ttr.merge``: DyLan's asymmetric ``++``, on independent and related pairs."""

from __future__ import annotations

from hypothesis import event, given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import CAPPED
from ttr.merge import merge
from ttr.parse import parse
from ttr.strategies import independent_pairs, pairs, record_types, subtypes_of, supertypes_of
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import BOTTOM, TOP, Const, E, RecordType, Singleton, Var
from ttr.wellformed import free_paths

R = RecordType.of
# checks of side properties: fewer examples than the laws
AUXILIARY = settings(max_examples=40)


def _nested_shared(s: RecordType, t: RecordType) -> bool:
    return any(isinstance(s.get(f.label), RecordType) and isinstance(f.type, RecordType) for f in t)


@given(pairs())
def test_asymmetric_merge_right_side_wins(pair: tuple[RecordType, RecordType]) -> None:
    s, t = pair
    m = merge(s, t)
    assert isinstance(m, RecordType)
    assert set(m.labels) == set(s.labels) | set(t.labels)
    for f in t:
        old = s.get(f.label)
        if isinstance(old, RecordType) and isinstance(f.type, RecordType):
            inner = m.index[f.label]
            assert isinstance(inner, RecordType) and set(f.type.labels) <= set(inner.labels)
        else:
            assert m.get(f.label) == f.type
    for f in s:
        if f.label not in t:
            assert m.get(f.label) == f.type
    event("nested shared" if _nested_shared(s, t) else "flat")
    assert is_subtype(m, t)


@given(independent_pairs())
def test_asymmetric_merge_right_side_wins_on_independent_pairs(
    pair: tuple[RecordType, RecordType],
) -> None:
    s, t = pair
    m = merge(s, t)
    event("nested shared" if _nested_shared(s, t) else "flat")
    assert is_subtype(m, t)
    assert not free_paths(m)  # nothing captured, nothing left dangling


@CAPPED
@given(st.data())
def test_merge_with_a_subtype_is_the_subtype(data: st.DataObject) -> None:
    a = data.draw(record_types(max_depth=2))
    b = data.draw(supertypes_of(a))
    assert is_equivalent(merge(b, a), a)
    c = data.draw(subtypes_of(a))
    assert is_equivalent(merge(a, c), c)


@AUXILIARY
@given(record_types(max_depth=2))
def test_merge_with_empty_is_identity(a: RecordType) -> None:
    assert merge(a, RecordType.EMPTY) == a
    assert merge(RecordType.EMPTY, a) == a


@AUXILIARY
@given(record_types(max_depth=2))
def test_merge_bottom_absorbs_top_is_neutral(a: RecordType) -> None:
    assert merge(a, BOTTOM) == BOTTOM == merge(BOTTOM, a)
    assert merge(a, TOP) == a == merge(TOP, a)


def test_nested_merge_renames_inner_labels_apart() -> None:
    # the inner p.z of a would capture b's x==z, which reads the outer z
    a = parse("[p : [z : e]|z : e]")
    b = parse("[z : e|p : [x==z : e]]")
    m = merge(a, b)
    assert m == parse("[z : e|p : [z1 : e|x==z : e]]")
    assert is_subtype(m, b)


def test_nested_merge_keeps_or_drops_captured_fields_of_the_left() -> None:
    # a's p.x reads the outer z, which b's p.z would capture: its value is inlined ...
    assert merge(parse("[z==o1 : e|p : [x==z : e]]"), parse("[p : [z : e]]")) == parse(
        "[z==o1 : e|p : [x==o1 : e|z : e]]"
    )
    # ... or, when the outer z has no ground value, the field goes
    assert merge(parse("[z : e|p : [x==z : e]]"), parse("[p : [z : e]]")) == parse(
        "[z : e|p : [z : e]]"
    )


def test_merge_examples() -> None:
    s = parse("[x : e|head==x : e]")
    t = parse("[x==john : e|p==man(x) : t]")
    assert merge(s, t) == parse("[head==x : e|x==john : e|p==man(x) : t]")
    assert merge(BOTTOM, t) == BOTTOM
    # nested record types merge recursively, right winning inside
    a = R(("r", R(("x", E), ("y", E))))
    b = R(("r", R(("x", Singleton(E, Const("o1"))))))
    assert merge(a, b) == R(("r", R(("y", E), ("x", Singleton(E, Const("o1"))))))
    # a side that is not a record type leaves the merge unevaluated
    assert str(merge(Var("R"), t)) == "(@R ++ [x==john : e|p==man(x) : t])"
