"""Laws and question-answering examples of ``ttr.unify``."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import nested_labels
from ttr.strategies import (
    record_types,
    relabelled,
    relabellings,
    subtypes_of,
    supertypes_of,
)
from ttr.subtype import is_subtype
from ttr.types import BasicType, Const, E, Path, PType, RecordType, Singleton
from ttr.unify import rename_top_labels, unify

R = RecordType.of
# checks of the strategies and of side properties: fewer examples than the laws
AUXILIARY = settings(max_examples=40)
COLOUR, SHAPE = BasicType("colour"), BasicType("shape")


@AUXILIARY
@given(st.data())
def test_rename_top_labels_agrees_with_the_oracle(data: st.DataObject) -> None:
    t = data.draw(record_types())
    renamed, mapping = data.draw(relabellings(t))
    assert rename_top_labels(t, mapping) == renamed


@given(st.data())
def test_unify_specific_is_below_general(data: st.DataObject) -> None:
    scene = data.draw(record_types())
    question = data.draw(relabelled(data.draw(supertypes_of(scene))))
    u = unify(question, scene)
    assert u is not None and u.general_first
    if not set(u.relabelling.values()) & nested_labels(question):  # no capture by renaming
        assert is_subtype(scene, rename_top_labels(question, u.relabelling))
    assert is_subtype(scene, u.answer, relabel=True)
    assert is_subtype(u.answer, question, relabel=True)
    assert u.type == scene


@AUXILIARY
@given(record_types())
def test_unify_with_itself_is_identity(a: RecordType) -> None:
    u = unify(a, a)
    assert u is not None
    assert dict(u.relabelling) == {label: label for label in a.labels}


@AUXILIARY
@given(st.data())
def test_unify_swaps_roles(data: st.DataObject) -> None:
    general = data.draw(record_types())
    specific = data.draw(subtypes_of(general))
    u = unify(specific, general)
    assert u is not None
    if not is_subtype(general, specific):
        assert not u.general_first


def scene() -> RecordType:
    return R(
        ("x1", Singleton(E, Const("o1"))),
        ("c1", Singleton(COLOUR, Const("red"))),
        ("s1", Singleton(SHAPE, Const("square"))),
        ("p1", PType("colour_of", (Path.of("x1"), Path.of("c1")))),
        ("p2", PType("shape_of", (Path.of("x1"), Path.of("s1")))),
        ("x2", Singleton(E, Const("o2"))),
        ("c2", Singleton(COLOUR, Const("blue"))),
        ("s2", Singleton(SHAPE, Const("circle"))),
        ("p3", PType("colour_of", (Path.of("x2"), Path.of("c2")))),
        ("p4", PType("shape_of", (Path.of("x2"), Path.of("s2")))),
    )


def test_what_colour_is_the_circle() -> None:
    q = R(
        ("x", E),
        ("c", COLOUR),
        ("s", Singleton(SHAPE, Const("circle"))),
        ("p", PType("colour_of", (Path.of("x"), Path.of("c")))),
        ("q", PType("shape_of", (Path.of("x"), Path.of("s")))),
    )
    u = unify(q, scene())
    assert u is not None
    assert u.bindings["c"] == Const("blue") and u.bindings["x"] == Const("o2")
    assert "c" in u.unrestricted and "s" not in u.unrestricted
    assert u.answer.index["c"] == Singleton(COLOUR, Const("blue"))


def test_unanswerable_question() -> None:
    q = R(
        ("x", E),
        ("s", Singleton(SHAPE, Const("star"))),
        ("q", PType("shape_of", (Path.of("x"), Path.of("s")))),
    )
    assert unify(q, scene()) is None
