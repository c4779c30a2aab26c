"""Test doubles of one tutoring dialogue, for the study runner's tests: a learner that
asks, checks or trusts its classifiers by the thresholds, on synthetic features. They
live in a module of their own so that worker processes (joblib's, Dask's) import them.
"""

from __future__ import annotations

from collections.abc import Mapping

import attrs
import numpy as np

from grounding.classifiers import ClassifierSet, ClassifierSettings
from grounding.learning import update
from tutoring.conditions import Condition, StepObservation, Thresholds
from tutoring.fold import Agents
from tutoring.studydata import StudyData

COLOURS = ("red", "blue", "green")
SHAPES = ("square", "circle")


@attrs.frozen
class FakeCosts:
    inform: float = 1.0
    ack: float = 0.25
    correct: float = 1.0


class FakeLearner:
    def __init__(self, condition: Condition, thresholds: Thresholds,
                 settings: ClassifierSettings) -> None:
        self.condition = condition
        self.thresholds = thresholds
        self.classifiers = ClassifierSet(settings)


class OtherFakeLearner(FakeLearner):
    """The same behaviour, another component."""


@attrs.frozen
class FakeRecord:
    cost: float
    updates: int


def fake_tutor(seed: int) -> object:
    return object()


def fake_dialogue(learner: FakeLearner, tutor: object, x: np.ndarray,
                  truth: Mapping[str, str], *, costs: FakeCosts,
                  rng: np.random.Generator) -> FakeRecord:
    """Per group: unknown -> the tutor informs; unsure -> the tutor confirms or corrects;
    sure (+UC, over the positive threshold) -> no tutoring, no learning."""
    cs, th = learner.classifiers, learner.thresholds
    cost, learned, rejected = 0.0, [], []
    for group, word in truth.items():
        cs.set_category(word, group)
        known = [w for w in cs.in_category(group) if w in cs]
        best, p = None, 0.0
        if known:
            d = cs.degrees(np.atleast_2d(x), known)[0]
            best, p = known[int(d.argmax())], float(d.max())
        if best is None or (learner.condition.uncertainty and p < th.base):
            cost += costs.inform
        elif learner.condition.uncertainty and p >= th.positive:
            continue
        else:
            cost += costs.ack if best == word else costs.correct
        cost += 0.5 if learner.condition.initiative == "tutor" else 0.0
        cost += 0.0 if learner.condition.context_dependent else 0.25
        learned.append(word)
        rejected.extend(w for w in known if w != word)
    ups = update(cs, x, learned, rejected)
    return FakeRecord(cost, len(ups))


FAKE = Agents(FakeLearner, fake_tutor, fake_dialogue)


def synthetic(n: int = 120, seed: int = 0) -> StudyData:
    rng = np.random.default_rng(seed)
    labels = tuple((COLOURS[i % 3], SHAPES[(i // 3) % 2]) for i in range(n))
    centre = {w: rng.normal(0, 1, 8) for w in COLOURS + SHAPES}
    X = np.array(
        [np.concatenate([centre[c], centre[s]]) + rng.normal(0, 0.4, 16) for c, s in labels]
    )
    return StudyData(X.astype(np.float32), labels, source="synthetic")


@attrs.define
class Recording:
    """A policy that lowers the threshold every step and remembers what it saw."""

    seen: list[StepObservation] = attrs.field(factory=list)

    def start(self) -> float:
        return 0.95

    def next(self, obs: StepObservation) -> float:
        self.seen.append(obs)
        return obs.threshold - 0.05
