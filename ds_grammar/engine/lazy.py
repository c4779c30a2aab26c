"""Memoised lazy sequences of hypotheses: a parse state's level (every parse of the words so
far, computed only as far as asked) and a hypothesis's closure under the computational
actions.

>>> from ds_grammar.engine.hypothesis import AXIOM_REQUIREMENT, Hypothesis
>>> from ds_grammar.engine.tree import Tree
>>> h = Hypothesis(Tree.axiom(AXIOM_REQUIREMENT))
>>> level = Lazy(iter([h, h]))
>>> level.get(0) is h, level.get(1)
(True, None)
>>> len(list(Memo(iter([h, h]))))
2
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence

from ds_grammar.engine.hypothesis import Hypothesis
from ds_grammar.engine.tree import Tree

__all__ = ["Lazy", "Memo"]


class Lazy:
    """A memoised lazy sequence of hypotheses (shared by the states that reach it).

    Level ``i`` is every parse of the words so far in DyLan's depth-first order: the
    children of the first parent of level ``i-1``, then those of the second, and so on.
    Only as much is computed as is asked for, so a parse follows DyLan's first path and
    backtracks (into earlier words too) only when that path dies.
    """

    __slots__ = ("_dedup", "_items", "_seen", "_source", "depth", "parent")

    def __init__(self, source: Iterable[Hypothesis] | None, items: Sequence[Hypothesis] = (),
                 dedup: bool = True, parent: Lazy | None = None) -> None:
        self._items: list[Hypothesis] = list(items)
        self._source = iter(source) if source is not None else None
        self._seen: set[Hypothesis] = set(self._items)
        self._dedup = dedup
        self.parent = parent
        self.depth = 0 if parent is None else parent.depth + 1

    def freeze(self) -> None:
        """Compute no more hypotheses here (a search cannot go back this far any more):
        the level keeps those it has and lets go of the levels before it."""
        self._source = None
        self.parent = None

    def back(self, n: int) -> Lazy | None:
        """The level ``n`` words back (None: not kept)."""
        level: Lazy | None = self
        for _ in range(n):
            if level is None:
                return None
            level = level.parent
        return level

    def get(self, i: int) -> Hypothesis | None:
        while len(self._items) <= i and self._source is not None:
            try:
                h = next(self._source)
            except StopIteration:
                self._source = None
                self.parent = None
                break
            if not self._dedup or h not in self._seen:
                self._seen.add(h)
                self._items.append(h)
        return self._items[i] if i < len(self._items) else None

    def __iter__(self) -> Iterator[Hypothesis]:
        i = 0
        while True:
            h = self.get(i)
            if h is None:
                return
            yield h
            i += 1


class Memo:
    """A memoised lazy sequence (no de-duplication)."""

    __slots__ = ("_items", "_source", "trp")

    def __init__(self, source: Iterable[Hypothesis],
                 trp: dict[int, tuple[Tree, bool]] | None = None) -> None:
        self._items: list[Hypothesis] = []
        self._source: Iterator[Hypothesis] | None = iter(source)
        self.trp = {} if trp is None else trp

    def __iter__(self) -> Iterator[Hypothesis]:
        i = 0
        while True:
            if i < len(self._items):
                yield self._items[i]
                i += 1
                continue
            if self._source is None:
                return
            try:
                self._items.append(next(self._source))
            except StopIteration:
                self._source = None
                return
