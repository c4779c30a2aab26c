"""Learning from (object, record type): atomic decomposition and negative evidence."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from grounding.classifiers import ClassifierSet, ClassifierSettings
from grounding.learning import (
    Judgement,
    Update,
    atomic_judgements,
    attribute_nouns,
    categories,
    evidence,
    learn,
)
from tests.grounding.conftest import concept, manifest, ptype, rt
from ttr.types import E

# [head==o1 : e|pred==red : cn|p1==subj(pred, head) : t|p2==color(pred) : t
#  |pred1==square : cn|p3==subj(pred1, head) : t|p4==shape(pred1) : t]
RED_SQUARE_DS = rt(
    ("head", manifest("o1")), ("pred", concept("red")), ("p1", ptype("subj", "pred", "head")),
    ("p2", ptype("color", "pred")), ("pred1", concept("square")),
    ("p3", ptype("subj", "pred1", "head")), ("p4", ptype("shape", "pred1")),
)
RED_SQUARE = rt(("x", manifest("o1")), ("p", ptype("red", "x")), ("p1", ptype("square", "x")))


def test_ptype_record_type_decomposes_into_its_atomic_judgements() -> None:
    assert atomic_judgements(RED_SQUARE) == (Judgement("red", "o1"), Judgement("square", "o1"))
    assert categories(RED_SQUARE) == {}


def test_dylan_attribute_form_decomposes_and_gives_categories() -> None:
    assert atomic_judgements(RED_SQUARE_DS) == (Judgement("red", "o1"), Judgement("square", "o1"))
    assert categories(RED_SQUARE_DS) == {"red": "color", "square": "shape"}


def test_an_unrestricted_object_field_stands_for_the_instance() -> None:
    t = rt(("x", E), ("p", ptype("blue", "x")))
    assert atomic_judgements(t) == (Judgement("blue", "x"),)
    cs = ClassifierSet()
    assert learn(cs, np.ones(3), t) == (Update("blue", True),)


def test_each_atomic_type_updates_its_own_classifier() -> None:
    cs = ClassifierSet()
    ups = learn(cs, np.ones(3), RED_SQUARE_DS)
    assert set(ups) == {Update("red", True), Update("square", True)}
    assert cs.counts("red") == (1, 0) and cs.counts("square") == (1, 0)
    assert cs.category("square") == "shape"


def test_judgements_about_other_objects_are_not_learned_for_this_one() -> None:
    from ttr.types import Path, Singleton

    t = rt(("x", manifest("o1")), ("y", manifest("o2")), ("head", Singleton(E, Path.of("x"))),
           ("p", ptype("red", "x")), ("p1", ptype("blue", "y")))
    cs = ClassifierSet()
    assert learn(cs, np.ones(3), t) == (Update("red", True),)


def test_category_exclusion_gives_negatives_for_the_other_known_words() -> None:
    cs = ClassifierSet(ClassifierSettings(negatives="category"))
    learn(cs, np.ones(3), RED_SQUARE_DS)
    blue = rt(("head", manifest("o2")), ("pred", concept("blue")),
              ("p1", ptype("subj", "pred", "head")), ("p2", ptype("color", "pred")))
    ups = learn(cs, np.zeros(3), blue)
    assert ups == (Update("blue", True), Update("red", False))  # not square: another category
    assert cs.counts("red") == (1, 1) and cs.counts("square") == (1, 0)


def test_by_default_a_positive_implies_no_negatives() -> None:
    cs = ClassifierSet()
    learn(cs, np.ones(3), RED_SQUARE_DS)
    blue = rt(("head", manifest("o2")), ("pred", concept("blue")),
              ("p1", ptype("subj", "pred", "head")), ("p2", ptype("color", "pred")))
    assert learn(cs, np.zeros(3), blue) == (Update("blue", True),)
    assert cs.counts("red") == (1, 0) and cs.category("blue") == "color"


def test_a_rejected_single_judgement_is_a_negative_example() -> None:
    cs = ClassifierSet()
    red = rt(("x", manifest("o1")), ("p", ptype("red", "x")))
    ups = learn(cs, np.ones(3), red, positive=False)
    assert ups == (Update("red", False),) and cs.counts("red") == (0, 1)


def test_a_rejected_conjunction_teaches_nothing() -> None:
    cs = ClassifierSet()
    assert learn(cs, np.ones(3), RED_SQUARE, positive=False) == () and cs.concepts == ()


def test_supervised_training_equals_one_update_per_image() -> None:
    from grounding.evaluate import train_supervised
    from grounding.learning import update

    rng = np.random.default_rng(0)
    X = rng.random((12, 5))
    labels = [(("red", "blue", "green")[i % 3], ("square", "circle")[i % 2]) for i in range(12)]
    fast, slow = ClassifierSet(), ClassifierSet(ClassifierSettings(negatives="category"))
    train_supervised(fast, X, labels, ("colour", "shape"), range(12))
    for w, g in (("blue", "colour"), ("green", "colour"), ("red", "colour"),
                 ("circle", "shape"), ("square", "shape")):
        slow.set_category(w, g)
    for i in range(12):
        update(slow, X[i], labels[i])
    names = sorted(fast.concepts)
    assert sorted(slow.concepts) == names
    assert np.allclose(fast.degrees(X, names), slow.degrees(X, names))


# ---- lexicon/english's statements (the grammar's literal output, see test_scene.EN) ----


def _en(utterance: str) -> object:
    from tests.grounding.conftest import en

    return en(utterance)


def test_english_statement_decomposes_with_this_bound_to_the_focus() -> None:
    t = _en("this is a red square .")
    assert set(atomic_judgements(t, focus="o1")) == {Judgement("red", "o1"), Judgement("square", "o1")}
    assert categories(t) == {"red": "color", "square": "shape"}
    # without a focus the demonstrative is the object
    assert set(atomic_judgements(t)) == {Judgement("red", "this"), Judgement("square", "this")}
    assert set(atomic_judgements(_en("this is red ."), focus="o1")) == {Judgement("red", "o1")}
    assert categories(_en("this is red .")) == {"red": "color"}
    assert set(atomic_judgements(_en("this square is red ."), focus="o1")) == {
        Judgement("red", "o1"), Judgement("square", "o1")}


def test_english_statement_trains_the_classifiers_of_the_focus() -> None:
    cs = ClassifierSet()
    ups = learn(cs, np.ones(3), _en("this is a red square ."), focus="o1")
    assert set(ups) == {Update("red", True), Update("square", True)}
    assert cs.category("red") == "color" and cs.category("square") == "shape"
    ups = learn(cs, np.zeros(3), _en("this is red ."), focus="o2")
    assert ups == (Update("red", True),)


def test_english_negated_statement_is_a_rejection() -> None:
    cs = ClassifierSet()
    learn(cs, np.ones(3), _en("this is red ."), focus="o1")
    assert learn(cs, np.zeros(3), _en("this is not red ."), focus="o2") == (Update("red", False),)
    assert cs.counts("red") == (1, 1)
    # rejecting "this is not red" is learning that it is
    assert learn(cs, np.ones(3), _en("this is not red ."), focus="o1", positive=False) == (
        Update("red", True),)


def test_questions_are_not_taken_for_statements() -> None:
    # a wh-question's variable is no object with a property: nothing to learn about o1
    assert atomic_judgements(_en("what color is this ?"), focus="o1") == ()


# ---- evidence: a dialogue's established clauses ----------------------------------------


def _statement(colour: str | None, shape: str | None = None, neg: bool = False) -> object:
    """``lexicon/english``'s record type of "this is [not] red / a square / a red square"."""
    from ttr import parse

    if shape is None:
        obj = f"x2=={colour} : e|p4==color(x2) : t"
    else:
        obj = f"x2 : e|pred1=={shape}(x2) : cn|p6==shape(pred1) : t"
        obj += f"|p4=={colour}(x2) : t|p5==color(p4) : t" if colour else ""
    return parse(f"[{obj}|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
                 f"p2==subj(e1, x1) : t|p3==obj(e1, x2) : t{'|p7==neg(e1) : t' if neg else ''}]")


def test_a_rejected_single_clause_is_negative_evidence() -> None:
    e = evidence([_statement("red", neg=True)], focus="o1")
    assert e.positives == () and e.negatives == ("red",) and ("red", "color") in e.categories


def test_a_corrected_conjunction_leaves_the_replaced_concept_negative() -> None:
    e = evidence([_statement("red", "square", neg=True), _statement("blue", "square")], focus="o1")
    assert set(e.positives) == {"blue", "square"} and e.negatives == ("red",)


def test_a_rejected_conjunction_alone_is_no_evidence_about_either() -> None:
    e = evidence([_statement("red", "square", neg=True)], focus="o1")
    assert e.positives == () and e.negatives == ()


def test_both_replaced_is_no_evidence_about_either() -> None:
    e = evidence([_statement("red", "square", neg=True), _statement("blue", "circle")],
                 focus="o1")
    assert set(e.positives) == {"blue", "circle"} and e.negatives == ()


def test_attribute_nouns_are_no_judgements() -> None:
    from ttr import parse

    # "what shape is it ?" answered "a square": the question's noun shape(x3) is not learned
    answered = parse(
        "[x3 : e|pred2==square(x3) : cn|p5==shape(pred2) : t|pred1==shape(x3) : cn|"
        "p1==attr(pred1) : t|x2==this : e|e1==eq : es|head==e1 : es|p2==pres(e1) : t|"
        "p3==subj(e1, x2) : t|p4==obj(e1, x3) : t]")
    assert evidence([answered], focus="o1").positives == ("square",)
    assert attribute_nouns(answered) == frozenset({"shape"})


_CLAUSES = [("red", None, False), ("red", "square", True), ("blue", "square", False),
            ("green", None, True), (None, "circle", False), (None, "square", True)]


@given(st.permutations(list(range(len(_CLAUSES)))), st.integers(1, len(_CLAUSES)))
def test_evidence_does_not_depend_on_the_order_of_the_clauses(order: list[int], k: int) -> None:
    chosen = order[:k]
    a = evidence([_statement(*_CLAUSES[i]) for i in sorted(chosen)], focus="o1")
    b = evidence([_statement(*_CLAUSES[i]) for i in chosen], focus="o1")
    for field in ("positives", "negatives", "categories"):
        assert set(getattr(a, field)) == set(getattr(b, field))
