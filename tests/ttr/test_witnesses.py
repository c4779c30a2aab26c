"""Laws of ``ttr.witnesses``: enumeration is sound and complete over a finite model."""

from __future__ import annotations

import itertools
from collections.abc import Hashable

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tests.ttr.helpers import CAPPED
from ttr.errors import TTRError
from ttr.judgement import Model
from ttr.of_type import of_type
from ttr.parse import parse
from ttr.records import Proof, Record, Value
from ttr.strategies import record_types, subtypes_of, supertypes_of
from ttr.types import BasicType, PType, RecordType, Singleton, Type
from ttr.witnesses import record_of, witnesses

OBJECTS = ("o1", "o2", "john")
PREDS = ("red", "man", "square", "near")


@st.composite
def models(draw: st.DrawFn) -> Model:
    basic = {
        name: draw(st.sets(st.sampled_from(OBJECTS), max_size=3))
        for name in ("e", "cn", "es")
        if draw(st.booleans())
    }
    facts = draw(
        st.sets(
            st.one_of(
                st.tuples(st.sampled_from(PREDS), st.tuples(st.sampled_from(OBJECTS))),
                st.tuples(st.just("near"), st.tuples(*[st.sampled_from(OBJECTS)] * 2)),
            ),
            max_size=6,
        )
    )
    return Model.of(basic=basic, facts=facts)


small = record_types(max_fields=4, max_depth=1)
UNIVERSE: tuple[Hashable, ...] = (*OBJECTS, "mary", "shape(john)")


def _candidates(t: Type, frames: dict[str, Value]) -> list[Value]:
    """Everything a field could hold in a record built from the universe (brute force)."""
    match t:
        case RecordType():
            return list(_all_records(t))
        case PType(pred, args):
            return [Proof(pred, tuple(frames.get(str(a), str(a)) for a in args))]
        case Singleton():
            return [*UNIVERSE, *(("shape", (o,)) for o in UNIVERSE)]
        case _:
            return list(UNIVERSE)


def _all_records(t: RecordType) -> list[Record]:
    choices = [_candidates(f.type, {}) for f in t.fields]
    out = []
    for values in itertools.product(*choices):
        out.append(Record(tuple(zip(t.labels, values, strict=True))))
    return out


@CAPPED
@given(small, models())
def test_witnesses_are_sound(t: RecordType, m: Model) -> None:
    for r in itertools.islice(witnesses(t, m, objects=UNIVERSE), 50):
        assert of_type(r, t, m)


@CAPPED
@given(record_types(max_fields=3, max_depth=0), models())
def test_witnesses_are_complete(t: RecordType, m: Model) -> None:
    found = set(witnesses(t, m, objects=UNIVERSE))
    count = 1
    for f in t.fields:
        count *= 1 if isinstance(f.type, (PType, Singleton)) else len(UNIVERSE) + 2
    assume(count <= 400)
    for r in _all_records(t):
        r = _with_proofs(r, t)
        if of_type(r, t, m):
            assert r in found


def _with_proofs(r: Record, t: RecordType) -> Record:
    """``r`` with each ptype field holding the canonical proof of what it states."""
    from ttr.of_type import evaluate_term

    out = r
    for f in t.fields:
        if isinstance(f.type, PType):
            args = tuple(evaluate_term(a, ((t, out),)) for a in f.type.args)
            out = out.set(f.label, Proof(f.type.pred, args))
    return out


@CAPPED
@given(st.data(), models())
def test_witness_of_a_subtype_is_a_witness_of_the_supertype(data: st.DataObject, m: Model) -> None:
    t = data.draw(small)
    a, b = data.draw(subtypes_of(t)), data.draw(supertypes_of(t))
    for r in itertools.islice(witnesses(a, m, objects=UNIVERSE), 30):
        assert of_type(r, t, m) and of_type(r, b, m)


def test_examples() -> None:
    m = Model.of(basic={"e": {"o1", "o2"}}, facts={("red", ("o1",)), ("near", ("o1", "o2"))})
    assert [str(r) for r in witnesses(parse("[x : e|p : red(x)]"), m)] == ["[x=o1|p=red(o1)]"]
    assert len(list(witnesses(parse("[x : e|y : e]"), m))) == 4
    assert list(witnesses(parse("[x : e|r : [y==x : e]]"), m)) == [
        Record.of(x="o1", r=Record.of(y="o1")),
        Record.of(x="o2", r=Record.of(y="o2")),
    ]
    assert list(witnesses(parse("[x : e|p : Bot]"), m)) == []
    assert list(witnesses(BasicType("e"), m)) == ["o1", "o2"]
    # an open basic type ranges over the objects the model mentions, or those given
    assert set(witnesses(parse("[x : ind]"), m)) == {Record.of(x="o1"), Record.of(x="o2")}
    assert list(witnesses(parse("[x : ind]"), m, objects=["a"])) == [Record.of(x="a")]


def test_infinite_or_circular_types_are_refused() -> None:
    m = Model.of()
    for text in ("[x : Top]", "[x : list(e)]", "[x : (e -> e)]", "[x==y : e|y==x : e]"):
        with pytest.raises(TTRError):
            list(witnesses(parse(text), m))


def test_record_of_pins_down_manifest_types() -> None:
    t = parse("[x==o1 : e|r : [y==x : e|p==near(x, y) : t]]")
    r = record_of(t)
    assert r == Record.of(x="o1", r=Record.of(y="o1", p=Proof("near", ("o1", "o1"))))
    with pytest.raises(TTRError, match="leaves its value open"):
        record_of(parse("[x : e]"))
