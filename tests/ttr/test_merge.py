"""Laws of ``ttr.merge``: asymmetric ``++``, symmetric merge, evaluating merge nodes."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ttr.strategies import record_types, related_pairs, subtypes_of
from ttr.canonical import normalise
from ttr.meet import meet, symmetric_merge
from ttr.merge import merge
from ttr.substitute import evaluate_merges
from ttr.subtype import is_equivalent, is_subtype
from ttr.types import (
    BOTTOM,
    Const,
    E,
    Lambda,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Var,
)

R = RecordType.of
# checks of the strategies and of side properties: fewer examples than the laws
AUXILIARY = settings(max_examples=40)


@st.composite
def overlapping_pairs(draw: st.DrawFn) -> tuple[RecordType, RecordType]:
    base = draw(record_types(min_fields=1))
    return draw(subtypes_of(base)), draw(st.one_of(subtypes_of(base), record_types()))


pairs = st.one_of(related_pairs(), overlapping_pairs())


@given(pairs)
def test_asymmetric_merge_right_side_wins(pair: tuple[RecordType, RecordType]) -> None:
    s, t = pair
    m = merge(s, t)
    assert isinstance(m, RecordType)
    assert set(m.labels) == set(s.labels) | set(t.labels)
    for f in t:
        old = s.get(f.label)
        if isinstance(old, RecordType) and isinstance(f.type, RecordType):
            assert m.get(f.label) == merge(old, f.type)
        else:
            assert m.get(f.label) == f.type
    for f in s:
        if f.label not in t:
            assert m.get(f.label) == f.type
    assert is_subtype(m, t)


@AUXILIARY
@given(record_types(max_depth=2))
def test_merge_with_empty_is_identity(a: RecordType) -> None:
    assert merge(a, RecordType.EMPTY) == a
    assert merge(RecordType.EMPTY, a) == a


@given(pairs)
def test_symmetric_merge_is_normalised_meet(pair: tuple[RecordType, RecordType]) -> None:
    s, t = pair
    sm = symmetric_merge(s, t)
    assert sm == normalise(meet(s, t))
    assert is_equivalent(sm, symmetric_merge(t, s))


@AUXILIARY
@given(pairs)
def test_evaluate_merges_reduces_record_merges(pair: tuple[RecordType, RecordType]) -> None:
    s, t = pair
    assert evaluate_merges(MergeType(s, t)) == merge(s, t)
    nested = R(("r", MergeType(s, t)))
    assert evaluate_merges(nested) == R(("r", merge(s, t)))
    assert evaluate_merges(s) is s


def test_merge_examples() -> None:
    s = R(("x", E), ("head", Singleton(E, Path.of("x"))))
    t = R(("x", Singleton(E, Const("john"))), ("p", PType("man", (Path.of("x"),))))
    assert merge(s, t) == R(("head", Singleton(E, Path.of("x"))), *[(f.label, f.type) for f in t])
    assert merge(BOTTOM, t) == BOTTOM
    lam = Lambda("R", None, MergeType(Var("R"), t))
    assert evaluate_merges(lam) == lam
    # nested record types merge recursively, right winning inside
    a = R(("r", R(("x", E), ("y", E))))
    b = R(("r", R(("x", Singleton(E, Const("o1"))))))
    assert merge(a, b) == R(("r", R(("y", E), ("x", Singleton(E, Const("o1"))))))
