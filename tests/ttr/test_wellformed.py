"""Laws and examples of ``ttr.wellformed``: free paths and the well-formedness check."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.ttr.notation_strategies import types
from ttr.parse import parse
from ttr.strategies import record_types, subtypes_of, supertypes_of
from ttr.types import Path, PType, RecordType
from ttr.wellformed import Problem, check, free_paths, is_well_formed


@settings(max_examples=30)
@given(st.data())
def test_generated_record_types_are_well_formed(data: st.DataObject) -> None:
    # what the strategies build reads only labels in scope, and so do their relatives
    a = data.draw(record_types(max_depth=2))
    for t in (a, data.draw(subtypes_of(a)), data.draw(supertypes_of(a))):
        assert check(t) == () and free_paths(t) == frozenset()


@given(record_types(max_depth=2), st.sampled_from(["u", "w", "v9"]))
def test_a_path_to_a_new_label_is_free(a: RecordType, name: str) -> None:
    t = a.extend(*RecordType.of(("zz", PType("red", (Path.of(name),)))).fields)
    assert free_paths(t) == {Path.of(name)}
    assert [p.where for p in check(t)] == [("zz",)]


@given(types())
def test_free_paths_are_among_the_problems(t: object) -> None:
    problems = check(t)  # type: ignore[arg-type]
    named = {p.name for p in problems}
    assert {p.labels[0] for p in free_paths(t)} <= named  # type: ignore[arg-type]
    assert is_well_formed(t) == (not problems)  # type: ignore[arg-type]


def test_problems_say_where_and_what() -> None:
    t = parse("[x : e|r : [y : e|q==near(x, z) : t]|s==red(r.w) : t|u==v1 : e|v1==u : e]")
    assert [str(p) for p in check(t)] == [
        "r.q: the path z is bound by no record type or lambda around it",
        "s: the path r.w: no label 'w' there",
        "u: circular manifest fields u, v1",
    ]
    assert check(parse("[x : e|p==red(x.y) : t]"))[0].message == (
        "the path x.y reads 'y' out of a non-record field"
    )


def test_lambdas_bind_and_type_variables_are_checked() -> None:
    assert is_well_formed(parse("R^(R ++ [p==red(R.head) : t])"))
    assert is_well_formed(parse("r:[x : e]^[p==red(r.x) : t]"))
    assert not is_well_formed(parse("r:[x : e]^[p==red(r.y) : t]"))
    assert check(parse("@R1 ++ [x : e]")) == (
        Problem((), "the type variable R1 is bound by no lambda", "R1"),
    )


def test_ill_typed_application() -> None:
    assert not is_well_formed(parse("(R:[x : e]^R) @ [y : e]"))
    assert is_well_formed(parse("(R:[x : e]^R) @ [x==o1 : e]"))
