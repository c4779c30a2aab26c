"""End to end: our grammar's parse of a tutoring turn, answered against a scene by
unification, or learned from; the classifiers are a tiny separable set."""

from __future__ import annotations

import numpy as np
import pytest

from ds_grammar import DEFAULT_GRAMMAR, Parser
from grounding.classifiers import ClassifierSet
from grounding.errors import GroundingError
from grounding.learning import Judgement, Update, update
from tutoring.grounded import (
    Instance,
    answer_question,
    learning_instance,
    parse_turn,
    scene,
    teach,
)

RED_SQUARE, BLUE_CIRCLE = np.array([1.0, 0, 1, 0]), np.array([0, 1.0, 0, 1])
RED_CIRCLE = np.array([1.0, 0, 0, 1])


@pytest.fixture(scope="module")
def parser() -> Parser:
    return Parser(DEFAULT_GRAMMAR)


@pytest.fixture(scope="module")
def trained() -> ClassifierSet:
    cs = ClassifierSet()
    for c, g in (("red", "color"), ("blue", "color"), ("square", "shape"), ("circle", "shape")):
        cs.set_category(c, g)
    for _ in range(30):
        update(cs, RED_SQUARE, ["red", "square"])
        update(cs, BLUE_CIRCLE, ["blue", "circle"])
    return cs


@pytest.fixture(scope="module")
def here(trained: ClassifierSet):
    return scene(trained, {"o1": RED_SQUARE, "o2": BLUE_CIRCLE}, threshold=0.9)


@pytest.mark.parametrize(("question", "focus", "value"), [
    ("what color is this ?", "o1", "red"),
    ("what colour is this ?", "o1", "red"),
    ("what shape is this ?", "o1", "square"),
    ("what color is this ?", "o2", "blue"),
    ("what colour is this object ?", "o2", "blue"),
    ("what shape is this ?", "o2", "circle"),
    ("what shape is it ?", "o2", "circle"),
])
def test_wh_questions_are_answered_with_the_value_judged(parser, here, question, focus, value):
    reply = answer_question(parse_turn(parser, question), here, focus)
    assert (reply.kind, reply.holds, reply.values) == ("wh", True, (value,))


def test_the_answer_is_the_question_completed(parser, here) -> None:
    reply = answer_question(parse_turn(parser, "what color is this ?"), here, "o1")
    assert str(reply.record_type) == "[x1==red : e|pred1==color(x1) : t|x2==o1 : e|p3==eq(x2, x1) : t]"


@pytest.mark.parametrize(("question", "focus", "holds"), [
    ("is this red ?", "o1", True), ("is this red ?", "o2", False),
    ("is this blue ?", "o2", True), ("is it blue ?", "o1", False),
    ("is this a square ?", "o1", True), ("is this a square ?", "o2", False),
    ("is this a circle ?", "o2", True),
    ("is this a red square ?", "o1", True), ("is this a red square ?", "o2", False),
    ("is this a blue square ?", "o1", False),
    ("this is a square ?", "o1", True),
    ("is this not red ?", "o1", False), ("is this not red ?", "o2", True),
])
def test_polar_questions_hold_against_the_scene(parser, here, question, focus, holds) -> None:
    reply = answer_question(parse_turn(parser, question), here, focus)
    assert (reply.kind, reply.holds) == ("polar", holds)


def test_a_statement_is_checked_against_the_scene(parser, here) -> None:
    t = parse_turn(parser, "this is a red square .")
    assert answer_question(t, here, "o1") == answer_question(t, here, "o1")
    assert answer_question(t, here, "o1").kind == "statement"
    assert answer_question(t, here, "o1").holds and not answer_question(t, here, "o2").holds


def test_a_statement_is_decomposed_into_judgements_about_the_focus(parser) -> None:
    i = learning_instance(parse_turn(parser, "this is a red square"), "o1")
    assert isinstance(i, Instance) and i.obj == "o1" and i.positive
    assert set(i.judgements) == {Judgement("red", "o1"), Judgement("square", "o1")}
    assert dict(i.categories) == {"red": "color", "square": "shape"}
    assert learning_instance(parse_turn(parser, "this is red ."), "o4").judgements == (
        Judgement("red", "o4"),)
    assert set(learning_instance(parse_turn(parser, "this square is blue ."), "o2").judgements) == {
        Judgement("blue", "o2"), Judgement("square", "o2")}
    no = learning_instance(parse_turn(parser, "this is not red ."), "o2")
    assert no.judgements == (Judgement("red", "o2"),) and not no.positive


def test_a_question_is_no_training_instance(parser) -> None:
    for q in ("what color is this ?", "is this red ?"):
        with pytest.raises(GroundingError):
            learning_instance(parse_turn(parser, q), "o1")


def test_learning_from_the_tutor_then_answering(parser) -> None:
    """The exchange loop: a learner with no concepts is told what objects are, learns, and
    then answers questions about objects it has not seen."""
    rng = np.random.default_rng(0)
    cs = ClassifierSet()
    said = {"this is a red square .": RED_SQUARE, "this is a blue circle .": BLUE_CIRCLE,
            "this is a red circle .": RED_CIRCLE}
    turns = {text: parse_turn(parser, text) for text in said}
    first = teach(cs, RED_SQUARE, turns["this is a red square ."], "o1")
    assert set(first) == {Update("red", True), Update("square", True)}
    for _ in range(25):
        for text, x in said.items():
            teach(cs, x + rng.normal(0, 0.05, 4), turns[text], "o1")
    assert cs.category("red") == "color" and cs.category("circle") == "shape"
    new = {"n1": RED_SQUARE + 0.05, "n2": BLUE_CIRCLE - 0.05, "n3": RED_CIRCLE + 0.02}
    seen = scene(cs, new, threshold=0.5)
    colour, shape = parse_turn(parser, "what colour is this ?"), parse_turn(parser, "what shape is this ?")
    got = {o: (answer_question(colour, seen, o).values, answer_question(shape, seen, o).values)
           for o in new}
    assert got == {"n1": (("red",), ("square",)), "n2": (("blue",), ("circle",)),
                   "n3": (("red",), ("circle",))}
    assert answer_question(parse_turn(parser, "is this a circle ?"), seen, "n3").holds
    assert not answer_question(parse_turn(parser, "is this blue ?"), seen, "n1").holds


def test_a_rejected_statement_is_negative_evidence(parser) -> None:
    cs = ClassifierSet()
    teach(cs, RED_SQUARE, parse_turn(parser, "this is red ."), "o1")
    ups = teach(cs, BLUE_CIRCLE, parse_turn(parser, "this is red ."), "o2", accepted=False)
    assert ups == (Update("red", False),) and cs.counts("red") == (1, 1)
    with pytest.raises(GroundingError):
        teach(cs, RED_SQUARE, parse_turn(parser, "is this red ?"), "o1")
