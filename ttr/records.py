"""Records: immutable mappings from labels to values, the objects record types classify.

A record ``[x=o1|p=e1|r=[y=o2]]`` maps labels to values: objects of a model (any hashable
value, usually a name such as ``"o1"``), nested :class:`Record` s, tuples (witnesses of list
types), or proofs of ptypes (any hashable value; :func:`ttr.of_type.of_type` asks the model
whether the ptype holds and ignores the proof object itself). Records are equal when they
have the same label-value pairs, in any order.

>>> r = Record.of(x="o1", r=Record.of(y="o2"))
>>> r["x"], r.at(("r", "y"))
('o1', 'o2')
>>> str(r)
'[x=o1|r=[y=o2]]'
>>> r == Record.from_mapping({"r": {"y": "o2"}, "x": "o1"})
True
>>> r.set("z", "o3")
Record(fields=(('x', 'o1'), ('r', Record(fields=(('y', 'o2'),))), ('z', 'o3')))
"""

from __future__ import annotations

import enum
from collections.abc import Hashable, Iterable, Iterator, Mapping
from typing import ClassVar, Final

import attrs

from ttr.errors import TTRError

__all__ = ["MISSING", "Record", "Value"]

Value = Hashable
"""What a record's field holds: an object, a nested :class:`Record`, a tuple, a proof."""


class _Missing(enum.Enum):
    """The result of looking up a path a record does not have."""

    MISSING = "MISSING"

    def __repr__(self) -> str:
        return "MISSING"


MISSING: Final = _Missing.MISSING


def _index(fields: tuple[tuple[str, Value], ...]) -> Mapping[str, Value]:
    index: dict[str, Value] = {}
    for label, value in fields:
        if label in index:
            raise TTRError(f"duplicate label {label!r} in record")
        index[label] = value
    return index


@attrs.frozen
class Record(Mapping[str, Value]):
    """A record: ``(label, value)`` pairs with distinct labels, in order, equal as a set."""

    fields: tuple[tuple[str, Value], ...] = attrs.field(eq=frozenset)
    _by_label: Mapping[str, Value] = attrs.field(init=False, eq=False, repr=False)

    EMPTY: ClassVar[Record]

    def __attrs_post_init__(self) -> None:
        object.__setattr__(self, "_by_label", _index(self.fields))

    # -- constructors
    @classmethod
    def of(cls, **values: Value) -> Record:
        """``Record.of(x="o1", p="e1")``: fields in keyword order."""
        return cls(tuple(values.items()))

    @classmethod
    def from_pairs(cls, pairs: Iterable[tuple[str, Value]]) -> Record:
        return cls(tuple(pairs))

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, object]) -> Record:
        """From a (possibly nested) mapping: inner mappings become records, lists tuples."""
        return cls(tuple((label, _freeze(v)) for label, v in mapping.items()))

    # -- Mapping
    def __getitem__(self, label: str) -> Value:
        return self._by_label[label]

    def __iter__(self) -> Iterator[str]:
        return (label for label, _ in self.fields)

    def __len__(self) -> int:
        return len(self.fields)

    def __contains__(self, label: object) -> bool:
        return label in self._by_label

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(label for label, _ in self.fields)

    def at(self, path: Iterable[str]) -> Value:
        """The value at a label path through nested records, or :data:`MISSING`."""
        value: Value = self
        for label in path:
            if not isinstance(value, Record) or label not in value._by_label:
                return MISSING
            value = value._by_label[label]
        return value

    def set(self, label: str, value: Value) -> Record:
        """A new record with ``label`` set to ``value`` (replaced in place, or appended)."""
        if label in self._by_label:
            return Record(tuple((k, value if k == label else v) for k, v in self.fields))
        return Record(self.fields + ((label, value),))

    def without(self, *labels: str) -> Record:
        """A new record without ``labels``."""
        drop = set(labels)
        return Record(tuple((k, v) for k, v in self.fields if k not in drop))

    def __str__(self) -> str:
        return "[" + "|".join(f"{k}={_show(v)}" for k, v in self.fields) + "]"


def _freeze(v: object) -> Value:
    if isinstance(v, Record):
        return v
    if isinstance(v, Mapping):
        return Record.from_mapping(v)
    if isinstance(v, (list, tuple)):
        return tuple(_freeze(x) for x in v)
    if not isinstance(v, Hashable):
        raise TTRError(f"record values must be hashable, not {type(v).__name__}")
    return v


def _show(v: Value) -> str:
    if isinstance(v, tuple):
        return "(" + ", ".join(_show(x) for x in v) + ")"
    return str(v)


Record.EMPTY = Record(())
