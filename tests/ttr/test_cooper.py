"""ttr.cooper: Cooper's notation, read back by ``ttr.parse`` (round trip), records too."""

from __future__ import annotations

from hypothesis import given

from tests.ttr.notation_strategies import types
from ttr.cooper import to_cooper
from ttr.parse import parse
from ttr.records import Proof, Record
from ttr.strategies import record_types
from ttr.types import RecordType, Type


@given(record_types(max_depth=2))
def test_cooper_round_trip(t: RecordType) -> None:
    assert parse(to_cooper(t)) == t


@given(types())
def test_cooper_round_trip_every_type_class(t: Type) -> None:
    assert parse(to_cooper(t)) == t


def test_cooper_notation() -> None:
    t = parse("[x==john : e|head==x : e|c1==man(x) : t|r : [y : e]]")
    assert to_cooper(t) == "[x = john : e, head = x : e, c1 : man(x), r : [y : e]]"
    assert to_cooper(parse("r:[x : e]^[c==man(r.x) : t]")) == "λr:[x : e] . [c : man(r.x)]"
    assert to_cooper(parse("((A && B) || (C -> Top)) ++ Bot")) == "(((A ∧ B) ∨ (C → ⊤)) ∧. ⊥)"
    # a singleton of t holding an application is kept apart from a ptype field
    assert to_cooper(parse("[l : t_{f(x)}|x : e]")) == "[l : t_{f(x)}, x : e]"


def test_cooper_records() -> None:
    r = Record.of(x="john", c1=Proof("man", ("john",)), r=Record.of(y="o2"))
    assert to_cooper(r) == "[x = john, c1 = man(john), r = [y = o2]]"
