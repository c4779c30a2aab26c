"""Bounded memo tables that register themselves, so that one call forgets them all.

A memo only saves work: whatever computes a memoised value is part of its key, so a hit
gives what recomputing would (law ``memo_never_changes_a_result``, a Hypothesis test of
the same name). Every memo is bounded; a full memo forgets what it holds (or, with
``lru=True``, its least recently used entry) and goes on.

- :class:`Memo`: keyed by value (any hashable key);
- :class:`IdentityMemo`: keyed by the *identity* of some objects (and a hashable extra
  key), for values equal up to something a result depends on (record types are equal
  whatever their field order, trees whatever their counters). An entry keeps its objects
  alive, so their ids are never reused while it lives, and a hit needs the very same
  objects;
- :func:`memoised`: ``functools.lru_cache`` for a pure function, registered;
- :func:`clear_caches`: forget every memo made by this module (tests and benchmarks of
  cold runs call it; nobody needs to know the memos' names).

Imports nothing of ours, so every package may use it.

>>> squares = Memo(2)
>>> squares.lookup(3, lambda: 9), squares.get(3), len(squares)
(9, 9, 1)
>>> clear_caches(); squares.get(3) is None
True
>>> key = [1, 2]
>>> by_id = IdentityMemo(10)
>>> by_id.put((key,), "seen") and by_id.get((key,)), by_id.get(([1, 2],))
('seen', None)
"""

from __future__ import annotations

import functools
import weakref
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Any, Generic, TypeVar

__all__ = ["IdentityMemo", "Memo", "clear_caches", "memoised"]

K = TypeVar("K", bound=Hashable)
V = TypeVar("V")
F = TypeVar("F", bound=Callable[..., Any])

_MEMOS: weakref.WeakSet[Any] = weakref.WeakSet()


class Memo(Generic[K, V]):
    """A value-keyed memo of at most ``size`` entries."""

    __slots__ = ("__weakref__", "_data", "lru", "size")

    def __init__(self, size: int, *, lru: bool = False) -> None:
        if size < 1:
            raise ValueError(f"a memo holds at least one entry, not {size}")
        self.size = size
        self.lru = lru
        self._data: dict[K, V] = OrderedDict() if lru else {}
        _MEMOS.add(self)

    def get(self, key: K) -> V | None:
        """The value memoised under ``key``, or None."""
        hit = self._data.get(key)
        if hit is not None and self.lru:
            self._data.move_to_end(key)  # type: ignore[attr-defined]
        return hit

    def put(self, key: K, value: V) -> V:
        """Memoise ``value`` under ``key`` and return it."""
        data = self._data
        if key not in data and len(data) >= self.size:
            if self.lru:
                data.popitem(last=False)  # type: ignore[call-arg]
            else:
                data.clear()
        data[key] = value
        return value

    def lookup(self, key: K, make: Callable[[], V]) -> V:
        """The value under ``key``, computed with ``make()`` (and memoised) on a miss."""
        hit = self.get(key)
        return self.put(key, make()) if hit is None else hit

    def __contains__(self, key: object) -> bool:
        return key in self._data

    def __len__(self) -> int:
        return len(self._data)

    def clear(self) -> None:
        self._data.clear()


class IdentityMemo(Generic[V]):
    """A memo keyed by the identity of ``objects`` (and an ``extra`` hashable key), of at
    most ``size`` entries; a full memo forgets what it holds."""

    __slots__ = ("__weakref__", "_data", "size")

    def __init__(self, size: int) -> None:
        if size < 1:
            raise ValueError(f"a memo holds at least one entry, not {size}")
        self.size = size
        self._data: dict[tuple[Any, ...], tuple[tuple[object, ...], V]] = {}
        _MEMOS.add(self)

    def get(self, objects: tuple[object, ...], extra: Hashable = ()) -> V | None:
        """The value memoised for these very objects (and ``extra``), or None."""
        if len(objects) == 1:  # the common case, without the general loop
            hit = self._data.get((id(objects[0]), extra))
            if hit is None or hit[0][0] is not objects[0]:
                return None
            return hit[1]
        hit = self._data.get((*map(id, objects), extra))
        if hit is None:
            return None
        kept, value = hit
        for a, b in zip(kept, objects):
            if a is not b:
                return None
        return value

    def put(self, objects: tuple[object, ...], value: V, extra: Hashable = ()) -> V:
        """Memoise ``value`` for ``objects`` (kept alive by the entry) and return it."""
        data = self._data
        if len(data) >= self.size:
            data.clear()
        data[(*map(id, objects), extra)] = (objects, value)
        return value

    def __len__(self) -> int:
        return len(self._data)

    def clear(self) -> None:
        self._data.clear()


def memoised(size: int) -> Callable[[F], F]:
    """``functools.lru_cache(maxsize=size)``, forgotten by :func:`clear_caches`."""

    def wrap(function: F) -> F:
        cached = functools.lru_cache(maxsize=size)(function)
        _MEMOS.add(cached)
        return cached  # type: ignore[return-value]

    return wrap


def clear_caches() -> None:
    """Forget every memo made by this module (and every :func:`memoised` function's)."""
    for memo in list(_MEMOS):
        if isinstance(memo, (Memo, IdentityMemo)):
            memo.clear()
        else:
            memo.cache_clear()
