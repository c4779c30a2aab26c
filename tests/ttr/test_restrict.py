"""Laws of ttr.restrict."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.ttr.test_of_type import witnesses_of
from ttr.canonical import path_heads
from ttr.errors import TTRError
from ttr.of_type import of_type
from ttr.restrict import dependencies, remove, restrict
from ttr.strategies import record_types
from ttr.types import Apply, Const, E, Lambda, Path, PType, RecordType, Singleton, Term, Type, Var


@st.composite
def types_and_labels(draw: st.DrawFn) -> tuple[RecordType, set[str]]:
    rt = draw(record_types(max_fields=6, max_depth=1))
    labels = draw(st.sets(st.sampled_from(rt.labels))) if rt.labels else set()
    return rt, labels


@given(types_and_labels())
def test_remove_drop_is_supertype(case: tuple[RecordType, set[str]]) -> None:
    from ttr.subtype import is_subtype

    rt, labels = case
    out = remove(rt, labels)
    assert is_subtype(rt, out)
    assert not set(out.labels) & labels


def _free_heads(t: Type | Term, bound: frozenset[str] = frozenset()) -> set[str]:
    """Path heads not bound by an inner record type (independent of ttr.restrict)."""
    if isinstance(t, Path):
        return set() if t.labels[0] in bound else {t.labels[0]}
    if isinstance(t, (PType, Apply)):
        return set().union(*(_free_heads(a, bound) for a in t.args))
    if isinstance(t, Singleton):
        return _free_heads(t.base, bound) | _free_heads(t.value, bound)
    if isinstance(t, RecordType):
        inner = bound | set(t.labels)
        return set().union(*(_free_heads(f.type, inner) for f in t.fields))
    return set()


@given(types_and_labels())
def test_remove_drop_leaves_no_dangling_paths(case: tuple[RecordType, set[str]]) -> None:
    rt, labels = case
    out = remove(rt, labels)
    for f in out.fields:
        assert (_free_heads(f.type) & set(rt.labels)) <= set(out.labels)
    # the conservative (unscoped) reading agrees whenever no nested label shadows
    if not any(isinstance(f.type, RecordType) for f in rt.fields):
        for f in out.fields:
            assert (path_heads(f.type) & set(rt.labels)) <= set(out.labels)


@given(st.data(), types_and_labels())
def test_remove_inline_keeps_witnesses(
    data: st.DataObject, case: tuple[RecordType, set[str]]
) -> None:
    rt, labels = case
    r, m = data.draw(witnesses_of(rt))
    out = remove(rt, labels, on_dependents="inline")
    assert not set(out.labels) & labels
    assert of_type(r, out, m)


@given(types_and_labels())
def test_remove_error_iff_dependents(case: tuple[RecordType, set[str]]) -> None:
    rt, labels = case
    dropped = remove(rt, labels)
    if set(rt.labels) - set(dropped.labels) == labels:
        assert remove(rt, labels, on_dependents="error") == dropped
    else:
        with pytest.raises(TTRError, match="dependent"):
            remove(rt, labels, on_dependents="error")


@given(types_and_labels())
def test_remove_keep_removes_exactly(case: tuple[RecordType, set[str]]) -> None:
    rt, labels = case
    out = remove(rt, labels, on_dependents="keep")
    assert out.fields == tuple(f for f in rt.fields if f.label not in labels)


@given(record_types(max_depth=1))
def test_restrict_to_all_labels_is_identity(rt: RecordType) -> None:
    assert restrict(rt, rt.labels) == rt
    assert remove(rt, ()) == rt


@given(types_and_labels())
def test_restrict_is_remove_of_the_complement(case: tuple[RecordType, set[str]]) -> None:
    rt, labels = case
    assert restrict(rt, labels) == remove(rt, set(rt.labels) - labels)


def test_dependencies_respect_scoping() -> None:
    rt = RecordType.of(
        ("x", E),
        ("y", E),
        ("r", RecordType.of(("y", E), ("p", PType("near", (Path.of("x"), Path.of("y")))))),
        ("f", Lambda("x", None, RecordType.of(("q", PType("red", (Path.of("x.head"),)))))),
        ("g", Var("y")),
    )
    assert dependencies(rt) == {
        "x": frozenset(),
        "y": frozenset(),
        "r": frozenset({"x"}),
        "f": frozenset(),
        "g": frozenset(),
    }
    assert remove(rt, {"x"}).labels == ("y", "f", "g")


def test_remove_inline_follows_chains_of_manifest_fields() -> None:
    rt = RecordType.of(
        ("x", Singleton(E, Const("o1"))),
        ("head", Singleton(E, Path.of("x"))),
        ("y", E),
        ("z", Singleton(E, Path.of("y"))),
        ("p", PType("near", (Path.of("head"), Path.of("z")))),
        ("q", PType("red", (Path.of("y"),))),
    )
    assert remove(rt, {"x", "head", "z"}, on_dependents="inline") == RecordType.of(
        ("y", E),
        ("p", PType("near", (Const("o1"), Path.of("y")))),
        ("q", PType("red", (Path.of("y"),))),
    )
    # y is not manifest: what reads it goes, with drop semantics
    assert remove(rt, {"y"}, on_dependents="inline").labels == ("x", "head")
    with pytest.raises(TTRError, match="unknown"):
        remove(rt, {"y"}, on_dependents="bogus")  # type: ignore[arg-type]
