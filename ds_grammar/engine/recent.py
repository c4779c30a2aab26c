"""The parser's memos: a bounded memo of the entries used most recently.

>>> m = Recent(1)
>>> m.put("a", 1); m.put("b", 2); m.put("c", 3)
>>> m.get("a") is MISSING, m.get("b"), m.get("c")
(True, 2, 3)
"""

from __future__ import annotations

from typing import Any

__all__ = ["MISSING", "Recent"]

MISSING = object()


class Recent:
    """A memo of the entries used most recently, in two generations of ``size``: when the
    new one is full it becomes the old one (the old one is forgotten); a hit in the old
    one moves to the new. Memory stays bounded and a long parse keeps what it reuses."""

    __slots__ = ("new", "old", "size")

    def __init__(self, size: int) -> None:
        self.size = size
        self.new: dict[Any, Any] = {}
        self.old: dict[Any, Any] = {}

    def get(self, key: Any) -> Any:
        """The value memoised under ``key``, or ``MISSING``."""
        hit = self.new.get(key, MISSING)
        if hit is MISSING:
            hit = self.old.get(key, MISSING)
            if hit is not MISSING:
                self.put(key, hit)
        return hit

    def put(self, key: Any, value: Any) -> None:
        if len(self.new) >= self.size:
            self.old, self.new = self.new, {}
        self.new[key] = value

    def clear(self) -> None:
        self.new.clear()
        self.old.clear()

    def __len__(self) -> int:
        return len(self.new) + len(self.old)
