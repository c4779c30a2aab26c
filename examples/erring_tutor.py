"""A tutor that sometimes errs: an example of a plugged-in tutor (docs/extending.md).

It is the package's tutor (:class:`tutoring.tutor.Tutor`), except that with probability
``error_rate`` it gives a wrong value when it answers a question or corrects the learner:
another value of the same attribute that it has seen on an earlier object (never the one
the learner proposed). Its randomness comes from a generator
seeded with the fold's seed (the study passes ``seed=`` because the constructor takes
it), so a fold gives the same result every time.

    dsttr experiment --tutor examples/erring_tutor.py:ErringTutor --quick --out erring
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from tutoring.moves import ATTRIBUTES, Correct, Tell
from tutoring.tutor import Tutor


class ErringTutor:
    """The truthful tutor, wrong in ``error_rate`` of its answers to questions."""

    version = "1"
    """Recorded with the results; bump it when the behaviour changes."""
    error_rate = 0.2

    def __init__(self, seed: int = 0) -> None:
        self._tutor = Tutor()
        self._rng = np.random.default_rng(np.random.SeedSequence([seed, 2024]))
        self._seen: dict[str, list[str]] = {}
        self.errors = 0

    def order(self, rng: np.random.Generator | None = None) -> tuple[str, ...]:
        return self._tutor.order(rng)

    def initiate(self, agreed: Mapping[str, str], order: Sequence[str] = ATTRIBUTES) -> Any:
        return self._tutor.initiate(agreed, order)

    def respond(self, truth: Mapping[str, str], move: Any, *, initiative: str) -> Any:
        for attribute, value in truth.items():
            values = self._seen.setdefault(attribute, [])
            if value not in values:
                values.append(value)
        reply = self._tutor.respond(truth, move, initiative=initiative)
        if isinstance(reply, (Tell, Correct)) and self._rng.random() < self.error_rate:
            proposed = dict(getattr(move, "values", ()))
            wrong = tuple((a, self._other(a, v, proposed.get(a))) for a, v in reply.values)
            if wrong != reply.values:
                self.errors += 1
                return type(reply)(wrong)
        return reply

    def _other(self, attribute: str, true: str, proposed: str | None) -> str:
        """A value of ``attribute`` seen before, neither the true one nor the one the
        learner proposed (the true one when there is none)."""
        others = [v for v in self._seen.get(attribute, []) if v not in (true, proposed)]
        return others[int(self._rng.integers(len(others)))] if others else true
