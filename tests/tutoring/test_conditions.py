"""The study's design values: conditions, thresholds, step observations."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tutoring.conditions import (CONDITIONS, Condition, ConditionError, ConstantThreshold,
                                 StepObservation, Thresholds)


def test_eight_distinct_conditions_cover_the_design() -> None:
    assert len(set(CONDITIONS)) == 8
    assert {(c.initiative, c.uncertainty, c.context_dependent) for c in CONDITIONS} == {
        (i, u, d) for i in ("learner", "tutor") for u in (True, False) for d in (True, False)}


@pytest.mark.parametrize("c", CONDITIONS, ids=str)
def test_name_parses_back(c: Condition) -> None:
    assert Condition.parse(c.name) == c
    assert Condition.parse(c.name.lower()) == c


def test_unknown_condition_names_the_choices() -> None:
    with pytest.raises(ConditionError, match="L\\+UC\\+CD"):
        Condition.parse("L+UC")


@given(st.floats(-2, 3), st.floats(-2, 3))
def test_thresholds_stay_in_the_unit_interval(base: float, positive: float) -> None:
    t = Thresholds(base).with_positive(positive)
    assert 0.0 <= t.base <= t.positive <= 1.0


def test_performance_is_accuracy_gain_per_cost() -> None:
    assert StepObservation(10, 0.9, 0.5, 0.1, 4.0).performance == pytest.approx(0.025)
    assert StepObservation(10, 0.9, 0.5, 0.1, 0.0).performance == 0.0
    assert ConstantThreshold(0.8).next(StepObservation(10, 0.8, 0.5, 0.1, 4.0)) == 0.8
