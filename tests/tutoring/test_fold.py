"""One fold: its learning curve, the threshold policy step by step, a fresh learner."""

from __future__ import annotations

from typing import Any

import attrs
import pytest

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from grounding.dataset import split
from tests.tutoring.fakes import FAKE, FakeCosts, FakeLearner, Recording, synthetic
from tutoring.conditions import Condition, ConstantThreshold, Thresholds
from tutoring.fold import Agents, fold_outcome, run_fold
from tutoring.results import Curve, ExperimentError

DATA = synthetic()
L = Condition.parse("L+UC+CD")


def fold(condition: Condition = L, **kw: Any) -> Curve:
    train, test = split(len(DATA), 40, 1)
    kw.setdefault("costs", FakeCosts())
    return run_fold(condition, DATA, train, test, agents=FAKE, **kw)


def test_curve_has_a_starting_point_and_one_point_per_step() -> None:
    c = fold(step=10)
    assert c.seen == (0, 10, 20, 30, 40)
    assert c.accuracy[0] == 0.0 and c.cost[0] == 0.0 and c.updates[0] == 0
    assert all(b >= a for a, b in zip(c.cost, c.cost[1:], strict=False))  # cumulative
    assert c.threshold == (0.9,) * 5
    assert c.accuracy[-1] > 0.5  # the fake learner does learn the synthetic concepts


def test_last_step_may_be_short() -> None:
    assert fold(step=15).seen == (0, 15, 30, 40)


def test_policy_sees_every_step_and_sets_the_next_threshold() -> None:
    p = Recording()
    c = fold(policy=p)
    assert [o.seen for o in p.seen] == [10, 20, 30, 40]
    assert [round(o.threshold, 6) for o in p.seen] == [0.95, 0.9, 0.85, 0.8]
    assert [round(t, 6) for t in c.threshold] == [0.95, 0.95, 0.9, 0.85, 0.8]
    for k, o in enumerate(p.seen, start=1):
        assert o.accuracy == c.accuracy[k]
        assert o.delta_accuracy == pytest.approx(c.accuracy[k] - c.accuracy[k - 1])
        assert o.cost == pytest.approx(c.cost[k] - c.cost[k - 1])


def test_a_lower_threshold_costs_the_tutor_less() -> None:
    assert fold(policy=ConstantThreshold(0.55)).total_cost < \
        fold(policy=ConstantThreshold(0.99)).total_cost


def test_every_fold_starts_a_fresh_learner() -> None:
    assert fold() == fold()


def test_bad_step_is_rejected() -> None:
    with pytest.raises(ExperimentError, match="step"):
        fold(step=0)


def test_the_learner_gets_the_settings_with_the_fold_seed_and_the_base() -> None:
    got: list[tuple[Thresholds, ClassifierSettings]] = []

    def learner(c: Condition, t: Thresholds, s: ClassifierSettings) -> FakeLearner:
        got.append((t, s))
        return FakeLearner(c, t, s)

    agents = Agents(learner, FAKE.tutor, FAKE.dialogue)
    fast = ClassifierSettings(eta0=2.0)
    train, test = split(len(DATA), 40, 1)
    run_fold(L, DATA, train, test, seed=7, costs=FakeCosts(), agents=agents, classifiers=fast,
             thresholds=Thresholds(base=0.3))
    run_fold(L, DATA, train, test, seed=7, costs=FakeCosts(), agents=agents)
    assert got == [(Thresholds(0.3, 0.9), attrs.evolve(fast, seed=7)),
                   (Thresholds(), attrs.evolve(DEFAULT_SETTINGS, seed=7))]


def test_fold_outcome_samples_the_dialogues_asked_for() -> None:
    train, test = split(len(DATA), 40, 1)
    out = fold_outcome(L, DATA, train, test, ConstantThreshold(), 10, 0, FakeCosts(), FAKE,
                       sample=(0, 39, 99))
    assert [t.index for t in out.transcripts] == [0, 39]
    assert out.dialogue_seconds > 0 and out.curve == fold(seed=0)
