"""ttr.latex: the paper's \\ttrnode macros, plain arrays for MathJax, names set as words,
escaping, records, Jupyter."""

from __future__ import annotations

from hypothesis import given

from tests.ttr.notation_strategies import types
from ttr.latex import TTRNODE_DEFINITION, to_latex
from ttr.parse import parse, parse_field, parse_term
from ttr.records import Proof, Record
from ttr.types import RecordType, Type


def test_seed_example() -> None:
    # the seed paper's own figure, its names set as words
    assert to_latex(parse("[x==o1 : e|p2==red(x) : t]")) == (
        r"\ttrnode{}{x_{=\mathit{o1}} & e\\ \mathit{p2} & \mathit{red}(x)}"
    )


def test_names_are_words_single_letters_italic() -> None:
    assert to_latex(parse("[x : e|head==x : e|c1==man(x) : t]")) == (
        r"\ttrnode{}{x & e\\ \mathit{head}_{=x} & e\\ \mathit{c1} & \mathit{man}(x)}"
    )
    assert to_latex(parse("[x : Ind]")) == r"\ttrnode{}{x & \mathit{Ind}}"


def test_empty_and_nested() -> None:
    assert to_latex(RecordType.EMPTY) == r"\ttrnode{}{}"
    assert to_latex(parse("[r : [x : e]]")) == r"\ttrnode{}{r & \ttrnode{}{x & e}}"


def test_dependent_manifest_with_an_application_as_in_the_paper() -> None:
    # the paper's l_{3=p(l_2)} : T_3
    assert to_latex(parse("[l3==p(l2) : T3]")) == (
        r"\ttrnode{}{\mathit{l3}_{=p(\mathit{l2})} & \mathit{T3}}"
    )


def test_operators() -> None:
    assert to_latex(parse("([x : e] || Top)")) == r"(\ttrnode{}{x & e} \vee \top)"
    assert to_latex(parse("(Bot && (e -> t))")) == r"(\bot \wedge (e \rightarrow t))"
    assert to_latex(parse("R^(R ++ [])")) == r"\lambda R.\,(R \mathbin{+\!\!+} \ttrnode{}{})"
    assert to_latex(parse("list(e_{john})")) == r"\mathit{list}({e}_{\mathit{john}})"


def test_terms_fields_and_escaping() -> None:
    assert to_latex(parse_term("subj(e5, x1)")) == r"\mathit{subj}(\mathit{e5}, \mathit{x1})"
    assert to_latex(parse_field("label_x==a_b : e")) == r"\mathit{label\_x}_{=\mathit{a\_b}} & e"
    assert to_latex(parse('"50%"')) == r"\mathit{50\%}"


def test_records_as_arrays() -> None:
    assert to_latex(Record.of(x="o1", p=Proof("red", ("o1",)))) == (
        r"\left[\begin{array}{@{}l@{\ =\ }l@{}} x & \mathit{o1}\\ p & \mathit{red}(\mathit{o1})"
        r"\end{array}\right]"
    )
    assert to_latex(Record.EMPTY) == r"\left[\begin{array}{@{}l@{\ =\ }l@{}}\ \end{array}\right]"


def test_without_macros_for_mathjax() -> None:
    assert to_latex(parse("[x : e]"), macros=False) == (
        r"\left[\begin{array}{@{}l@{\ :\ }l@{}} x & e\end{array}\right]"
    )
    assert r"\ttrnode" not in to_latex(parse("[r : [x : e]]"), macros=False)


def test_repr_latex_for_jupyter() -> None:
    t = parse("[x : e]")
    assert t._repr_latex_() == "$" + to_latex(t, macros=False) + "$"  # type: ignore[attr-defined]
    r = Record.of(x="o1")
    assert r._repr_latex_() == "$" + to_latex(r) + "$"  # type: ignore[attr-defined]


def test_stand_in_macro_definition() -> None:
    assert TTRNODE_DEFINITION.startswith(r"\providecommand{\ttrnode}[2]")


@given(types())
def test_braces_balance(t: Type) -> None:
    text = to_latex(t).replace(r"\{", "").replace(r"\}", "")
    depth = 0
    for ch in text:
        depth += {"{": 1, "}": -1}.get(ch, 0)
        assert depth >= 0
    assert depth == 0
