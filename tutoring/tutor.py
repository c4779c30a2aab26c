"""The simulated tutor (paper, "Tutor Simulation and Policy"): truthful, helpful and
omniscient, with one policy for every condition.

It knows every object's labels; it answers any question asked (with the true values),
confirms or rejects what the learner proposes (a polar question, a hedge, a statement),
and always corrects an erroneous statement with the true values. Under tutor initiative
it drives the dialogue: it asks about each attribute not agreed yet ("what colour is
this ?"), colour first unless an explicit seeded ``rng`` shuffles the order; after a
rejected hedge or an "i don't know" it tells the value itself. How each move is worded
(+CD "yes", -CD "this is red") is the language side's business.

>>> t = Tutor()
>>> t.respond({"color": "red", "shape": "square"}, Check((("color", "blue"),)), initiative="learner")
Reject()
>>> t.respond({"color": "red", "shape": "square"}, Tell((("color", "blue"),)), initiative="tutor")
Correct(values=(('color', 'red'),))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import attrs
import numpy as np

from tutoring.moves import (
    ATTRIBUTES,
    Accept,
    Ask,
    Check,
    Correct,
    DontKnow,
    Move,
    Next,
    Reject,
    Tell,
    values_of,
)

__all__ = ["Tutor"]


@attrs.frozen
class Tutor:
    """The tutor's policy (a value: it does not change as the learner learns)."""

    def order(self, rng: np.random.Generator | None = None) -> tuple[str, ...]:
        """The order in which the tutor asks about the attributes (colour first without
        an ``rng``)."""
        if rng is None:
            return ATTRIBUTES
        return tuple(ATTRIBUTES[i] for i in rng.permutation(len(ATTRIBUTES)))

    def initiate(self, agreed: Mapping[str, str], order: Sequence[str] = ATTRIBUTES) -> Move | None:
        """Tutor initiative: the next question, or ``None`` when everything is agreed."""
        for a in order:
            if a not in agreed:
                return Ask((a,))
        return None

    def respond(self, truth: Mapping[str, str], move: Move, *,
                initiative: str) -> Move | None:
        """The tutor's answer to the learner's ``move`` (``None``: nothing to answer)."""
        match move:
            case Ask(attributes=attributes):
                return Tell(values_of(truth, attributes))
            case Check(values=values):
                if all(truth.get(a) == v for a, v in values):
                    return Accept()
                if initiative == "tutor":  # it drives: it gives the value at once
                    return Correct(values_of(truth, [a for a, _ in values]))
                return Reject()
            case Tell(values=values):
                if all(truth.get(a) == v for a, v in values):
                    return Accept()
                return Correct(values_of(truth, [a for a, _ in values]))
            case DontKnow(attributes=attributes):
                return Tell(values_of(truth, attributes))
            case Next() | Accept() | Reject() | Correct():
                return None
            case _:
                raise TypeError(f"not a move: {move!r}")
