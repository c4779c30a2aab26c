"""Laws of ttr.substitute: substitution, beta-reduction and normalisation."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ttr.errors import TTRError
from ttr.merge import merge
from ttr.parse import parse
from ttr.records import Record
from ttr.relabel import names
from ttr.strategies import record_types
from ttr.substitute import (
    apply_to_record,
    beta_reduce,
    manifest_type,
    normalise,
    path_value,
    substitute,
)
from ttr.types import (
    ES,
    Application,
    Apply,
    BasicType,
    Bottom,
    Const,
    E,
    Field,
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
    Top,
    Type,
    Var,
)

# ------------------------------------------------------------------------- strategies


@st.composite
def arguments(draw: st.DrawFn) -> RecordType:
    """DyLan-like arguments: an object, a head equal to it, and more fields."""
    rest = draw(record_types(max_fields=3, max_depth=1))
    rest = RecordType(tuple(f for f in rest.fields if f.label not in ("x1", "head")))
    obj = (
        Singleton(E, draw(st.sampled_from([Const("o1"), Const("john")])))
        if draw(st.booleans())
        else E
    )
    return RecordType((Field("x1", obj), Field("head", Singleton(E, Path.of("x1")))) + rest.fields)


@st.composite
def word_semantics(draw: st.DrawFn, var: str = "R") -> Lambda:
    """``R^(R ++ [...])`` whose added fields read ``R.head`` (DyLan's adjectives, nouns)."""
    added = draw(record_types(max_fields=3, max_depth=1))
    reads = [
        Field(f"p{i}", PType(pred, (Path((var, "head")),)))
        for i, pred in enumerate(
            draw(st.lists(st.sampled_from(["red", "square", "man"]), max_size=2))
        )
    ]
    extra = RecordType(tuple(f for f in added.fields if f.label not in {g.label for g in reads}))
    body: Type = MergeType(Var(var), RecordType(extra.fields + tuple(reads)))
    return Lambda(var, None, body)


def _nodes(t: Type) -> list[Type]:
    out: list[Type] = [t]
    match t:
        case Singleton(base, _):
            out += _nodes(base)
        case RecordType():
            for f in t.fields:
                out += _nodes(f.type)
        case Lambda(_, domain, body):
            out += ([] if domain is None else _nodes(domain)) + _nodes(body)
        case (
            FunctionType(a, b)
            | MergeType(a, b)
            | Application(a, b)
            | MeetType(a, b)
            | JoinType(a, b)
        ):
            out += _nodes(a) + _nodes(b)
        case ListType(element):
            out += _nodes(element)
        case BasicType() | PType() | Var() | Top() | Bottom():
            pass
    return out


# ----------------------------------------------------------------------- substitution


@given(word_semantics(), arguments())
def test_substitute_fresh_is_identity(f: Lambda, value: RecordType) -> None:
    assert "Q" not in names(f.body)
    assert substitute(f.body, "Q", value) == f.body


@given(word_semantics())
def test_substitute_var_round_trip(f: Lambda) -> None:
    assert "S" not in names(f.body)
    there = substitute(f.body, "R", Var("S"))
    assert "R" not in names(there)
    assert substitute(there, "S", Var("R")) == f.body


def test_substitute_respects_binding_and_shadowing() -> None:
    inner = Lambda("R", None, Var("R"))
    assert substitute(inner, "R", RecordType.EMPTY) == inner
    # a record label R shadows the variable R for paths (not for Var nodes)
    shadow = RecordType.of(("R", E), ("p", PType("red", (Path.of("R"),))))
    assert substitute(shadow, "R", RecordType.of(("x", E))) == shadow
    # no capture: the inner S is renamed before R := S goes under it
    out = substitute(Lambda("S", None, MergeType(Var("R"), Var("S"))), "R", Var("S"))
    assert out == Lambda("S1", None, MergeType(Var("S"), Var("S1")))


def test_path_value_follows_manifest_fields() -> None:
    v = RecordType.of(
        ("x", Singleton(E, Const("o1"))),
        ("head", Singleton(E, Path.of("x"))),
        ("y", E),
        ("r", RecordType.of(("z", Singleton(E, Const("o9"))), ("w", E))),
        ("loop", Singleton(E, Path.of("loop"))),
    )
    assert path_value(("head",), v) == Const("o1")
    assert path_value(("y",), v) == Path.of("y")
    assert path_value(("r", "z"), v) == Const("o9")
    assert path_value(("r", "w"), v) == Path.of("r.w")
    assert path_value(("loop",), v) == Path.of("loop")
    with pytest.raises(TTRError):
        path_value(("nope",), v)


def test_path_value_to_label_stays_a_path() -> None:
    """``to_label=True``: the label a chain of manifest paths ends at, never its value."""
    v = RecordType.of(
        ("x", Singleton(E, Const("o1"))),
        ("head", Singleton(E, Path.of("x"))),
        (
            "r",
            RecordType.of(
                ("z", Singleton(E, Const("o9"))),
            ),
        ),
    )
    assert path_value(("head",), v, to_label=True) == Path.of("x")
    assert path_value(("x",), v, to_label=True) == Path.of("x")
    assert path_value(("r", "z"), v, to_label=True) == Path.of("r.z")
    body = MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),)))))
    out = substitute(body, "R", v, to_label=True)
    assert out == MergeType(v, RecordType.of(("p", PType("red", (Path.of("x"),)))))
    with pytest.raises(TTRError):
        path_value(("nope",), v, to_label=True)


# ----------------------------------------------------------------------- beta, normalise


@given(arguments())
def test_beta_reduce_of_identity(a: RecordType) -> None:
    assert beta_reduce(Application(Lambda("R", None, Var("R")), a)) == a


@given(word_semantics(), arguments())
def test_applying_a_word_merges_it_into_its_argument(f: Lambda, a: RecordType) -> None:
    out = normalise(Application(f, a))
    assert isinstance(out, RecordType)
    assert isinstance(f.body, MergeType) and isinstance(f.body.right, RecordType)
    added = substitute(f.body.right, "R", a)
    assert out == merge(a, added)
    # every R.head became what the argument's head denotes
    head = path_value(("head",), a)
    for g in f.body.right.fields:
        if isinstance(g.type, PType) and g.type.args == (Path.of("R.head"),):
            assert out.index[g.label] == PType(g.type.pred, (head,))


@given(st.lists(word_semantics(), min_size=1, max_size=3), arguments())
def test_normalise_is_idempotent(fs: list[Lambda], a: RecordType) -> None:
    t: Type = a
    for f in fs:
        t = Application(f, t)
    once = normalise(t)
    assert normalise(once) == once


@given(st.lists(word_semantics(), min_size=1, max_size=3), arguments())
def test_normalise_leaves_no_record_merges(fs: list[Lambda], a: RecordType) -> None:
    t: Type = a
    for f in fs:
        t = Application(f, t)
    out = normalise(MeetType(t, Lambda("Q", None, Application(fs[0], Var("Q")))))
    for node in _nodes(out):
        if isinstance(node, MergeType):
            assert not (isinstance(node.left, RecordType) and isinstance(node.right, RecordType))
        if isinstance(node, Application):
            assert not (isinstance(node.functor, Lambda) and isinstance(node.argument, RecordType))


def test_normalise_dylan_transitive_verb() -> None:
    # R1^R2^(R1 ++ (R2 ++ [e1 : es|p==subj(e1, R1.head) : t|p1==obj(e1, R2.head) : t]))
    see = Lambda(
        "R1",
        None,
        Lambda(
            "R2",
            None,
            MergeType(
                Var("R1"),
                MergeType(
                    Var("R2"),
                    RecordType.of(
                        ("e1", ES),
                        ("p", PType("subj", (Path.of("e1"), Path.of("R1.head")))),
                        ("p1", PType("obj", (Path.of("e1"), Path.of("R2.head")))),
                    ),
                ),
            ),
        ),
    )
    john = RecordType.of(("x", Singleton(E, Const("john"))), ("head", Singleton(E, Path.of("x"))))
    mary = RecordType.of(("x1", Singleton(E, Const("mary"))), ("head", Singleton(E, Path.of("x1"))))
    out = normalise(Application(Application(see, john), mary))
    assert out == RecordType.of(
        ("x", Singleton(E, Const("john"))),
        ("x1", Singleton(E, Const("mary"))),
        ("head", Singleton(E, Path.of("x1"))),
        ("e1", ES),
        ("p", PType("subj", (Path.of("e1"), Const("john")))),
        ("p1", PType("obj", (Path.of("e1"), Const("mary")))),
    )
    # partially applied: a lambda, normalised under its binder
    half = normalise(Application(see, john))
    assert isinstance(half, Lambda) and half.var == "R2"


def test_beta_reduce_stuck_and_typed() -> None:
    f = Lambda("R", None, RecordType.of(("p", PType("red", (Path.of("R.head"),)))))
    stuck = Application(f, MergeType(Var("Q"), RecordType.EMPTY))
    assert beta_reduce(stuck) == stuck
    assert beta_reduce(Application(Var("F"), RecordType.EMPTY)) == Application(
        Var("F"), RecordType.EMPTY
    )
    typed = Lambda("R", RecordType.of(("head", E)), Var("R"))
    arg = RecordType.of(("head", Singleton(E, Const("o1"))))
    assert beta_reduce(Application(typed, arg)) == arg
    shape = Lambda(
        "R",
        None,
        RecordType.of(("pred", Singleton(BasicType("cn"), Apply("square", (Path.of("R.head"),))))),
    )
    assert normalise(Application(shape, arg)) == RecordType.of(
        ("pred", Singleton(BasicType("cn"), Apply("square", (Const("o1"),))))
    )


# ------------------------------------------------------------------ lambdas and records


@given(record_types(max_fields=4, max_depth=1), st.data())
def test_apply_to_record_is_beta_with_manifest_argument(
    domain: RecordType, data: st.DataObject
) -> None:
    # a dependent type over the domain: a ptype reading each object field of the record
    objects = [f.label for f in domain.fields if isinstance(f.type, BasicType)]
    body = RecordType(
        tuple(Field(f"c{i}", PType("man", (Path(("r", x)),))) for i, x in enumerate(objects))
    )
    f = Lambda("r", domain, body)
    values = {x: data.draw(st.sampled_from(["o1", "o2", "john"])) for x in objects}
    record = Record.from_mapping({**{label: "v" for label in domain.labels}, **values})
    try:
        argument = manifest_type(domain, record)
    except TTRError:
        return  # (a nested record type the flat record does not fill)
    assert apply_to_record(f, record) == normalise(Application(f, argument))


def test_apply_to_record_examples() -> None:
    f = parse("r:[x : e|y : e]^[c==near(r.x, r.y) : t]")
    assert apply_to_record(f, Record.of(x="o1", y="o2")) == parse("[c==near(o1, o2) : t]")
    assert apply_to_record(parse("r^[c==man(r.x) : t]"), Record.of(x="john")) == parse(
        "[c==man(john) : t]"
    )
    with pytest.raises(TTRError, match="no field 'y'"):
        apply_to_record(f, Record.of(x="o1"))
    with pytest.raises(TTRError, match="not an object"):
        apply_to_record(f, Record.of(x="o1", y=("a", "b")))
