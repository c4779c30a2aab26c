"""Realisations kept on disk between runs and shared by processes: the words a move got
after a dialogue history, nothing that is derived from them.

A stored realisation (:class:`StoredRealisation`) is only what the generator's search
found: the words of each part of the turn, which goal option they realise and how each
part was made. Everything else (the acts, the dialogue context, the clauses established,
the lessons) is derived again when it is loaded, by parsing the words in context and
checking that they still realise the move's goals
(:meth:`tutoring.realiser.Language.say`): a stored entry that no longer does is a miss,
recomputed, never used. The entries live in a :class:`tutoring.memo.DiskMemo` (SQLite,
JSON, a checksum and the producer's fingerprint per entry; nothing is unpickled), one
file per grammar folder; the producer is :meth:`tutoring.realiser.Language.fingerprint`,
so entries made by other code are misses too.

>>> from tutoring.moves import Ask
>>> history_key(True, (("L", Ask(("color",))),))
'[true,[["L",{"move":"Ask","attributes":["color"]}]]]'
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import attrs

from tutoring.memo import DiskMemo
from tutoring.moves import History

__all__ = ["RealisationStore", "StoredRealisation", "history_key"]


def _move(move: Any) -> dict[str, Any]:
    return {"move": type(move).__name__, **attrs.asdict(move)}


def history_key(cd: bool, history: History) -> str:
    """The text key of a dialogue history (and its condition of context-dependency)."""
    return json.dumps([cd, [[speaker, _move(m)] for speaker, m in history]],
                      separators=(",", ":"))


def _segments(raw: Any) -> tuple[tuple[str, ...], ...]:
    return tuple(tuple(str(w) for w in seg) for seg in raw)


def _plan(raw: Any) -> tuple[int, tuple[str, ...]]:
    rank, hows = raw
    return int(rank), tuple(str(h) for h in hows)


@attrs.frozen
class StoredRealisation:
    """What the search found for a move: the words of each part (``segments``), the
    fallback note, and ``plan`` (the goal option realised, how each part was made)."""

    segments: tuple[tuple[str, ...], ...] = attrs.field(converter=_segments)
    fallback: str = attrs.field(converter=str)
    plan: tuple[int, tuple[str, ...]] = attrs.field(converter=_plan)

    @property
    def words(self) -> tuple[str, ...]:
        return tuple(w for seg in self.segments for w in seg)

    def to_json(self) -> dict[str, Any]:
        return {"segments": [list(s) for s in self.segments], "fallback": self.fallback,
                "plan": [self.plan[0], list(self.plan[1])]}

    @classmethod
    def from_json(cls, d: Any) -> StoredRealisation:
        return cls(d["segments"], d["fallback"], d["plan"])


class RealisationStore:
    """The realisations of one producer in the SQLite file ``path``."""

    def __init__(self, path: Path | str, producer: str) -> None:
        self.path = Path(path)
        self.producer = producer
        self.memo = DiskMemo(self.path, producer)

    def get(self, cd: bool, history: History) -> StoredRealisation | None:
        """The stored realisation of the last move of ``history``, or None (a miss, also
        for an entry that is damaged or of another producer)."""
        raw = self.memo.get(history_key(cd, history))
        if raw is None:
            return None
        try:
            return StoredRealisation.from_json(raw)
        except (KeyError, TypeError, ValueError):
            self.memo.damaged += 1
            return None

    def put(self, cd: bool, history: History, value: StoredRealisation) -> None:
        """Store ``value`` at the next :meth:`save`."""
        self.memo.put(history_key(cd, history), value.to_json())

    @property
    def unsaved(self) -> int:
        return self.memo.pending

    def save(self) -> None:
        """Write what was put since the last save (the first realisation stored stays)."""
        self.memo.flush()

    def __len__(self) -> int:
        return len(self.memo)
