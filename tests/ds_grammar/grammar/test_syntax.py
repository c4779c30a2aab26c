"""The action-language AST (ds_grammar/grammar/syntax.py): printing, equality, traversal.

Laws:
- ``test_print_parse_roundtrip_label``: ``parse_label(str(l)) == l`` for every label;
- ``test_print_parse_roundtrip_action``: ``parse_action(str(a)) == a`` for atomic actions;
- ``test_print_parse_roundtrip_ite``: ``parse_actions(str(ite)) == (ite,)`` for IF/THEN/ELSE
  values DyLan's line format can express (a nested IF is alone in its branch and, unless
  it is the last thing in the action, has an ELSE);
- ``test_equality_ignores_location``: locations never take part in equality or hashing.
"""

from __future__ import annotations

import attrs
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.modality import Modality
from ds_grammar.grammar.loader import parse_action, parse_actions, parse_label
from ds_grammar.grammar.syntax import (
    Abort,
    AddAxiom,
    AddresseeLabel,
    AssertionLabel,
    BasicDSType,
    BetaReduce,
    BottomLabel,
    BoundVariable,
    CompleteTreeLabel,
    ComputationalAction,
    Conjoin,
    Const,
    CopyContent,
    Delete,
    DoNothing,
    ExistentialLabel,
    FeatureLabel,
    FormulaEqualityLabel,
    FormulaLabel,
    FreshPut,
    FunctionDSType,
    Go,
    GoFirst,
    Grammar,
    GroundToRoot,
    IfThenElse,
    InferSpeechAct,
    LabelConjunction,
    LabelDisjunction,
    LexicalAction,
    LexicalTemplate,
    Location,
    MacroCall,
    Make,
    Merge,
    MetaVariable,
    ModalLabel,
    NegatedLabel,
    PredicateLabel,
    PrevSpeakerLabel,
    Put,
    Requirement,
    SpeakerLabel,
    SpeechActLabel,
    SubsumesLabel,
    SubtypeLabel,
    TreeNodeLabel,
    TTRFormula,
    TTRPut,
    TypeLabel,
    Unreduce,
    walk_actions,
    walk_labels,
)

# --------------------------------------------------------------------------- strategies

metavars = st.sampled_from("VWXYZ").map(MetaVariable)
basic_types = st.sampled_from(["e", "t", "es", "cn", "cnev"]).map(BasicDSType)
ds_types = st.recursive(
    basic_types | metavars,
    lambda inner: st.builds(FunctionDSType, inner, inner),
    max_leaves=5,
)
ttr_texts = st.sampled_from(
    [
        "[x:e|head==x:e]",
        "R1^(R1 ++ [e1==see:es|head==e1:es|p2==subj(e1, R1.head):t])",
        "[x==john : e|p==man(x) : t]",
        "R^[r:R | x1==(iota, r.head, r):e | head==x1:e]",
        "john",
    ]
).map(TTRFormula)
formulas = ttr_texts | metavars
down_ops = st.sampled_from(["\\/0", "\\/1", "\\/*", "\\/L", "\\/U"])
any_ops = st.sampled_from(["\\/0", "\\/1", "\\/*", "\\/L", "/\\0", "/\\1", "/\\*", "/\\L", "/\\", "/\\C"])
modalities = st.lists(any_ops, min_size=1, max_size=4).map(lambda ops: Modality.parse("".join(ops)))
consts = st.from_regex(r"[a-z][a-z0-9_]{1,6}", fullmatch=True).map(Const)
addresses = st.from_regex(r"0[01L*]{0,3}", fullmatch=True)

atoms = st.one_of(
    st.builds(TypeLabel, ds_types),
    st.builds(FormulaLabel, formulas),
    st.builds(TreeNodeLabel, addresses | metavars),
    st.sampled_from(["Q", "eval", "BE", "indef", "eoc"]).map(FeatureLabel),
    st.just(BottomLabel()),
    st.builds(PredicateLabel, st.sampled_from(["Person", "Class", "Tense", "Accept"]),
              consts | metavars),
    st.builds(SpeakerLabel, metavars),
    st.builds(PrevSpeakerLabel, metavars),
    st.builds(AddresseeLabel, metavars),
    st.builds(AssertionLabel, metavars),
    st.builds(SpeechActLabel, st.sampled_from(["info", "ask", "ack"]),
              st.lists(st.tuples(st.none() | st.sampled_from(["colour", "shape"]),
                                 consts | metavars), max_size=2).map(tuple)),
    st.just(CompleteTreeLabel()),
    st.builds(FormulaEqualityLabel, metavars, metavars),
    st.builds(SubsumesLabel, metavars | modalities),
    st.builds(SubtypeLabel, metavars, ttr_texts),
    metavars,
    st.just(BoundVariable("x")),
)


def _compound(inner: st.SearchStrategy) -> st.SearchStrategy:  # type: ignore[type-arg]
    return st.one_of(
        st.builds(Requirement, inner),
        st.builds(NegatedLabel, inner),
        st.builds(ExistentialLabel, st.just("x"), inner),
        st.builds(ModalLabel, modalities | metavars, inner),
        st.builds(lambda m, l: ModalLabel(m, l, universal=True), modalities, inner),
        st.lists(inner, min_size=2, max_size=3).map(lambda ls: LabelConjunction(tuple(ls))),
        st.lists(inner, min_size=2, max_size=3).map(lambda ls: LabelDisjunction(tuple(ls))),
    )


labels = st.recursive(atoms, _compound, max_leaves=6)

atomic_actions = st.one_of(
    st.builds(lambda o: Make(Modality.parse(o)), down_ops),
    st.builds(Go, modalities | metavars),
    st.builds(GoFirst, labels),
    st.builds(Put, labels),
    st.builds(Delete, labels),
    st.builds(FreshPut, labels),
    st.builds(TTRPut, formulas),
    st.builds(Conjoin, metavars),
    st.builds(Merge, modalities | metavars),
    st.builds(CopyContent, modalities),
    st.sampled_from([Abort(), DoNothing(), BetaReduce(), AddAxiom(), Unreduce(),
                     GroundToRoot(), InferSpeechAct()]),
)


small_labels = st.recursive(atoms, _compound, max_leaves=2)
small_actions = st.one_of(
    st.builds(Put, small_labels),
    st.builds(Go, modalities | metavars),
    st.builds(TTRPut, formulas),
    st.sampled_from([Abort(), DoNothing(), BetaReduce()]),
)


@st.composite
def ites(draw: st.DrawFn, depth: int = 0, last: bool = True) -> IfThenElse:
    """IF/THEN/ELSE values expressible in DyLan's line format (see module docstring)."""
    conds = tuple(draw(st.lists(small_labels, min_size=1, max_size=3)))

    def branch(is_last: bool, may_be_empty: bool) -> tuple:  # type: ignore[type-arg]
        if depth < 2 and draw(st.booleans()):
            return (draw(ites(depth + 1, last=is_last)),)
        return tuple(draw(st.lists(small_actions, min_size=0 if may_be_empty else 1,
                                   max_size=3)))

    then = branch(False, False)
    orelse = branch(last, last)
    return IfThenElse(conds, then, orelse)


# --------------------------------------------------------------------------- laws


@given(labels)
def test_print_parse_roundtrip_label(label) -> None:  # type: ignore[no-untyped-def]
    assert parse_label(str(label)) == label


@given(atomic_actions)
def test_print_parse_roundtrip_action(action) -> None:  # type: ignore[no-untyped-def]
    assert parse_action(str(action)) == action


@given(ites())
def test_print_parse_roundtrip_ite(ite: IfThenElse) -> None:
    assert parse_actions(str(ite)) == (ite,)


@given(labels)
def test_equality_ignores_location(label) -> None:  # type: ignore[no-untyped-def]
    a = IfThenElse((label,), (Abort(),), location=Location("a.txt", 1, 1))
    b = IfThenElse((label,), (Abort(),), location=Location("b.txt", 9, 3))
    assert a == b and hash(a) == hash(b)


# --------------------------------------------------------------------------- examples


def test_dylan_notation() -> None:
    t = FunctionDSType(FunctionDSType(BasicDSType("e"), BasicDSType("t")), BasicDSType("t"))
    assert str(TypeLabel(t)) == "ty((e>t)>t)"
    assert str(TypeLabel(FunctionDSType(BasicDSType("e"), t))) == "ty(e>((e>t)>t))"
    assert str(ExistentialLabel("x", Requirement(BoundVariable("x")))) == "Ex.?x"
    assert str(ModalLabel(MetaVariable("Y"), FeatureLabel("Q"))) == "<Y>+Q"
    assert str(ModalLabel(Modality.parse("\\/0"), BottomLabel(), universal=True)) == "[\\/0]!"
    assert str(Go(MetaVariable("Z"))) == "go(Z)"
    assert str(Merge(Modality.parse("\\/*"))) == "merge(<\\/*>)"
    assert str(SubsumesLabel(MetaVariable("Y"))) == "subsumes(Y)"
    assert str(PredicateLabel("Person", Const("s3"))) == "Person(s3)"


def test_predicate_functor_case_is_normalised() -> None:
    assert parse_label("person(s3)") == parse_label("Person(s3)") == PredicateLabel(
        "Person", Const("s3")
    )
    assert parse_label("class(X)") == PredicateLabel("Class", MetaVariable("X"))


def test_formula_kinds() -> None:
    assert parse_label("fo(X)") == FormulaLabel(MetaVariable("X"))
    assert parse_label("Fo(X)") == FormulaLabel(MetaVariable("X"))
    assert parse_label("Ex.fo(x)") == ExistentialLabel("x", FormulaLabel(BoundVariable("x")))
    f = parse_label("fo([x==john:e|head==x:e])")
    assert isinstance(f, FormulaLabel) and isinstance(f.formula, TTRFormula)
    assert f.formula.text == "[x==john:e|head==x:e]"


def test_ttr_formula_value_is_lazy_and_located() -> None:
    from ds_grammar.errors import GrammarError

    good = TTRFormula("[x:e|head==x:e]")
    assert str(good.value()) == "[x : e|head==x : e]"
    bad = TTRFormula("[x::e]", location=Location("lex.txt", 4, 12, "  ttrput([x::e])"))
    with pytest.raises(GrammarError) as info:
        bad.value()
    assert info.value.file == "lex.txt" and info.value.line == 4 and info.value.column >= 12


def test_template_instantiation_quirks() -> None:
    loc = Location("f", 2)
    t = LexicalTemplate("count", ("PRED", "PERSON", "CLASS"),
                        ((loc, "put(person(PERSON))"), (loc, "put(class(CLASS))")))
    # fewer arguments than placeholders: the rest stay literal (DyLan)
    assert [x for _, x in t.instantiate(("ball", "s3"))] == [
        "put(person(s3))",
        "put(class(CLASS))",
    ]


def test_grammar_indexes_words() -> None:
    body = (IfThenElse((parse_label("?ty(e)"),), (Put(parse_label("ty(e)")),), (Abort(),)),)
    a1 = LexicalAction("it", "pron_nom", ("s3",), body)
    a2 = LexicalAction("it", "pron_acc", ("s3",), body)
    a3 = LexicalAction("red", "adj", ("red",), body)
    ca = ComputationalAction("thinning", body, optional=False)
    g = Grammar("g", (a1, a2, a3), (ca,))
    assert g.actions_for("it") == (a1, a2)
    assert g.actions_for("blue") == ()
    assert g.words == frozenset({"it", "red"})
    assert g.computational("thinning") is ca and ca.prefix == "*"
    assert g == attrs.evolve(g)


def test_walkers() -> None:
    inner = IfThenElse((parse_label("+Q"),), (Abort(),))
    macro = MacroCall("m", (), (Put(parse_label("+BE")),))
    outer = IfThenElse((parse_label("?ty(t)"),), (inner,), (macro,))
    kinds = [type(a).__name__ for a in walk_actions((outer,))]
    assert kinds == ["IfThenElse", "IfThenElse", "Abort", "MacroCall", "Put"]
    lab = parse_label("¬<\\/0>(ty(e) & ?Ex.fo(x))")
    assert [type(x).__name__ for x in walk_labels(lab)] == [
        "NegatedLabel", "ModalLabel", "LabelConjunction", "TypeLabel", "Requirement",
        "ExistentialLabel", "FormulaLabel",
    ]
