"""The classifier-backed judge inside ttr's Model."""

from __future__ import annotations

import numpy as np

from grounding.classifiers import ClassifierSet, ClassifierSettings
from grounding.judge import ClassifierJudge
from grounding.learning import update
from ttr.judgement import Judge, Model


def _trained() -> tuple[ClassifierSet, dict[str, np.ndarray]]:
    cs = ClassifierSet(ClassifierSettings(negatives="category"))
    cs.set_category("red", "color")
    cs.set_category("blue", "color")
    objs = {"o1": np.array([1.0, 0.0]), "o2": np.array([0.0, 1.0])}
    for _ in range(30):
        update(cs, objs["o1"], ["red"])
        update(cs, objs["o2"], ["blue"])
    return cs, objs


def test_judge_follows_the_protocol_and_gives_probabilities() -> None:
    cs, objs = _trained()
    judge = ClassifierJudge(cs, objs)
    assert isinstance(judge, Judge)
    d = judge.degree("red", ("o1",))
    assert d is not None and d == cs.degree("red", objs["o1"]) and d > 0.9
    assert judge.degree("red", ("o2",)) < 0.1


def test_no_opinion_outside_what_it_knows() -> None:
    cs, objs = _trained()
    judge = ClassifierJudge(cs, objs)
    assert judge.degree("square", ("o1",)) is None  # unknown concept
    assert judge.degree("red", ("o9",)) is None  # unknown object
    assert judge.degree("left_of", ("o1", "o2")) is None  # another arity


def test_model_uses_the_judge_and_facts_first() -> None:
    cs, objs = _trained()
    model = Model.of(facts={("blue", ("o1",))}).with_judge(ClassifierJudge(cs, objs), 0.9)
    assert model.holds("red", ("o1",)) and not model.holds("red", ("o2",))
    assert model.holds("blue", ("o1",))  # a fact wins over the classifier
    assert model.holds("subj", ("blue", "o2"))  # DyLan's form


def test_the_judge_sees_later_learning() -> None:
    cs, objs = _trained()
    judge = ClassifierJudge(cs, objs)
    assert judge.degree("round", ("o1",)) is None
    cs.learn("round", objs["o1"][None], [True])
    assert judge.degree("round", ("o1",)) is not None


def test_category_facts_come_from_the_ontology() -> None:
    cs, objs = _trained()
    judge = ClassifierJudge(cs, objs)
    assert judge.degree("color", ("red",)) == 1.0 and judge.degree("shape", ("red",)) == 0.0
    assert judge.degree("color", ("wug",)) is None
