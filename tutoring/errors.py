"""The root exception of the tutoring layer.

Every error this package raises for bad input or an impossible request is a
:class:`TutoringError` (an unknown condition, a bad policy file, an experiment setting out
of range, a move the grammar cannot realise), so a caller can catch the layer's errors in
one place.

>>> from tutoring.conditions import Condition
>>> try:
...     Condition.parse("L+UC")
... except TutoringError as exc:
...     print(type(exc).__name__)
ConditionError
"""

from __future__ import annotations

__all__ = ["TutoringError"]


class TutoringError(Exception):
    """Base class of the tutoring layer's errors."""
