"""The one exception tree of ``grounding``.

:class:`GroundingError` is the root; :class:`DatasetError` lists *every* offending row or
file of a dataset at once, so a user fixes a folder in one go.

>>> err = DatasetError("/data", ["row 3: 'a.png' is missing", "row 5: duplicate of row 2"])
>>> print(err)
dataset /data rejected (2 problems):
  row 3: 'a.png' is missing
  row 5: duplicate of row 2
>>> isinstance(err, GroundingError)
True
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["DatasetError", "GroundingError", "ImageError"]


class GroundingError(Exception):
    """Root of every error ``grounding`` raises on purpose."""


class ImageError(GroundingError):
    """An image that cannot be read or decoded (never an OpenCV traceback)."""


class DatasetError(GroundingError):
    """A dataset folder was rejected; ``problems`` lists each offending row or file."""

    def __init__(self, where: str, problems: Iterable[str]) -> None:
        self.where = where
        self.problems = tuple(problems)
        n = len(self.problems)
        head = f"dataset {where} rejected ({n} problem{'s' if n != 1 else ''}):"
        super().__init__("\n".join([head, *(f"  {p}" for p in self.problems)]))
