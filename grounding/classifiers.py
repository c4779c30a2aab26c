"""One incremental binary classifier per atomic type: the grounded concepts.

Each concept (``red``, ``square``, any word the tutor uses) is grounded by its own
scikit-learn ``SGDClassifier(loss="log_loss")`` updated with ``partial_fit``; it is created
the first time the concept is learned, so the set of concepts is open. Its confidence that
an object (a feature vector) witnesses the concept is ``predict_proba``'s positive column.

**The settings live here, in** :class:`ClassifierSettings` **and nowhere else.** Chosen by
measurement (``bench/features.py`` prints the calibration table for them and for the
alternatives; numbers below):

- ``learning_rate="constant"`` with a small ``eta0``: each example moves the weights by a
  bounded step, so one positive example lifts the probability on *everything* only a
  little above 0.5 instead of to 1.0 (the ``"optimal"`` schedule starts with huge steps:
  after one example P > 0.9 on almost every object);
- class weighting: a concept sees far more negatives than positives (one colour in six),
  and ``partial_fit`` cannot use ``class_weight="balanced"``, so each update is weighted by
  the inverse frequency of its class among the examples this concept has seen so far
  (counts kept per concept); without it the rare positives are drowned and confidence
  rarely passes 0.9;
- a light L2 penalty ``alpha`` keeps the weights from growing without bound, so P > 0.9 is
  reached by repeated agreement, not by a single large step (a large alpha, 1e-2, caps the
  confidence so that 0.9 is hardly ever reached).

With these settings the share of predictions above 0.9 grows with training and those
predictions are mostly right, so thresholds such as the paper's 0.5 (base) and 0.9
(positive) mean something early in learning. Measured on the built-in set (100 test
images x 9 concepts, fully supervised, one pass; "right": the concept is the label)::

    after n   P>0.9 share  right   P>0.5 share  right   accuracy colour  shape
    chosen: constant eta0=0.5, alpha 1e-4, class-weighted
        1        0.000       -        0.222    0.250           0.19   0.31
       10        0.000       -        0.437    0.265           0.22   0.49
       50        0.007     0.33       0.393    0.364           0.36   0.56
      500        0.119     0.95       0.256    0.787           0.90   0.85
    'optimal' schedule, alpha 1e-4 (scikit-learn's default schedule)
        1        0.222     0.25       0.222    0.250           0.19   0.31
       50        0.164     0.50       0.231    0.442           0.25   0.63
      500        0.191     0.92       0.231    0.846           0.89   0.87

(0.222 is the share of true pairs, two labels in nine concepts.) The default schedule is
certain of everything it has seen once; the chosen one is never above 0.9 after one
example, and above 0.9 is 95 % right after 500. Known weakness: class weighting makes
P > 0.5 generous (only about a third right up to 50 examples); without it P > 0.5 is
right 97 % of the time at 50 examples but P > 0.9 almost never happens (4 % at 500).

>>> import numpy as np
>>> cs = ClassifierSet()
>>> x_red, x_blue = np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]])
>>> cs.degree("red", x_red[0]) is None      # an unknown concept: no opinion
True
>>> cs.learn("red", x_red, [True])
>>> cs.concepts
('red',)
>>> 0.5 < cs.degree("red", x_red[0]) < 0.9   # one example: leaning, not certain
True
>>> for _ in range(40):
...     cs.learn("red", np.vstack([x_red, x_blue]), [True, False])
>>> cs.degree("red", x_red[0]) > 0.9, cs.degree("red", x_blue[0]) < 0.1
(True, True)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import attrs
import numpy as np
from sklearn.linear_model import SGDClassifier

from grounding.errors import GroundingError

__all__ = ["DEFAULT_SETTINGS", "ClassifierSet", "ClassifierSettings"]


@attrs.frozen
class ClassifierSettings:
    """The one documented place for the classifiers' hyper-parameters (see module doc)."""

    alpha: float = 1e-4
    """L2 penalty per update."""
    eta0: float = 0.5
    """The constant learning rate."""
    learning_rate: str = "constant"
    class_weighting: bool = True
    """Weight each update by the inverse frequency of its class for this concept so far."""
    average: bool = False
    seed: int = 0

    def make(self) -> SGDClassifier:
        """A fresh, untrained classifier with these settings."""
        return SGDClassifier(
            loss="log_loss",
            penalty="l2",
            alpha=self.alpha,
            learning_rate=self.learning_rate,
            eta0=self.eta0,
            average=self.average,
            shuffle=False,  # rows are learned in the order given (the dialogue's order)
            random_state=self.seed,
        )


DEFAULT_SETTINGS = ClassifierSettings()

_CLASSES = np.array([0, 1])


@attrs.define
class _Concept:
    model: SGDClassifier
    positives: int = 0
    negatives: int = 0


class ClassifierSet:
    """The open set of concept classifiers (a mutable learner, not a value).

    ``learn`` creates a concept's classifier on first use; ``degree``/``degrees`` give
    ``P(concept | x)``; a concept never learned has no opinion (``None``).
    """

    def __init__(self, settings: ClassifierSettings | None = None) -> None:
        self.settings = settings or DEFAULT_SETTINGS
        self._concepts: dict[str, _Concept] = {}
        self._categories: dict[str, str] = {}

    @property
    def concepts(self) -> tuple[str, ...]:
        """Known concepts, in the order they were first learned."""
        return tuple(self._concepts)

    def __contains__(self, concept: object) -> bool:
        return concept in self._concepts

    def category(self, concept: str) -> str | None:
        """The category (attribute group) ``concept`` belongs to, if known: ``red -> color``."""
        return self._categories.get(concept)

    def set_category(self, concept: str, category: str) -> None:
        """Record that ``concept`` is of ``category`` (learned from dialogue or declared)."""
        self._categories[concept] = category

    def in_category(self, category: str) -> tuple[str, ...]:
        """The concepts of ``category`` (trained or only declared), in declaration order."""
        return tuple(c for c, g in self._categories.items() if g == category)

    def counts(self, concept: str) -> tuple[int, int]:
        """``(positives, negatives)`` seen so far by ``concept`` (``(0, 0)`` if unknown)."""
        c = self._concepts.get(concept)
        return (0, 0) if c is None else (c.positives, c.negatives)

    def learn(self, concept: str, x: np.ndarray, positive: Iterable[bool]) -> None:
        """One incremental update of ``concept`` with feature rows ``x`` and their labels.

        Law (``test_one_batch_update_equals_row_by_row_updates``): rows are learned in
        order, so one call with n rows equals n calls with one row each.
        """
        if not concept:
            raise GroundingError("a concept needs a non-empty name")
        X = np.atleast_2d(np.asarray(x, dtype=np.float64))
        y = np.fromiter((bool(p) for p in positive), dtype=np.int64)
        if len(y) != len(X):
            raise GroundingError(f"{len(X)} feature rows but {len(y)} labels for {concept!r}")
        if len(y) == 0:
            return
        c = self._concepts.get(concept)
        if c is None:
            c = self._concepts[concept] = _Concept(self.settings.make())
        elif X.shape[1] != c.model.coef_.shape[1]:
            raise GroundingError(
                f"{concept!r} was trained on {c.model.coef_.shape[1]}-d features, got {X.shape[1]}-d"
            )
        weight = None
        if self.settings.class_weighting:
            # Row k is weighted by its class's frequency among the examples seen up to and
            # including row k, so one call with n rows equals n calls with one row each.
            pos = c.positives + np.cumsum(y)
            neg = c.negatives + np.cumsum(1 - y)
            total = (pos + neg).astype(np.float64)
            weight = np.where(y == 1, total / (2.0 * np.maximum(pos, 1)), total / (2.0 * np.maximum(neg, 1)))
        c.positives += int(y.sum())
        c.negatives += int(len(y) - y.sum())
        c.model.partial_fit(X, y, classes=_CLASSES, sample_weight=weight)

    def degree(self, concept: str, x: np.ndarray) -> float | None:
        """``P(concept | x)`` for one feature vector, or ``None`` for an unknown concept."""
        c = self._concepts.get(concept)
        if c is None:
            return None
        return float(self._proba(c, np.atleast_2d(x))[0])

    def degrees(self, x: np.ndarray, concepts: Sequence[str] | None = None) -> np.ndarray:
        """``P(concept | row)`` for rows of ``x`` (shape ``(n, len(concepts))``), in the
        order of ``concepts`` (default: :attr:`concepts`); every concept must be known."""
        names = self.concepts if concepts is None else tuple(concepts)
        unknown = [n for n in names if n not in self._concepts]
        if unknown:
            raise GroundingError(f"unknown concept(s): {', '.join(unknown)}")
        X = np.atleast_2d(np.asarray(x, dtype=np.float64))
        if not names:
            return np.zeros((len(X), 0))
        return np.stack([self._proba(self._concepts[n], X) for n in names], axis=1)

    def judgements(self, x: np.ndarray) -> Mapping[str, float]:
        """Every known concept's degree for one feature vector."""
        row = self.degrees(np.atleast_2d(x))[0] if self._concepts else np.zeros(0)
        return dict(zip(self.concepts, (float(v) for v in row), strict=True))

    @staticmethod
    def _proba(c: _Concept, X: np.ndarray) -> np.ndarray:
        # predict_proba's positive column, computed directly (same numbers, less overhead).
        z = X @ c.model.coef_[0] + c.model.intercept_[0]
        return 1.0 / (1.0 + np.exp(-np.clip(z, -500, 500)))
