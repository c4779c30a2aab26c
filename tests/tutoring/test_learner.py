"""The learner's confidence and its behaviour per condition (paper, Experimental Setup)."""

from __future__ import annotations

import numpy as np
import pytest

from grounding.classifiers import ClassifierSettings
from grounding.learning import Evidence, update
from tutoring.conditions import Condition, Thresholds
from tutoring.grounded import Lesson
from tutoring.learner import DEFAULT_THRESHOLDS, Learner
from tutoring.moves import Ask, Check, DontKnow, Next, Tell

RS, BC = np.array([1.0, 0, 1, 0]), np.array([0, 1.0, 0, 1])
NONE: dict[str, set[str]] = {"color": set(), "shape": set()}
CATEGORY = ClassifierSettings(negatives="category")


def trained(condition: str, thresholds: Thresholds = DEFAULT_THRESHOLDS, n: int = 40) -> Learner:
    learner = Learner(Condition.parse(condition), thresholds, CATEGORY)
    cs = learner.classifiers
    for c, g in (("red", "color"), ("blue", "color"), ("square", "shape"), ("circle", "shape")):
        cs.set_category(c, g)
    for _ in range(n):
        update(cs, RS, ["red", "square"])
        update(cs, BC, ["blue", "circle"])
    return learner


def test_an_untrained_learner_knows_nothing_in_every_condition() -> None:
    for name in ("L+UC+CD", "L-UC-CD", "T+UC-CD", "T-UC+CD"):
        learner = Learner(Condition.parse(name))
        b = learner.belief(RS, "color")
        assert (b.status, b.value) == ("unknown", None)


def test_confidence_is_the_best_classifier_against_the_thresholds() -> None:
    learner = trained("L+UC+CD")
    b = learner.belief(RS, "color")
    assert (b.status, b.value) == ("confident", "red") and b.degree is not None and b.degree >= 0.9
    learner.thresholds = Thresholds(0.5, 1.0)
    assert learner.belief(RS, "color").status == "unsure"
    learner.thresholds = Thresholds(1.0, 1.0)
    assert learner.belief(RS, "color").status == "unknown"


def test_a_rejected_value_is_not_proposed_again() -> None:
    learner = trained("L+UC+CD", Thresholds(0.0, 1.0))
    b = learner.belief(RS, "color", excluded={"red"})
    assert b.value == "blue"
    assert learner.belief(RS, "color", excluded={"red", "blue"}).status == "unknown"


def test_without_uncertainty_the_best_guess_is_known() -> None:
    learner = trained("L-UC+CD", Thresholds(1.0, 1.0), n=1)
    b = learner.belief(RS, "color")
    assert (b.status, b.value) == ("confident", "red")


def test_learner_initiative_plus_uc() -> None:
    learner = Learner(Condition.parse("L+UC+CD"))
    assert learner.initiate(RS, {}, NONE, talked=False) == Ask(("color", "shape"))
    learner = trained("L+UC+CD")
    assert learner.initiate(RS, {}, NONE, talked=False) == Next()  # confident: next object
    assert learner.initiate(RS, {"color": "red"}, NONE, talked=True) == Next()
    learner.thresholds = Thresholds(0.5, 1.0)
    assert learner.initiate(RS, {}, NONE, talked=False) == Check((("color", "red"),))
    assert learner.initiate(RS, {"color": "red"}, NONE, talked=True) == Check((("shape", "square"),))
    learner.thresholds = Thresholds(1.0, 1.0)
    assert learner.initiate(RS, {"color": "red"}, NONE, talked=True) == Ask(("shape",))


def test_learner_initiative_minus_uc_states_what_it_takes_to_know() -> None:
    learner = trained("L-UC-CD", n=1)
    assert learner.initiate(BC, {}, NONE, talked=False) == Tell((("color", "blue"), ("shape", "circle")))
    assert Learner(Condition.parse("L-UC-CD")).initiate(BC, {}, NONE, talked=False) == Ask(
        ("color", "shape"))


def test_tutor_initiative_answers() -> None:
    assert Learner(Condition.parse("T+UC+CD")).respond(RS, ("color",), NONE) == DontKnow(("color",))
    learner = trained("T+UC+CD")
    assert learner.respond(RS, ("shape",), NONE) == Tell((("shape", "square"),))
    learner.thresholds = Thresholds(0.5, 1.0)
    assert learner.respond(RS, ("shape",), NONE) == Check((("shape", "square"),))
    minus = trained("T-UC-CD", Thresholds(1.0, 1.0), n=1)
    assert minus.respond(RS, ("color",), NONE) == Tell((("color", "red"),))


def test_learning_applies_the_lessons_with_their_categories() -> None:
    learner = Learner(Condition.parse("L+UC+CD"), settings=CATEGORY)
    n = learner.learn(RS, [Lesson(("red", "square"), (), (("red", "color"), ("square", "shape")))])
    assert n == 2
    cs = learner.classifiers
    assert cs.category("red") == "color" and cs.counts("red") == (1, 0)
    n = learner.learn(BC, [Lesson(("blue",), (), (("blue", "color"),)),
                           Lesson((), ("square",), (("square", "shape"),))])
    # blue positive, red its category's exclusion, square the rejection
    assert n == 3 and cs.counts("red") == (1, 1) and cs.counts("square") == (1, 1)


def test_by_default_only_what_the_dialogue_rejects_is_a_negative() -> None:
    learner = Learner(Condition.parse("L+UC+CD"))
    learner.learn(RS, [Lesson(("red",), (), (("red", "color"),))])
    n = learner.learn(BC, [Evidence(("blue",), ("circle",), (("blue", "color"),
                                                            ("circle", "shape")))])
    cs = learner.classifiers
    assert n == 2 and cs.counts("red") == (1, 0) and cs.counts("circle") == (0, 1)


@pytest.mark.parametrize("name", ["L+UC+CD", "T-UC-CD"])
def test_the_experiment_can_replace_the_thresholds(name: str) -> None:
    learner = Learner(Condition.parse(name))
    learner.thresholds = learner.thresholds.with_positive(0.7)
    assert learner.thresholds == Thresholds(0.5, 0.7)
