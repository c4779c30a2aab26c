"""A ``ttr`` judge backed by the classifier set: ``o1 : red`` with a probability.

:class:`ClassifierJudge` implements :class:`ttr.judgement.Judge`: asked for ``red(o1)`` it
returns the ``red`` classifier's ``P(red | features of o1)``. It also answers DyLan's
attribute-learning form ``subj(red, o1)`` the same way, and category facts of the
ontology such as ``color(red)`` (1.0 if the classifier set has ``red`` as a ``color``, 0.0
if it has it in another category), so a DyLan-style scene type is witnessed too. For anything else (an unknown
concept, an object it has no features for, another arity) it has no opinion (``None``), so
a :class:`ttr.judgement.Model` falls back to its facts and other judges.

The judge is a view: it reads the classifier set at the time of asking, so learning after
the model was built is seen at once.

>>> import numpy as np
>>> from ttr.judgement import Model
>>> from grounding.classifiers import ClassifierSet
>>> cs = ClassifierSet()
>>> for _ in range(30):
...     cs.learn("red", np.array([[1.0, 0.0], [0.0, 1.0]]), [True, False])
>>> judge = ClassifierJudge(cs, {"o1": np.array([1.0, 0.0]), "o2": np.array([0.0, 1.0])})
>>> round(judge.degree("red", ("o1",)), 2) > 0.9, judge.degree("blue", ("o1",))
(True, None)
>>> model = Model.of().with_judge(judge, threshold=0.9)
>>> model.holds("red", ("o1",)), model.holds("red", ("o2",)), model.holds("subj", ("red", "o1"))
(True, False, True)
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping

import attrs
import numpy as np

from grounding.classifiers import ClassifierSet

__all__ = ["SUBJ", "ClassifierJudge"]

SUBJ = "subj"
"""DyLan's predicate linking a concept to the object it is predicated of."""


@attrs.frozen(eq=False)
class ClassifierJudge:
    """Degrees of belief from ``classifiers`` for the objects in ``features`` (name -> vector)."""

    classifiers: ClassifierSet
    features: Mapping[Hashable, np.ndarray]

    def degree(self, pred: str, args: tuple[Hashable, ...]) -> float | None:
        """``P(pred | args[0])`` for a known concept and object; ``subj(c, o)`` as ``c(o)``."""
        if pred == SUBJ and len(args) == 2 and isinstance(args[0], str):
            pred, args = args[0], args[1:]
        if len(args) != 1:
            return None
        if isinstance(args[0], str) and self.classifiers.category(args[0]) is not None:
            # ``color(red)``: a category fact of the ontology, not a perceptual judgement
            return 1.0 if self.classifiers.category(args[0]) == pred else 0.0
        x = self.features.get(args[0])
        if x is None:
            return None
        return self.classifiers.degree(pred, x)
