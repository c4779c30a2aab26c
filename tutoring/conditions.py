"""The study's design: its 2x2x2 conditions, the confidence thresholds, and the protocol a
threshold policy (constant or SARSA-trained) follows between learning steps.

The three factors of the paper's experiment: **Initiative** (the learner or the tutor drives
the dialogue), **Uncertainty** (``+UC``: the learner acts on its confidence, asking when it
is unsure and hedging its answers; ``-UC``: it takes its classifiers' best guess as known),
and **Context-Dependency** (``+CD``: short answers, completions and other
context-dependent turns; ``-CD``: full sentences only, the dialogue context's ``cd=False``).

>>> [c.name for c in CONDITIONS]
['L+UC+CD', 'L+UC-CD', 'L-UC+CD', 'L-UC-CD', 'T+UC+CD', 'T+UC-CD', 'T-UC+CD', 'T-UC-CD']
>>> Condition.parse("T-UC+CD")
Condition(initiative='tutor', uncertainty=False, context_dependent=True)
>>> Thresholds().positive, Thresholds().with_positive(1.3).positive
(0.9, 1.0)
"""

from __future__ import annotations

from typing import Literal, Protocol

import attrs

from tutoring.errors import TutoringError

__all__ = [
    "CONDITIONS",
    "Condition",
    "ConstantThreshold",
    "StepObservation",
    "ThresholdPolicy",
    "Thresholds",
]

Initiative = Literal["learner", "tutor"]


class ConditionError(TutoringError, ValueError):
    """A condition name that is not one of the eight (``L+UC+CD`` ...)."""


@attrs.frozen
class Condition:
    """One cell of the 2x2x2 design."""

    initiative: Initiative
    uncertainty: bool
    context_dependent: bool

    @property
    def name(self) -> str:
        """The paper's name: ``L+UC+CD``, ``T-UC-CD``..."""
        return ("L" if self.initiative == "learner" else "T") + \
            ("+UC" if self.uncertainty else "-UC") + ("+CD" if self.context_dependent else "-CD")

    @classmethod
    def parse(cls, name: str) -> Condition:
        """The condition called ``name`` (case-insensitive)."""
        for c in CONDITIONS:
            if c.name.lower() == name.strip().lower():
                return c
        raise ConditionError(
            f"unknown condition {name!r}; expected one of {', '.join(c.name for c in CONDITIONS)}")

    def __str__(self) -> str:
        return self.name


CONDITIONS: tuple[Condition, ...] = tuple(
    Condition(i, uc, cd)
    for i in ("learner", "tutor") for uc in (True, False) for cd in (True, False))
"""The eight conditions, in the paper's order (L before T, + before -)."""


def _unit(x: float) -> float:
    return min(1.0, max(0.0, float(x)))


@attrs.frozen
class Thresholds:
    """The learner's two confidence thresholds (paper: base 0.5, positive 0.9).

    All of an attribute's classifiers under ``base``: the learner does not know it and asks
    ("what colour is this?"). Best one between ``base`` and ``positive``: it checks ("is
    this red?"), or hedges an answer ("errm, maybe a square?"). At or above ``positive``:
    it is confident and does not involve the tutor.
    """

    base: float = attrs.field(default=0.5, converter=_unit)
    positive: float = attrs.field(default=0.9, converter=_unit)

    def with_positive(self, positive: float) -> Thresholds:
        """The same base, a new positive threshold (clipped to [base, 1])."""
        return Thresholds(self.base, max(self.base, positive))


@attrs.frozen
class StepObservation:
    """What a threshold policy sees at the end of one learning step (10 dialogues).

    ``seen``: training instances seen so far; ``threshold``: the positive threshold used
    during the step; ``accuracy``: test accuracy after it; ``delta_accuracy``: its change
    over the step; ``cost``: the tutoring cost the step incurred.
    """

    seen: int
    threshold: float
    accuracy: float
    delta_accuracy: float
    cost: float

    @property
    def performance(self) -> float:
        """The step's Overall Performance Ratio ``R_perf = dAcc / C_tutor`` (0 when the
        step cost nothing)."""
        return self.delta_accuracy / self.cost if self.cost > 0 else 0.0


class ThresholdPolicy(Protocol):
    """Chooses the learner's positive threshold, step by step.

    ``start()`` is called once at the beginning of a run (an episode: one pass over the
    training instances) and gives the first threshold; ``next(obs)`` is called after every
    learning step and gives the threshold for the next one.
    """

    def start(self) -> float: ...

    def next(self, obs: StepObservation) -> float: ...


@attrs.frozen
class ConstantThreshold:
    """The paper's main experiment: the positive threshold never changes.

    >>> p = ConstantThreshold(0.9)
    >>> p.start(), p.next(StepObservation(10, 0.9, 0.3, 0.1, 20.0))
    (0.9, 0.9)
    """

    positive: float = 0.9

    def start(self) -> float:
        return self.positive

    def next(self, obs: StepObservation) -> float:
        return self.positive
