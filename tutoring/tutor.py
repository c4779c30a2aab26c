"""The simulated tutor (paper, "Tutor Simulation and Policy"): truthful, helpful and
omniscient, with one policy for every condition.

It knows every object's labels; it answers any question asked (with the true values),
confirms what the learner proposes rightly, and always corrects what it proposes wrongly,
with the true values: a wrong polar question or hedge ("is this red ?", "red ?") and a
wrong statement ("this is red") alike get "no , it is blue", whoever drives the dialogue
(the paper keeps the tutor's policy constant across conditions and has it "always
correct the learner when it describes an object erroneously"). Under tutor initiative it
drives the dialogue: it asks about each attribute not agreed yet ("what colour is
this ?"), colour first unless an explicit seeded ``rng`` shuffles the order; after an "i
don't know" it tells the value. A learner's request for the next object ends the
dialogue (nothing to answer). How each move is worded (+CD "yes", -CD "this is red") is
the language side's business.

>>> t = Tutor()
>>> t.respond({"color": "red", "shape": "square"}, Check((("color", "blue"),)), initiative="learner")
Correct(values=(('color', 'red'),))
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
        """The tutor's answer to the learner's ``move`` (``None``: nothing to answer).

        ``initiative`` (who drives) is part of the tutor protocol; this tutor answers the
        same either way (law ``test_the_policy_does_not_depend_on_the_initiative``)."""
        match move:
            case Ask(attributes=attributes):
                return Tell(values_of(truth, attributes))
            case Check(values=values) | Tell(values=values):
                if all(truth.get(a) == v for a, v in values):
                    return Accept()
                return Correct(values_of(truth, [a for a, _ in values]))
            case DontKnow(attributes=attributes):
                return Tell(values_of(truth, attributes))
            case Next() | Accept() | Reject() | Correct():
                return None
            case _:
                raise TypeError(f"not a move: {move!r}")
