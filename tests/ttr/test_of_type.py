"""Laws of ttr.of_type, with records and models generated *from* a type (witnesses_of)."""

from __future__ import annotations

from collections.abc import Hashable

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.ttr.helpers import witnesses_of
from ttr.errors import TTRError
from ttr.judgement import Model
from ttr.merge import merge
from ttr.of_type import of_type
from ttr.records import Record
from ttr.strategies import record_types, subtypes_of, supertypes_of
from ttr.types import (
    BOTTOM,
    CN,
    TOP,
    Apply,
    BasicType,
    Bottom,
    Const,
    E,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    T,
    Top,
    Type,
    Var,
)

# ------------------------------------------------------------------------------ laws


@given(st.data(), record_types(max_depth=2))
def test_witnesses_of_generates_witnesses(data: st.DataObject, t: RecordType) -> None:
    r, m = data.draw(witnesses_of(t))
    assert of_type(r, t, m)


@given(st.data(), record_types(max_depth=1))
def test_soundness_against_witnesses(data: st.DataObject, t: RecordType) -> None:
    from ttr.subtype import is_subtype

    a: Type = data.draw(subtypes_of(t))
    b: Type = data.draw(supertypes_of(t))
    other = data.draw(record_types(max_fields=3, max_depth=0))
    if data.draw(st.booleans()):
        a = MeetType(a, other)  # a meet is below each side
    if data.draw(st.booleans()):
        b = JoinType(other, b)  # a join is above each side
    assert is_subtype(a, t) and is_subtype(t, b) and is_subtype(a, b)
    r, m = data.draw(witnesses_of(a))
    assert of_type(r, a, m)
    assert of_type(r, t, m)
    assert of_type(r, b, m)


@given(st.data(), record_types(max_depth=1), record_types(max_depth=1))
def test_meet_is_judged_as_both_sides(data: st.DataObject, a: RecordType, b: RecordType) -> None:
    # witnesses of the meet, built by extending a witness of a to b (which can fail when
    # a manifest field of a copied a record that b then extends), and of a alone
    r, m = data.draw(st.one_of(witnesses_of(MeetType(a, b)), witnesses_of(a)))
    assert of_type(r, MeetType(a, b), m) == (of_type(r, a, m) and of_type(r, b, m))


@given(st.data(), record_types(max_depth=1), record_types(max_depth=1))
def test_merge_is_judged_as_its_evaluation(
    data: st.DataObject, a: RecordType, b: RecordType
) -> None:
    ab = merge(a, b)
    r, m = data.draw(witnesses_of(ab))
    assert of_type(r, MergeType(a, b), m) == of_type(r, ab, m) is True


# ---------------------------------------------------------------------------- examples

MODEL = Model.of(
    basic={"e": {"o1", "o2", "john"}}, facts={("red", ("o1",)), ("near", ("o1", "o2"))}
)
RED = RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),))))


def test_of_type_basic_and_ptypes() -> None:
    assert of_type("o1", E, MODEL)
    assert not of_type("o9", E, MODEL)
    assert of_type("anything", BasicType("open"), MODEL)
    assert of_type(Record.of(x="o1", p="e1"), RED, MODEL)
    assert not of_type(Record.of(x="o2", p="e1"), RED, MODEL)
    assert not of_type(Record.of(x="o1"), RED, MODEL)  # the proof field is missing
    assert not of_type("o1", RED, MODEL)


def test_of_type_nested_and_dependent() -> None:
    rt = RecordType.of(
        ("x", E),
        ("r", RecordType.of(("y", E), ("p", PType("near", (Path.of("x"), Path.of("y")))))),
        ("head", Singleton(E, Path.of("r.y"))),
    )
    good = Record.of(x="o1", r=Record.of(y="o2", p="s"), head="o2")
    assert of_type(good, rt, MODEL)
    assert not of_type(good.set("head", "o1"), rt, MODEL)
    assert not of_type(good.set("r", "o2"), rt, MODEL)
    assert not of_type(good.set("r", Record.of(y="o1", p="s")), rt, MODEL)


def test_of_type_singletons_lists_meet_join_top_bottom() -> None:
    john = Singleton(E, Const("john"))
    assert of_type("john", john, MODEL) and not of_type("o1", john, MODEL)
    shape = RecordType.of(("x", E), ("pred", Singleton(CN, Apply("square", (Path.of("x"),)))))
    assert of_type(Record.of(x="o1", pred=("square", ("o1",))), shape, MODEL)
    assert not of_type(Record.of(x="o1", pred=("square", ("o2",))), shape, MODEL)
    assert of_type(("o1", "o2"), ListType(E), MODEL) and of_type((), ListType(E), MODEL)
    assert not of_type(("o1", "o9"), ListType(E), MODEL) and not of_type("o1", ListType(E), MODEL)
    assert of_type("john", MeetType(E, john), MODEL) and not of_type("o1", MeetType(E, john), MODEL)
    assert of_type("o1", JoinType(john, E), MODEL) and not of_type("o9", JoinType(john, E), MODEL)
    assert of_type("o9", TOP, MODEL) and not of_type("o1", BOTTOM, MODEL)


def test_of_type_consults_judges() -> None:
    class Square:
        def degree(self, pred: str, args: tuple[Hashable, ...]) -> float | None:
            return {"o1": 0.9, "o2": 0.2}.get(str(args[0])) if pred == "square" else None

    m = MODEL.with_judge(Square())
    sq = RecordType.of(("x", E), ("p", PType("square", (Path.of("x"),))))
    assert of_type(Record.of(x="o1", p="e"), sq, m)
    assert not of_type(Record.of(x="o2", p="e"), sq, m)


def test_of_type_merges_and_applications() -> None:
    f = Lambda(
        "R", None, MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),)))))
    )
    from ttr.types import Application

    arg = RecordType.of(("x", E), ("head", Singleton(E, Path.of("x"))))
    assert of_type(Record.of(x="o1", head="o1", p="e"), Application(f, arg), MODEL)
    assert not of_type(Record.of(x="o2", head="o2", p="e"), Application(f, arg), MODEL)


def test_of_type_refuses_what_is_not_a_type_of_objects() -> None:
    with pytest.raises(TTRError, match="lambda"):
        of_type("o1", Lambda("R", None, Var("R")), MODEL)
    with pytest.raises(TTRError, match="variable"):
        of_type("o1", Var("R"), MODEL)
    with pytest.raises(TTRError, match="function"):
        of_type("o1", FunctionType(E, T), MODEL)
    with pytest.raises(TTRError, match="not bound"):
        of_type(Record.of(p="e"), RecordType.of(("p", PType("red", (Path.of("x"),)))), MODEL)
    with pytest.raises(TTRError, match="reduce"):
        of_type(Record.EMPTY, MergeType(Var("R"), RecordType.EMPTY), MODEL)


def test_top_and_bottom_classes_are_covered() -> None:
    assert isinstance(TOP, Top) and isinstance(BOTTOM, Bottom)
