"""A persistent tuple: the words and the earlier clauses of a parse.

A parse that goes on for thousands of words (a long text, a long dialogue) must not pay
for its history at every step: a :class:`Chain` adds an item in constant time and space
(the new chain shares the old one), knows its length and hash without walking, and
compares with another chain by walking only as far as they differ (chains built one from
the other share their tails, which compare by identity). It behaves as a tuple, oldest
first: ``len``, iteration, indexing (``[-1]`` in constant time), ``+`` with a tuple, and
``==`` / ``hash`` consistent with other chains.

A chain made with a ``window`` keeps only its most recent items once it is longer than
``2 * window``: it then starts again from its last ``window`` items (amortised constant
time), and ``dropped`` counts the items it forgot. What a chain holds depends only on the
items added and their number, so equal histories give equal chains.

Laws (Hypothesis tests of the same names): ``chain_is_its_tuple``: a chain without window
compares, iterates and indexes as the tuple of its items and hashes as any chain of the
same items; ``adding_shares_the_chain``: ``c + (x,)`` has ``c`` as its tail;
``window_keeps_the_recent_items``: a windowed chain holds the last items of the tuple
of all its items, ``window`` to ``2 * window`` of them (``len`` counts those it holds).

>>> c = Chain() + ("a", "b")
>>> len(c), c[-1], list(c), c == ("a", "b"), hash(c) == hash(Chain(("a",)) + ("b",))
(2, 'b', ['a', 'b'], True, True)
>>> w = Chain(window=2) + tuple("abcde")
>>> list(w), len(w), w.dropped
(['d', 'e'], 2, 3)
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any, Generic, TypeVar, overload

__all__ = ["Chain"]

T = TypeVar("T")


class Chain(Generic[T]):
    """An immutable sequence with constant-time append (see the module docstring)."""

    __slots__ = ("_hash", "_len", "dropped", "last", "rest", "window")

    last: Any
    rest: Chain[T] | None

    def __init__(self, items: Iterable[T] = (), window: int | None = None) -> None:
        if window is not None and window < 1:
            raise ValueError(f"a window holds at least one item, not {window}")
        node = _empty(window) + tuple(items)
        self.last, self.rest, self._len, self._hash = node.last, node.rest, node._len, node._hash
        self.dropped, self.window = node.dropped, window

    def _cons(self, item: T) -> Chain[T]:
        new: Chain[T] = Chain.__new__(Chain)
        new.last, new.rest, new._len, new.window = item, self, self._len + 1, self.window
        new.dropped = self.dropped
        new._hash = hash((self._hash, item))
        if new.window is not None and new._len > 2 * new.window:
            kept = list(new._newest(new.window))[::-1]
            base: Chain[T] = _empty(new.window)
            base.dropped = new.dropped + new._len - new.window
            base._hash = hash(base.dropped)
            new = base
            for x in kept:
                new = new._cons(x)
        return new

    def __add__(self, more: Iterable[T]) -> Chain[T]:
        node = self
        for x in more:
            node = node._cons(x)
        return node

    def __len__(self) -> int:
        return self._len

    def __bool__(self) -> bool:
        return self._len > 0

    def __hash__(self) -> int:
        return self._hash

    def _newest(self, n: int | None = None) -> Iterator[T]:
        node: Chain[T] | None = self
        k = 0
        while node is not None and node._len > 0 and (n is None or k < n):
            yield node.last
            node = node.rest
            k += 1

    def __reversed__(self) -> Iterator[T]:
        return self._newest()

    def __iter__(self) -> Iterator[T]:
        return iter(list(self._newest())[::-1])

    @overload
    def __getitem__(self, i: int) -> T: ...

    @overload
    def __getitem__(self, i: slice) -> tuple[T, ...]: ...

    def __getitem__(self, i: int | slice) -> T | tuple[T, ...]:
        if isinstance(i, slice):
            return tuple(self)[i]
        n = i + self._len if i < 0 else i
        if not 0 <= n < self._len:
            raise IndexError("chain index out of range")
        for k, x in enumerate(self._newest()):
            if k == self._len - 1 - n:
                return x
        raise IndexError("chain index out of range")

    def __eq__(self, other: object) -> bool:
        if isinstance(other, tuple):
            return self.dropped == 0 and len(other) == self._len and \
                all(a == b for a, b in zip(self, other))
        if not isinstance(other, Chain):
            return NotImplemented
        a: Chain[T] | None = self
        b: Chain[T] | None = other
        while a is not b:
            if a is None or b is None or a._len != b._len or a._hash != b._hash \
                    or a.dropped != b.dropped:
                return False
            if a._len == 0:
                return True
            if a.last != b.last:
                return False
            a, b = a.rest, b.rest
        return True

    def __ne__(self, other: object) -> bool:
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    def __repr__(self) -> str:
        return f"Chain({list(self)!r})"


def _empty(window: int | None) -> Chain[Any]:
    """A new empty chain (not built through ``__init__``)."""
    c: Chain[Any] = Chain.__new__(Chain)
    c.last, c.rest, c._len, c._hash, c.dropped, c.window = None, None, 0, hash(()), 0, window
    return c
