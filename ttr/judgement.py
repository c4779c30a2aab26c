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

import re
from collections.abc import Hashable, Iterable, Mapping
from typing import Protocol, runtime_checkable

import attrs

from ttr.errors import TTRError
from ttr.records import Proof

__all__ = ["DegreeTable", "Judge", "Model"]


@runtime_checkable
class Judge(Protocol):
    """Anything that gives a degree of belief in ``pred(*args)``, or ``None`` (no opinion)."""

    def degree(self, pred: str, args: tuple[Hashable, ...]) -> float | None: ...


@attrs.frozen
class DegreeTable:
    """A judge from a table: ``(pred, args) -> degree`` (no opinion elsewhere).

    >>> DegreeTable.of({("red", ("o1",)): 0.8}).degree("red", ("o1",))
    0.8
    """

    degrees: Mapping[tuple[str, tuple[Hashable, ...]], float] = attrs.field(eq=False)
    _key: frozenset[tuple[tuple[str, tuple[Hashable, ...]], float]] = attrs.field(
        init=False, repr=False
    )

    def __attrs_post_init__(self) -> None:
        object.__setattr__(self, "_key", frozenset(self.degrees.items()))

    @classmethod
    def of(cls, degrees: Mapping[tuple[str, tuple[Hashable, ...]], float]) -> DegreeTable:
        for (pred, args), d in degrees.items():
            if not 0.0 <= d <= 1.0:
                raise TTRError(f"the degree of {pred}{args} must be in [0, 1], not {d}")
        return cls(dict(degrees))

    def degree(self, pred: str, args: tuple[Hashable, ...]) -> float | None:
        return self.degrees.get((pred, args))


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

    @classmethod
    def from_mapping(cls, data: Mapping[str, object]) -> Model:
        """A model from plain data (a JSON object, say)::

            {"basic": {"e": ["o1", "o2"]},
             "facts": ["red(o1)", ["near", ["o1", "o2"]]],
             "degrees": {"square(o1)": 0.8},
             "threshold": 0.5}

        A fact or degree key is ``pred(arg, ...)`` or ``[pred, [args...]]``; every key is
        optional. Raises :class:`~ttr.errors.TTRError` for anything else.

        >>> m = Model.from_mapping({"facts": ["red(o1)"], "degrees": {"square(o1)": 0.8}})
        >>> m.degree("red", ("o1",)), m.degree("square", ("o1",)), m.holds("square", ("o1",))
        (1.0, 0.8, True)
        """
        unknown = set(data) - {"basic", "facts", "degrees", "threshold"}
        if unknown:
            raise TTRError(f"unknown model keys {sorted(unknown)}")
        basic = data.get("basic", {})
        if not isinstance(basic, Mapping) or not all(
            isinstance(v, (list, tuple)) for v in basic.values()
        ):
            raise TTRError("basic must map basic type names to lists of objects")
        facts = data.get("facts", [])
        if not isinstance(facts, (list, tuple)):
            raise TTRError("facts must be a list")
        degrees = data.get("degrees", {})
        if not isinstance(degrees, Mapping):
            raise TTRError("degrees must map judgements to numbers")
        threshold = data.get("threshold", 0.5)
        if not isinstance(threshold, (int, float)):
            raise TTRError("threshold must be a number")
        table = {}
        for key, d in degrees.items():
            if not isinstance(d, (int, float)):
                raise TTRError(f"the degree of {key} must be a number")
            table[_judgement(key)] = float(d)
        judges = (DegreeTable.of(table),) if table else ()
        return cls.of(
            {str(k): [str(o) for o in v] for k, v in basic.items()},
            [_judgement(f) for f in facts],
            judges,
            float(threshold),
        )

    def objects(self) -> frozenset[Hashable]:
        """The objects the model mentions: basic types' witnesses and facts' arguments."""
        out: set[Hashable] = set()
        for members in self.basic.values():
            out |= members
        for _, args in self.facts:
            out.update(args)
        for judge in self.judges:
            if isinstance(judge, DegreeTable):
                for _, args in judge.degrees:
                    out.update(args)
        return frozenset(out)

    def witnesses_basic(self, obj: Hashable, name: str) -> bool:
        """Does ``obj`` witness the basic type ``name``? Open basic types admit everything,
        and a :class:`~ttr.records.Proof` witnesses ``t`` (DyLan's type of propositions)."""
        members = self.basic.get(name)
        if members is None or (name == "t" and isinstance(obj, Proof)):
            return True
        return obj in members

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


def _judgement(spec: object) -> tuple[str, tuple[Hashable, ...]]:
    """``"red(o1)"`` or ``["red", ["o1"]]`` as ``("red", ("o1",))``."""
    if isinstance(spec, (list, tuple)) and len(spec) == 2 and isinstance(spec[0], str):
        args = spec[1]
        if isinstance(args, (list, tuple)) and all(isinstance(a, str) for a in args):
            return spec[0], tuple(args)
    if isinstance(spec, str):
        m = _CALL.fullmatch(spec.strip())
        if m is not None:
            inner = m.group(2).strip()
            return m.group(1), tuple(a.strip() for a in inner.split(",")) if inner else ()
    raise TTRError(f"a judgement is written pred(arg, ...) or [pred, [args]], not {spec!r}")


_CALL = re.compile(r"([^\s(),]+)\(([^()]*)\)")
