"""Laws of ttr.decompose: atomic judgements and rebuilding a record type from them."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.ttr.test_of_type import witnesses_of
from tests.ttr.test_relabel import nested_record_types
from ttr.decompose import BASIC, PTYPE, AtomicJudgement, atomic_types, from_atomic, ptype_judgements
from ttr.errors import TTRError
from ttr.flatten import flatten, flatten_record
from ttr.of_type import evaluate_term
from ttr.records import Record
from ttr.strategies import record_types
from ttr.types import (
    CN,
    Apply,
    BasicType,
    Const,
    E,
    JoinType,
    ListType,
    MeetType,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
)

consts = st.sampled_from([Const("o1"), Const("o2"), Const("john")])


@st.composite
def ground_judgements(draw: st.DrawFn) -> list[AtomicJudgement]:
    """Judgements about constants only, as learning produces them."""
    out: list[AtomicJudgement] = []
    for _ in range(draw(st.integers(0, 6))):
        kind = draw(st.sampled_from(["basic", "unary", "binary", "functor"]))
        if kind == "basic":
            out.append(AtomicJudgement(draw(st.sampled_from(["e", "cn"])), (draw(consts),), BASIC))
        elif kind == "unary":
            out.append(AtomicJudgement(draw(st.sampled_from(["red", "square"])), (draw(consts),)))
        elif kind == "binary":
            out.append(AtomicJudgement("near", (draw(consts), draw(consts))))
        else:
            out.append(AtomicJudgement("shape", (draw(consts),), "cn"))
    return out


@given(ground_judgements())
def test_from_atomic_round_trip(js: list[AtomicJudgement]) -> None:
    assert set(atomic_types(from_atomic(js))) == set(js)


def _reads_only_objects(rt: RecordType) -> bool:
    from ttr.canonical import path_heads

    objects = {f.label for f in rt.fields if isinstance(f.type, (BasicType, Singleton))}
    return all(path_heads(f.type) <= objects for f in rt.fields)


@given(record_types(max_depth=0).filter(_reads_only_objects))
def test_type_below_its_atomic_rebuild(rt: RecordType) -> None:
    from ttr.subtype import is_subtype

    rebuilt = from_atomic(atomic_types(rt))
    assert is_subtype(rt, rebuilt, relabel=True)


def _ground(term: Term, flat: RecordType, record: Record) -> object:
    return evaluate_term(term, ((flat, record),))


@given(st.data(), nested_record_types())
def test_atomic_judgements_hold_of_witnesses(data: st.DataObject, rt: RecordType) -> None:
    r, m = data.draw(witnesses_of(rt))
    assert isinstance(r, Record)
    flat, fr = flatten(rt), flatten_record(r, rt)
    for j in atomic_types(rt):
        args = tuple(_ground(a, flat, fr) for a in j.args)
        if j.sort == PTYPE:
            assert m.holds(j.pred, args)
        elif j.sort == BASIC:
            assert m.witnesses_basic(args[0], j.pred)
        else:
            assert m.witnesses_basic((j.pred, args), j.sort)


@given(record_types(max_depth=1), record_types(max_depth=1))
def test_atomic_types_of_a_meet_are_both_sides(a: RecordType, b: RecordType) -> None:
    both = set(atomic_types(MeetType(a, b)))
    assert both == set(atomic_types(a)) | set(atomic_types(b))


def test_atomic_types_of_the_paper_example() -> None:
    rt = RecordType.of(
        ("x", Singleton(E, Const("o1"))),
        ("p", PType("red", (Path.of("x"),))),
        ("p2", PType("square", (Path.of("x"),))),
    )
    assert ptype_judgements(rt) == (
        AtomicJudgement("red", (Const("o1"),)),
        AtomicJudgement("square", (Const("o1"),)),
    )
    dylan = RecordType.of(
        ("x", E),
        ("head", Singleton(E, Path.of("x"))),
        ("pred", Singleton(CN, Apply("square", (Path.of("x"),)))),
        ("p", PType("red", (Path.of("head"),))),
        (
            "r",
            RecordType.of(
                ("y", Singleton(E, Const("o2"))), ("q", PType("near", (Path.of("x"), Path.of("y"))))
            ),
        ),
    )
    assert atomic_types(dylan) == (
        AtomicJudgement("e", (Path.of("x"),), BASIC),
        AtomicJudgement("square", (Path.of("x"),), "cn"),
        AtomicJudgement("red", (Path.of("x"),)),
        AtomicJudgement("e", (Const("o2"),), BASIC),
        AtomicJudgement("near", (Path.of("x"), Const("o2"))),
    )
    assert [str(j) for j in atomic_types(dylan)][:2] == ["x : e", "square(x) : cn"]


def test_decomposition_refuses_non_conjunctive_types() -> None:
    with pytest.raises(TTRError, match="not a conjunction"):
        atomic_types(RecordType.of(("x", JoinType(E, CN))))
    with pytest.raises(TTRError, match="not a conjunction"):
        atomic_types(RecordType.of(("x", ListType(E))))
    with pytest.raises(TTRError, match="not a record type"):
        atomic_types(E)
    with pytest.raises(TTRError, match="no basic-type judgement"):
        from_atomic([AtomicJudgement("red", (Path.of("x"),))])
    with pytest.raises(TTRError, match="one object"):
        from_atomic([AtomicJudgement("e", (Const("o1"), Const("o2")), BASIC)])


def test_from_atomic_with_variables() -> None:
    js = [
        AtomicJudgement("e", (Path.of("x"),), BASIC),
        AtomicJudgement("cn", (Path.of("x"),), BASIC),
        AtomicJudgement("square", (Path.of("x"),), "cn"),
        AtomicJudgement("near", (Path.of("x"), Const("o2"))),
    ]
    assert from_atomic(js) == RecordType.of(
        ("x1", E),
        ("x2", Singleton(CN, Path.of("x1"))),
        ("pred1", Singleton(CN, Apply("square", (Path.of("x1"),)))),
        ("p1", PType("near", (Path.of("x1"), Const("o2")))),
    )
