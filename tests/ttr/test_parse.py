"""ttr.parse: DyLan's notation read exactly, the readable notation, errors with hints, and
the laws: round trip through the DyLan printer, only TTRSyntaxError on arbitrary text."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.ttr.notation_strategies import terms, types
from ttr.depth import depth
from ttr.errors import TTRError, TTRSyntaxError
from ttr.lexer import MAX_CHAIN
from ttr.parse import MAX_DEPTH, is_dylan_variable, parse, parse_field, parse_term
from ttr.printing import to_dylan
from ttr.strategies import record_types
from ttr.types import (
    BOTTOM,
    CN,
    ES,
    TOP,
    Application,
    Apply,
    BasicType,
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
    Var,
)
from ttr.wellformed import check


def rt(*pairs: tuple[str, object]) -> RecordType:
    return RecordType.of(*pairs)  # type: ignore[arg-type]


def p(dotted: str) -> Path:
    return Path.of(dotted)


# ------------------------------------------------------------------ DyLan, read exactly


def test_manifest_dependent_and_ptype_fields() -> None:
    assert parse("[x==john : e|head==x : e|p==man(x) : t]") == rt(
        ("x", Singleton(E, Const("john"))),
        ("head", Singleton(E, p("x"))),
        ("p", PType("man", (p("x"),))),
    )


def test_lambda_over_merge() -> None:
    assert parse("R1^(R1 ++ [p==red(R1.head):t])") == Lambda(
        "R1", None, MergeType(Var("R1"), rt(("p", PType("red", (p("R1.head"),)))))
    )


def test_curried_lambdas() -> None:
    text = "R1^R2^(R1 ++ (R2 ++ [head==R2.head : e|p3==subj(R1.head, head) : t]))"
    body = rt(
        ("head", Singleton(E, p("R2.head"))),
        ("p3", PType("subj", (p("R1.head"), p("head")))),
    )
    assert parse(text) == Lambda(
        "R1", None, Lambda("R2", None, MergeType(Var("R1"), MergeType(Var("R2"), body)))
    )


def test_disjunction_is_a_join() -> None:
    assert parse("( [x : e] || [y==john : es] )") == JoinType(
        rt(("x", E)), rt(("y", Singleton(ES, Const("john"))))
    )


def test_meet_function_list_top_bottom() -> None:
    assert parse("([x : e] && [])") == MeetType(rt(("x", E)), RecordType.EMPTY)
    assert parse("([x : e] -> Top)") == FunctionType(rt(("x", E)), TOP)
    assert parse("list(Bot)") == ListType(BOTTOM)
    assert parse("e_{john}") == Singleton(E, Const("john"))
    assert parse("((R^R) @ [])") == Application(Lambda("R", None, Var("R")), RecordType.EMPTY)


def test_precedence_and_associativity() -> None:
    a, b, c = BasicType("A"), BasicType("B"), BasicType("C")
    assert parse("A -> B -> C") == FunctionType(a, FunctionType(b, c))
    assert parse("A ++ B ++ C") == MergeType(MergeType(a, b), c)
    assert parse("A || B && C") == JoinType(a, MeetType(b, c))


def test_nested_record_types_and_long_paths() -> None:
    assert parse("[r : [x : e|y : e]|p==near(r.x, r.y) : t]") == rt(
        ("r", rt(("x", E), ("y", E))),
        ("p", PType("near", (p("r.x"), p("r.y")))),
    )
    assert parse_term("r.l1.l2") == Path(("r", "l1", "l2"))


def test_manifest_application_value_of_a_non_t_type() -> None:
    assert parse("[pred1==shape(x11) : cn]") == rt(
        ("pred1", Singleton(CN, Apply("shape", (p("x11"),))))
    )


def test_empty_record_type_and_spacing() -> None:
    assert parse("[]") == RecordType.EMPTY
    assert parse("  [ x :e | y== x :es ]  ") == rt(("x", E), ("y", Singleton(ES, p("x"))))


def test_lexical_action_formulas() -> None:
    # as they stand in DyLan grammar files: metavariables, epsilon terms, a record variable
    text = "R^[r:R | x1==(iota, r.head, r):e | head==x1:e]"
    t = parse(text)
    assert str(t) == "R^[r : R|x1==(iota, r.head, r) : e|head==x1 : e]"
    assert t == Lambda(
        "R",
        None,
        rt(
            ("r", Var("R")),
            ("x1", Singleton(E, Apply("", (Const("iota"), p("r.head"), p("r"))))),
            ("head", Singleton(E, p("x1"))),
        ),
    )
    assert parse("[x==NAME:e|p==CLASS(x):t]") == rt(
        ("x", Singleton(E, Const("NAME"))), ("p", PType("CLASS", (p("x"),)))
    )


def test_lambda_with_domain() -> None:
    assert parse("R:[x : e]^(R ++ [y==R.x : e])") == Lambda(
        "R", rt(("x", E)), MergeType(Var("R"), rt(("y", Singleton(E, p("R.x")))))
    )


# ------------------------------------------------------------------------------ names


def test_names_labels_and_dylan_variables_are_paths_others_constants() -> None:
    # `agent` is a label here, so a path; `this`/`o1` are constants; x5 looks like a variable
    assert parse("[agent : e|p==run(agent, this, o1, x5) : t]") == rt(
        ("agent", E), ("p", PType("run", (p("agent"), Const("this"), Const("o1"), p("x5"))))
    )


def test_label_defined_in_another_merged_record_is_a_path() -> None:
    t = parse("([colour==red : cn] ++ [p==attr(colour) : t])")
    assert isinstance(t, MergeType)
    assert t.right == rt(("p", PType("attr", (p("colour"),))))


def test_escapes() -> None:
    assert parse_term('"x1"') == Const("x1")
    assert parse_term("@john") == Path(("john",))
    assert parse('"Top"') == BasicType("Top")
    assert parse("@R") == Var("R")
    assert parse('[p=="list"(x) : t]') == rt(("p", PType("list", (p("x"),))))


def test_is_dylan_variable() -> None:
    assert all(map(is_dylan_variable, ["x", "e12", "R", "R2", "head", "reftime", "pred3"]))
    assert not any(map(is_dylan_variable, ["o1", "i", "john", "this", "xy", "Top"]))


# ------------------------------------------------------------------ readable notation


READABLE = """
# the man John
[ x    = john : e
  head = x : e        # dependent
  p    : man(x)

  r    : [ y : e
           q : near(x, y) ]
]
"""


def test_readable_notation() -> None:
    assert parse(READABLE) == rt(
        ("x", Singleton(E, Const("john"))),
        ("head", Singleton(E, p("x"))),
        ("p", PType("man", (p("x"),))),
        ("r", rt(("y", E), ("q", PType("near", (p("x"), p("y")))))),
    )


def test_line_breaks_inside_parentheses_do_not_separate_fields() -> None:
    text = "[f : ([x : e]\n      || [y : e])\n g : e]"
    assert parse(text) == rt(("f", JoinType(rt(("x", E)), rt(("y", E)))), ("g", E))


def test_parse_field_and_term() -> None:
    assert parse_field("x = john : e") == Field("x", Singleton(E, Const("john")))
    assert parse_field("p : red(x)") == Field("p", PType("red", (p("x"),)))
    assert parse_term("shape(x11)") == Apply("shape", (p("x11"),))


def test_ptype_field_written_either_way_is_the_same() -> None:
    assert parse("[x : e|p==red(x) : t]") == parse("[x : e|p : red(x)]")


# ----------------------------------------------------------------------------- errors


def error(text: str) -> TTRSyntaxError:
    with pytest.raises(TTRSyntaxError) as info:
        parse(text)
    return info.value


def test_error_carries_place_line_and_caret() -> None:
    err = error("[x : e|\n p==man(x)]")
    assert (err.line, err.column) == (2, 11)
    assert err.offending_line == " p==man(x)]"
    rendered = str(err).splitlines()
    assert rendered[0].startswith("<string>:2:11: ")
    assert rendered[2] == "    " + " " * 10 + "^"
    assert isinstance(err, TTRError)


def test_error_names_the_source() -> None:
    with pytest.raises(TTRSyntaxError, match=r"^lexicon\.txt:1:4: "):
        parse("[x e]", source="lexicon.txt")


@pytest.mark.parametrize(
    ("text", "message", "hint"),
    [
        ("[x : e", "unclosed '['", "unbalanced brackets"),
        ("[x : e]]", "unmatched ']'", "unbalanced brackets"),
        ("[p : red(x]", "'(' closed by ']'", "unbalanced brackets"),
        ("[x e]", "expected ':' after the label", "label : type"),
        ("[x==john]", "expected ':' and a type", "label==value : type"),
        ("[x : e = john]", "unexpected '='", "right after the label"),
        ("[x : e|]", "stray '|' after the last field", "single '|'"),
        ("[|x : e]", "stray '|' before the first field", "single '|'"),
        ("[x : e||y : e]", "'||' inside a record type", "single '|'"),
        ("[x : e| |y : e]", "two separators in a row", "single '|'"),
        ("[x : e] | [y : e]", "unexpected '|'", "(A || B)"),
        ("[x : e y : e]", "expected '|' or ']'", "single '|'"),
        ("[x : e|x : t]", "duplicate label 'x'", "own label"),
        ("[x : e>t]", "unexpected character '>'", "DS types"),
        ("x : e", "unexpected end of input", "in brackets"),
        ("", "empty input", "for example"),
    ],
)
def test_common_mistakes_get_specific_hints(text: str, message: str, hint: str) -> None:
    err = error(text)
    assert message in err.message
    assert err.hint is not None and hint in err.hint


def test_caret_points_at_the_unclosed_bracket() -> None:
    err = error("[x : e|\n r : list(e]")
    assert (err.line, err.column) == (2, 10)
    assert err.message.startswith("'(' closed by ']'")


# ------------------------------------------------------------------------------- laws


@given(record_types(max_depth=2))
def test_dylan_round_trip(t: RecordType) -> None:
    assert parse(to_dylan(t)) == t
    assert parse(str(t)) == t


@given(types())
def test_dylan_round_trip_every_type_class(t: object) -> None:
    assert parse(to_dylan(t)) == t  # type: ignore[arg-type]


@given(terms())
def test_term_round_trip(term: object) -> None:
    assert parse_term(to_dylan(term)) == term  # type: ignore[arg-type]


_NOTATION = st.sampled_from(
    list('[]()|:=^.,@_{}"#\n xyRpeλ∧∨→⊤⊥')
    + ["==", "++", "||", "&&", "->", "list(", "Top", "head", "∧."]
)


@given(st.one_of(st.text(), st.lists(_NOTATION, max_size=30).map("".join)))
def test_parse_raises_only_syntax_errors(text: str) -> None:
    for read in (parse, parse_term, parse_field, lambda x: parse(x, strict=True)):
        try:
            read(text)
        except TTRSyntaxError as err:
            assert err.line >= 1 and err.column >= 1


@given(st.one_of(record_types(max_depth=2), types()))
def test_parse_strict_accepts_exactly_the_well_formed(t: object) -> None:
    text = to_dylan(t)  # type: ignore[arg-type]
    if check(parse(text)):
        with pytest.raises(TTRSyntaxError):
            parse(text, strict=True)
    else:
        assert parse(text, strict=True) == t


# ------------------------------------------------------------------ Cooper's notation


def test_cooper_notation_reads_as_the_same_types() -> None:
    assert parse("[x = john : e, c1 : man(x)]") == parse("[x==john : e|c1==man(x) : t]")
    assert parse("λr:[x : e] . [c : man(r.x)]") == parse("r:[x : e]^[c==man(r.x) : t]")
    assert parse("λR . (R ∧. [p : red(R.head)])") == parse("R^(R ++ [p==red(R.head) : t])")
    assert parse("((A ∧ B) ∨ (C → ⊤))") == parse("((A && B) || (C -> Top))")
    assert parse("⊥") == BOTTOM
    # commas inside a ptype's arguments do not separate fields
    assert parse("[p : near(x, y), x : e, y : e]") == parse("[p==near(x, y) : t|x : e|y : e]")


def test_stray_commas_are_errors() -> None:
    with pytest.raises(TTRSyntaxError, match="stray ','"):
        parse("[x : e,, y : e]")
    with pytest.raises(TTRSyntaxError, match="stray ','"):
        parse("[, x : e]")


# ---------------------------------------------------------------------- strictness


def test_strict_names_the_unbound_label_at_its_place() -> None:
    with pytest.raises(TTRSyntaxError) as err:
        parse("[c : man(x)]", strict=True)
    assert (err.value.line, err.value.column) == (1, 10)
    assert "the path x is bound by no record type" in err.value.message
    assert parse("[c : man(x)]") == parse("[c==man(x) : t]")  # open, when not strict
    assert parse("R^[p==red(R.head) : t]", strict=True) is not None


# --------------------------------------------------------------------------- depth


def test_deep_input_is_rejected_naming_the_limit() -> None:
    ok = "[x : e]"
    for _ in range(MAX_DEPTH - 2):
        ok = f"[r : {ok}]"
    assert depth(parse(ok)) == MAX_DEPTH
    with pytest.raises(TTRSyntaxError, match=f"at most {MAX_DEPTH} levels"):
        parse(f"[r : {ok}]")
    with pytest.raises(TTRSyntaxError, match=f"at most {MAX_DEPTH} levels"):
        parse("[" * 300 + "]" * 300)
    with pytest.raises(TTRSyntaxError, match=f"at most {MAX_DEPTH} levels"):
        parse(" ++ ".join(["[x : e]"] * (MAX_DEPTH + 5)))


def test_long_operator_chains_are_rejected_before_parsing() -> None:
    text = " ++ ".join(["[x : e]"] * 20_000)
    with pytest.raises(TTRSyntaxError) as err:
        parse(text)
    # the scanner stops at the operator that makes the chain too long
    assert err.value.column == text.index("++") + 1 + MAX_CHAIN * len("[x : e] ++ ")
    assert parse(" && ".join(["[x : e]"] * 50)) is not None
