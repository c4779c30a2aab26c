"""The judge protocol and the model that judgements are made relative to.

A *judge* gives a degree of belief in an atomic judgement: that objects ``args`` witness
the ptype ``pred(args)`` (``o1 : red(o1)``), or that an object witnesses a basic type. A
plain :class:`Model` holds facts; ``grounding`` supplies judges backed by trained classifiers.
``ttr`` never learns how a judge reaches its degree.

>>> m = Model.of(basic={"e": {"o1", "o2"}}, facts={("red", ("o1",))})
>>> m.holds("red", ("o1",)), m.holds("red", ("o2",))
(True, False)
>>> m.witnesses_basic("o1", "e"), m.witnesses_basic("o3", "e")
(True, False)
>>> class Half:
...     def degree(self, pred, args):
...         return 0.5 if pred == "square" else None
>>> m2 = m.with_judge(Half(), threshold=0.4)
>>> m2.degree("square", ("o2",)), m2.holds("square", ("o2",))
(0.5, True)
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from typing import Protocol, runtime_checkable

import attrs

__all__ = ["Judge", "Model"]


@runtime_checkable
class Judge(Protocol):
    """Anything that gives a degree of belief in ``pred(*args)``, or ``None`` (no opinion)."""

    def degree(self, pred: str, args: tuple[Hashable, ...]) -> float | None: ...


def _freeze_basic(basic: Mapping[str, Iterable[Hashable]]) -> Mapping[str, frozenset[Hashable]]:
    return {name: frozenset(objs) for name, objs in basic.items()}


@attrs.frozen
class Model:
    """Which objects witness which basic types and ptypes.

    ``basic`` maps a basic type's name to its witnesses; a basic type not listed there is
    *open* (any object witnesses it), so a linguist need not enumerate ``e``. ``facts`` are
    ptypes known to hold. ``judges`` are consulted, in order, for ptypes the facts do not
    settle; the first opinion wins and counts as holding when it reaches ``threshold``.
    """

    basic: Mapping[str, frozenset[Hashable]] = attrs.field(factory=dict, eq=False)
    facts: frozenset[tuple[str, tuple[Hashable, ...]]] = frozenset()
    judges: tuple[Judge, ...] = ()
    threshold: float = 0.5
    _basic_key: frozenset[tuple[str, frozenset[Hashable]]] = attrs.field(init=False, repr=False)

    def __attrs_post_init__(self) -> None:
        object.__setattr__(self, "_basic_key", frozenset(self.basic.items()))

    @classmethod
    def of(
        cls,
        basic: Mapping[str, Iterable[Hashable]] | None = None,
        facts: Iterable[tuple[str, tuple[Hashable, ...]]] = (),
        judges: Iterable[Judge] = (),
        threshold: float = 0.5,
    ) -> Model:
        return cls(_freeze_basic(basic or {}), frozenset(facts), tuple(judges), threshold)

    def with_judge(self, judge: Judge, threshold: float | None = None) -> Model:
        """A new model that also consults ``judge``."""
        return attrs.evolve(
            self,
            judges=self.judges + (judge,),
            threshold=self.threshold if threshold is None else threshold,
        )

    def with_facts(self, facts: Iterable[tuple[str, tuple[Hashable, ...]]]) -> Model:
        return attrs.evolve(self, facts=self.facts | frozenset(facts))

    def witnesses_basic(self, obj: Hashable, name: str) -> bool:
        """Does ``obj`` witness the basic type ``name``? Open basic types admit everything."""
        members = self.basic.get(name)
        return True if members is None else obj in members

    def degree(self, pred: str, args: tuple[Hashable, ...]) -> float:
        """Degree of belief that ``pred(*args)`` holds: 1.0 for a fact, else the first judge's
        opinion, else 0.0."""
        if (pred, args) in self.facts:
            return 1.0
        for judge in self.judges:
            d = judge.degree(pred, args)
            if d is not None:
                return float(d)
        return 0.0

    def holds(self, pred: str, args: tuple[Hashable, ...]) -> bool:
        """Is ``pred(*args)`` judged to hold (degree at or above the threshold)?"""
        return self.degree(pred, args) >= self.threshold
