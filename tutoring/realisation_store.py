"""Realisations kept on disk between runs: one file per fingerprint of the grammar and the
code that decides the words (:meth:`tutoring.realiser.Language.fingerprint`).

A store is only a place: nothing is read or written until :meth:`RealisationStore.load`
or :meth:`RealisationStore.save` is called. A damaged or unreadable file is treated as
empty (it is rebuilt, never trusted).
"""

from __future__ import annotations

import os
import pickle
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

__all__ = ["RealisationStore"]


class RealisationStore:
    """The realisations stored in the file ``path``: a mapping from ``(cd, history)`` to
    the stored fields of a realisation."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def load(self) -> dict[Any, tuple[Any, ...]]:
        """What the file holds (empty when it is missing or unreadable)."""
        if not self.path.exists():
            return {}
        try:
            with self.path.open("rb") as fh:
                data = pickle.load(fh)
            return data if isinstance(data, dict) else {}
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError,
                TypeError, ValueError):  # a damaged or stale cache is rebuilt, never trusted
            return {}

    def save(self, realisations: Mapping[Any, tuple[Any, ...]]) -> None:
        """Merge ``realisations`` into the file (what it already holds stays) atomically."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        data = self.load()
        for k, v in realisations.items():  # the first realisation stored stays
            data.setdefault(k, v)
        fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=self.path.name, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            pickle.dump(data, fh, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, self.path)
