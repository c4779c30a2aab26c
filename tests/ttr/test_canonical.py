"""ttr.canonical: canonical values through manifest chains, heads, signatures, normal form."""

from __future__ import annotations

from hypothesis import given

from ttr.canonical import (
    WILD,
    Canonicaliser,
    closed_term,
    distinct_ground,
    normalise,
    path_heads,
    signature,
    singleton_leaves,
)
from ttr.parse import parse
from ttr.strategies import record_types
from ttr.subtype import is_equivalent
from ttr.types import BOTTOM, Const, RecordType


@given(record_types(max_depth=2))
def test_normalise_is_idempotent_and_equivalent(a: RecordType) -> None:
    n = normalise(a)
    assert normalise(n) == n
    assert is_equivalent(a, n)


def test_canonical_values_follow_manifest_chains_and_scopes() -> None:
    rt = parse("[x==john : e|head==x : e|y : e|r : [y==head : e|z : e]]")
    c = Canonicaliser.of(rt)
    assert c.walk((), ("head",)) == ("c", "john")
    assert c.walk((), ("y",)) == ("p", ("y",))
    assert c.walk((), ("r", "y")) == ("c", "john")
    assert c.walk((), ("r", "z")) == ("p", ("r", "z"))
    assert c.canon_path((), ("nowhere",)) == ("f", ("nowhere",))


def test_heads_signatures_and_ground_terms() -> None:
    assert path_heads(parse("[y : e|p==near(x, y) : t|r : [q==red(y) : t]]")) == {"x"}
    assert path_heads(parse("R^(R ++ [p==red(R.head) : t])")) == frozenset()
    assert signature(parse("red(x)")) == ("p", "red", 1)
    assert signature(parse("e_{john}")) == ("b", "e")
    assert signature(parse("(e && t)")) == WILD
    assert closed_term(("a", "shape", (("c", "o1"),))) is not None
    assert closed_term(("p", ("x",))) is None
    assert distinct_ground(("c", "john"), ("a", "shape", (("c", "john"),)))
    assert not distinct_ground(("c", "john"), ("p", ("x",)))
    assert [s.value for s in singleton_leaves(parse("((e_{o2})_{o1} && e)"))] == [
        Const("o1"),
        Const("o2"),
    ]


def test_normal_form_examples() -> None:
    assert str(normalise(parse("[x==john : e|y==x : e|p==man(y) : t]"))) == (
        "[x==john : e|y==john : e|p==man(john) : t]"
    )
    assert str(normalise(parse("[x==y : e|y : e]"))) == "[x : e|y==x : e]"
    assert normalise(parse("[x : (e_{o1} && e_{o2})]")) == BOTTOM
    assert normalise(parse("[r : [x : Bot]]")) == BOTTOM
