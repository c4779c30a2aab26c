"""A learner that checks both attributes in one question: an example of a plugged-in
learner (docs/extending.md).

Under learner initiative, when it is unsure of both the colour and the shape of an
object (each best guess between the base and the positive threshold), it asks "is this a
red square ?" instead of checking one attribute at a time; otherwise it behaves as the
package's learner (:class:`tutoring.learner.Learner`).

    dsttr experiment --learner examples/joint_check_learner.py:JointCheckLearner \\
        --conditions L+UC+CD,L+UC-CD --quick --out joint
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from typing import Any

import numpy as np

from tutoring.learner import Learner
from tutoring.moves import ATTRIBUTES, Check


class JointCheckLearner(Learner):
    """The package's learner, but one polar question about both attributes when unsure
    of both."""

    version = "1"
    """Recorded with the results; bump it when the behaviour changes."""

    def initiate(self, x: np.ndarray, agreed: Mapping[str, str],
                 excluded: Mapping[str, Collection[str]], talked: bool) -> Any:
        open_ = [a for a in ATTRIBUTES if a not in agreed]
        beliefs = [self.belief(x, a, excluded.get(a, ())) for a in open_]
        if self.condition.uncertainty and len(beliefs) > 1 \
                and all(b.status == "unsure" and b.value for b in beliefs):
            return Check(tuple((b.attribute, b.value) for b in beliefs))
        return super().initiate(x, agreed, excluded, talked)
