"""grounding.scoring: a scene's record type scored with the classifiers' degrees."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from grounding.classifiers import ClassifierSet
from grounding.errors import GroundingError
from grounding.judge import ClassifierJudge
from grounding.learning import update
from grounding.scene import describe
from grounding.scoring import rank, score
from ttr import parse
from ttr.subtype import is_subtype
from ttr.types import Field, RecordType

CONCEPTS = (("red", "color"), ("blue", "color"), ("square", "shape"), ("circle", "shape"))
RED_SQUARE, BLUE_CIRCLE = np.array([1.0, 0, 1, 0]), np.array([0, 1.0, 0, 1])


@pytest.fixture(scope="module")
def judge() -> ClassifierJudge:
    cs = ClassifierSet()
    for c, g in CONCEPTS:
        cs.set_category(c, g)
    for _ in range(30):
        update(cs, RED_SQUARE, ["red", "square"])
        update(cs, BLUE_CIRCLE, ["blue", "circle"])
    return ClassifierJudge(cs, {"o1": RED_SQUARE, "o2": BLUE_CIRCLE})


def test_score_is_the_product_of_the_distinct_judgements(judge: ClassifierJudge) -> None:
    t = parse("[x==o1 : e|p==red(x) : t|q==square(x) : t|r==red(x) : t|y==o2 : e|s==blue(y) : t]")
    s = score(t, judge)
    assert [j for j, _ in s.judgements] == ["red(o1)", "square(o1)", "blue(o2)"]
    assert math.isclose(s.probability, math.prod(d for _, d in s.judgements))
    assert s.probability > 0.5


@settings(max_examples=30, deadline=None)
@given(st.lists(st.sampled_from(["red", "blue", "square", "circle"]), min_size=1, max_size=4))
def test_a_description_that_says_more_scores_no_higher(
    judge: ClassifierJudge, preds: list[str]
) -> None:
    fields = [Field("x", parse("e_{o1}"))]
    scores = []
    for i, pred in enumerate(preds):
        fields.append(Field(f"p{i}", parse(f"{pred}(x)")))
        t = RecordType(tuple(fields))
        scores.append(score(t, judge).probability)
    for narrower, wider in zip(scores[1:], scores, strict=False):
        assert narrower <= wider + 1e-12


def test_scene_descriptions_are_scored_and_ranked(judge: ClassifierJudge) -> None:
    cs = judge.classifiers
    scene = describe({"x": "o1"}, judge, cs.concepts, categories=cs.category, threshold=0.9)
    s = score(scene, judge)
    assert s.probability > 0.5 and s.given  # the grammar's bookkeeping is given
    assert score(scene, judge, unknown="false").probability <= s.probability
    wrong = parse("[x==o1 : e|p==blue(x) : t|q==circle(x) : t]")
    right = parse("[x==o1 : e|p==red(x) : t|q==square(x) : t]")
    assert [t for t, _ in rank([wrong, right], judge)] == [right, wrong]
    assert is_subtype(right, parse("[x : e|p : t]"))


def test_open_objects_are_an_error(judge: ClassifierJudge) -> None:
    with pytest.raises(GroundingError, match="not a scene's record type"):
        score(parse("[x : e|p==red(x) : t]"), judge)
    with pytest.raises(GroundingError):
        score(parse("[x==o1 : e]"), judge, unknown="maybe")  # type: ignore[arg-type]
