"""Laws of ttr.relabel: relabel, relabel_nested, FreshLabels, relabel_apart."""

from __future__ import annotations

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import fresh_mappings, nested_record_types
from ttr.alpha import alpha_equivalent
from ttr.errors import TTRError
from ttr.relabel import (
    FreshLabels,
    names,
    prefix_of,
    relabel,
    relabel_apart,
    relabel_nested,
    top_labels,
)
from ttr.strategies import record_types, relabellings, supertypes_of
from ttr.types import (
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


def _inverse(m: dict[str, str]) -> dict[str, str]:
    return {v: k for k, v in m.items()}


# ------------------------------------------------------------------------------ relabel


@given(st.data(), nested_record_types(), st.booleans())
def test_relabel_inverse_is_identity(data: st.DataObject, rt: RecordType, deep: bool) -> None:
    m = data.draw(fresh_mappings(rt, deep))
    assert relabel(relabel(rt, m, deep=deep), _inverse(m), deep=deep) == rt


@given(st.data(), nested_record_types(), st.booleans())
def test_relabel_is_alpha_equivalent(data: st.DataObject, rt: RecordType, deep: bool) -> None:
    m = data.draw(fresh_mappings(rt, deep))
    assert alpha_equivalent(relabel(rt, m, deep=deep), rt, fixed=frozenset())


@given(st.data(), record_types(max_depth=2))
def test_relabel_agrees_with_independent_top_level_renaming(
    data: st.DataObject, rt: RecordType
) -> None:
    renamed, m = data.draw(relabellings(rt))
    assert relabel(rt, m) == renamed


@given(st.data(), record_types(max_depth=1))
def test_relabel_preserves_subtyping(data: st.DataObject, a: RecordType) -> None:
    from ttr.subtype import is_subtype

    b = data.draw(supertypes_of(a))
    assert is_subtype(a, b)
    m = data.draw(fresh_mappings(a))
    assert is_subtype(relabel(a, m), relabel(b, m))


@settings(max_examples=30)
@given(st.data(), nested_record_types())
def test_relabel_nested_is_alpha_equivalent(data: st.DataObject, rt: RecordType) -> None:
    # renaming one nested record type's labels (apart from everything) keeps the meaning up
    # to the renaming, and renaming back restores it
    nested = [f.label for f in rt.fields if isinstance(f.type, RecordType) and f.type.fields]
    assume(nested)
    at = (data.draw(st.sampled_from(nested)),)
    inner = rt.index[at[0]]
    assert isinstance(inner, RecordType)
    used = names(rt)
    m = {label: f"n{i}" for i, label in enumerate(inner.labels) if f"n{i}" not in used}
    out = relabel_nested(rt, at, m)
    assert alpha_equivalent(out, rt, fixed=frozenset())
    assert relabel_nested(out, at, _inverse(m)) == rt


def test_relabel_follows_long_paths_and_leaves_lambda_variables() -> None:
    body = MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),)))))
    lam = Lambda("R", None, body)
    out = relabel(lam, {"p": "p1", "R": "Q", "head": "h"})
    assert out == Lambda(
        "R", None, MergeType(Var("R"), RecordType.of(("p1", PType("red", (Path.of("R.head"),)))))
    )
    typed = Lambda(
        "R", RecordType.of(("x", E)), RecordType.of(("q", PType("red", (Path.of("R.x"),))))
    )
    assert relabel(typed, {"x": "y"}) == Lambda(
        "R", RecordType.of(("y", E)), RecordType.of(("q", PType("red", (Path.of("R.y"),))))
    )


def test_relabel_refuses_capture_and_merging() -> None:
    inner = RecordType.of(("y", E), ("p", PType("red", (Path.of("x"),))))
    rt = RecordType.of(("x", E), ("r", inner))
    with pytest.raises(TTRError, match="captures"):
        relabel(rt, {"x": "y"})
    free = RecordType.of(("x", E), ("p", PType("red", (Path.of("z"),))))
    with pytest.raises(TTRError, match="captures"):
        relabel(free, {"x": "z"})
    with pytest.raises(TTRError, match="merges"):
        relabel(RecordType.of(("x", E), ("y", E)), {"x": "y"})


def test_relabel_leaves_free_references() -> None:
    rt = RecordType.of(("x", E), ("p", PType("near", (Path.of("x"), Path.of("w")))))
    assert relabel(rt, {"x": "x1", "w": "w1"}) == RecordType.of(
        ("x1", E), ("p", PType("near", (Path.of("x1"), Path.of("w"))))
    )


# ------------------------------------------------------------------------ fresh labels


@given(
    st.sets(st.sampled_from([f"{p}{i}" for p in "xep" for i in range(6)])),
    st.lists(st.sampled_from("xepr"), max_size=12),
)
def test_fresh_labels_are_fresh_and_distinct(used: set[str], prefixes: list[str]) -> None:
    pool = FreshLabels.avoiding(used)
    out = []
    for p in prefixes:
        label, pool = pool.fresh(p)
        assert prefix_of(label) == p
        out.append(label)
    assert len(set(out)) == len(out)
    assert not set(out) & used


def test_fresh_labels_pool_is_immutable() -> None:
    pool = FreshLabels.avoiding({"x1"})
    a, _ = pool.fresh("x")
    b, _ = pool.fresh("x")
    assert a == b == "x2"


# ------------------------------------------------------------------------ relabel_apart


@given(nested_record_types(), record_types(max_depth=1))
def test_relabel_apart_is_alpha_equivalent(a: RecordType, b: RecordType) -> None:
    assert alpha_equivalent(relabel_apart(a, b), a)


@given(nested_record_types(), record_types(max_depth=1))
def test_relabel_apart_is_apart(a: RecordType, b: RecordType) -> None:
    out = relabel_apart(a, b)
    assert top_labels(out) & names(b) <= {"head"}
    assert relabel_apart(a, names(b)) == out  # precomputed names give the same renaming


def test_relabel_apart_of_a_word_into_context() -> None:
    ctx = RecordType.of(("x", Singleton(E, Const("o1"))), ("head", Singleton(E, Path.of("x"))))
    word = Lambda(
        "R",
        None,
        MergeType(Var("R"), RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),))))),
    )
    out = relabel_apart(word, ctx)
    assert out == Lambda(
        "R",
        None,
        MergeType(Var("R"), RecordType.of(("x1", E), ("p", PType("red", (Path.of("x1"),))))),
    )
