"""The learning agent: its classifiers, its confidence about an object's attributes, and
its dialogue behaviour in each condition (paper, "Experimental Setup").

The learner's confidence about an attribute is the degree its classifiers of that
attribute's concepts give the object's feature vector. With the thresholds (base 0.5,
positive 0.9), under **+UC**:

- every classifier of the attribute below ``base`` (or none trained): it does not know -
  it asks ("what colour is this ?"), or, asked, says "i don't know";
- the best between ``base`` and ``positive``: it is unsure - it checks ("is this red ?"),
  or, asked, hedges ("a square ?");
- the best at or above ``positive``: it is confident - under learner initiative it does
  not involve the tutor about that attribute, asked it answers plainly ("red"). Confident
  about every attribute not agreed yet, it asks for the next object ("next"), which the
  tutor parses and does not answer: nothing is learned from that object.

Under **-UC** it takes its best guess as known whatever its degree (it states "this is a
red square" and answers plainly); an attribute none of whose classifiers is trained is
still unknown. A value the tutor rejected in this dialogue is never proposed again.

What it learns is what the dialogue agreed: :meth:`Learner.learn` trains the classifiers
on the lessons of the clauses established (:class:`tutoring.grounded.Lesson`, or the
dialogue's whole :class:`grounding.learning.Evidence`): its positives, and as negatives
only what the dialogue rejected; category exclusion only if the classifier settings ask
for it (``negatives="category"``).

>>> import numpy as np
>>> from tutoring.conditions import Condition
>>> learner = Learner(Condition("learner", True, True))
>>> learner.belief(np.ones(3), "color")
Belief(attribute='color', status='unknown', value=None, degree=None)
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Literal

import attrs
import numpy as np

from grounding.classifiers import ClassifierSet, ClassifierSettings
from grounding.learning import Evidence, update
from tutoring.conditions import Condition, Thresholds
from tutoring.grounded import Lesson
from tutoring.moves import ATTRIBUTES, Ask, Check, DontKnow, Move, Next, Tell

__all__ = ["Belief", "Learner"]

Status = Literal["unknown", "unsure", "confident"]
DEFAULT_THRESHOLDS = Thresholds()
"""The paper's: base 0.5, positive 0.9."""


@attrs.frozen
class Belief:
    """What the learner makes of one attribute of an object."""

    attribute: str
    status: Status
    value: str | None
    degree: float | None


class Learner:
    """A mutable learning agent (not a value): its classifiers change as it learns."""

    def __init__(self, condition: Condition, thresholds: Thresholds = DEFAULT_THRESHOLDS,
                 settings: ClassifierSettings | None = None) -> None:
        self.condition = condition
        self.thresholds = thresholds
        self.classifiers = ClassifierSet(settings)

    # ------------------------------------------------------------ beliefs
    def degrees(self, x: np.ndarray, attribute: str,
                excluded: Collection[str] = ()) -> dict[str, float]:
        """The degree of each trained concept of ``attribute`` (category as learned from
        dialogue), except ``excluded``."""
        out: dict[str, float] = {}
        for c in self.classifiers.in_category(attribute):
            if c in excluded or c not in self.classifiers:
                continue
            d = self.classifiers.degree(c, x)
            if d is not None:
                out[c] = d
        return out

    def belief(self, x: np.ndarray, attribute: str, excluded: Collection[str] = ()) -> Belief:
        """The learner's belief about ``attribute`` of the object ``x`` (see the module
        docstring; ties go to the concept learned first)."""
        ds = self.degrees(x, attribute, excluded)
        if not ds:
            return Belief(attribute, "unknown", None, None)
        best = max(ds, key=lambda c: ds[c])
        d = ds[best]
        if not self.condition.uncertainty:
            return Belief(attribute, "confident", best, d)
        if d < self.thresholds.base:
            return Belief(attribute, "unknown", None, d)
        if d < self.thresholds.positive:
            return Belief(attribute, "unsure", best, d)
        return Belief(attribute, "confident", best, d)

    # ------------------------------------------------------------ moves
    def initiate(self, x: np.ndarray, agreed: Mapping[str, str],
                 excluded: Mapping[str, Collection[str]], talked: bool,
                 attributes: Sequence[str] = ATTRIBUTES) -> Move | None:
        """Learner initiative: the learner's next move about the ``attributes`` (default
        the study's, :data:`tutoring.moves.ATTRIBUTES`; any categories its classifiers
        know) not agreed yet; :class:`Next` (the next object, please) when it needs
        nothing from the tutor, whether or not the dialogue has started (``talked``)."""
        open_ = [a for a in attributes if a not in agreed]
        beliefs = [self.belief(x, a, excluded.get(a, ())) for a in open_]
        unknown = [b.attribute for b in beliefs if b.status == "unknown"]
        unsure = [b for b in beliefs if b.status == "unsure"]
        confident = [b for b in beliefs if b.status == "confident"]
        if not self.condition.uncertainty and confident:
            # -UC: it states what it takes itself to know
            return Tell(tuple((b.attribute, b.value) for b in confident if b.value))
        if len(unknown) == len(attributes):
            return Ask(tuple(unknown))
        if unknown:
            return Ask((unknown[0],))
        if unsure:
            b = unsure[0]
            assert b.value is not None
            return Check(((b.attribute, b.value),))
        return Next()

    def respond(self, x: np.ndarray, asked: Sequence[str],
                excluded: Mapping[str, Collection[str]]) -> Move:
        """Tutor initiative: the learner's answer to a question about ``asked``
        (one attribute)."""
        (attribute,) = asked
        b = self.belief(x, attribute, excluded.get(attribute, ()))
        if b.status == "unknown" or b.value is None:
            return DontKnow((attribute,))
        if b.status == "unsure":
            return Check(((attribute, b.value),))
        return Tell(((attribute, b.value),))

    # ------------------------------------------------------------ learning
    def learn(self, x: np.ndarray, lessons: Sequence[Lesson | Evidence]) -> int:
        """Train on what the dialogue agreed (the category facts first, as
        :func:`grounding.learning.learn` does): each of ``lessons`` has ``positives``,
        ``negatives`` and ``categories``. Returns the number of classifier updates."""
        n = 0
        for les in lessons:
            for concept, category in les.categories:
                self.classifiers.set_category(concept, category)
            if les.positives or les.negatives:
                n += len(update(self.classifiers, x, les.positives, les.negatives))
        return n
