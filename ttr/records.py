"""Records: immutable mappings from labels to values, the objects record types classify.

A record ``[x=o1|p=e1|r=[y=o2]]`` maps labels to values: objects of a model (any hashable
value, usually a name such as ``"o1"``), nested :class:`Record` s, tuples (witnesses of list
types), or proofs of ptypes (any hashable value; :func:`ttr.of_type.of_type` asks the model
whether the ptype holds and ignores the proof object itself; :class:`Proof` is the proof
the package makes itself, ``red(o1)``). Records are equal when they have the same
label-value pairs, in any order. :func:`parse_record` reads the printed form back.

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
import re
from collections.abc import Hashable, Iterable, Iterator, Mapping
from typing import ClassVar, Final

import attrs

from ttr.errors import TTRError

__all__ = ["MAX_RECORD_DEPTH", "MISSING", "Proof", "Record", "Value", "parse_record"]

Value = Hashable
"""What a record's field holds: an object, a nested :class:`Record`, a tuple, a proof."""


class _Missing(enum.Enum):
    """The result of looking up a path a record does not have."""

    MISSING = "MISSING"

    def __repr__(self) -> str:
        return "MISSING"


MISSING: Final = _Missing.MISSING


@attrs.frozen
class Proof:
    """The canonical proof of the ptype ``pred(*args)`` (a witness of it, and of DyLan's
    type ``t`` of propositions).

    >>> str(Proof("near", ("o1", "o2")))
    'near(o1, o2)'
    """

    pred: str
    args: tuple[Hashable, ...]

    def __str__(self) -> str:
        return f"{self.pred}({', '.join(_show(a) for a in self.args)})"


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


# ------------------------------------------------------------------------------ reading

MAX_RECORD_DEPTH = 100
"""How deep :func:`parse_record` lets records nest."""

_TOKEN = re.compile(
    r'\s*(?:(?P<punct>[\[\]|,=()])|(?P<str>"(?:[^"\\]|\\.)*")|(?P<name>[^\s\[\]|,=()"]+))'
)


def parse_record(text: str) -> Record:
    """Read a record as ``str`` prints it, ``[x=o1|r=[y=o2]|l=(a, b)]`` (``,`` may separate
    fields too, and ``"..."`` quotes a value with spaces or brackets); values are names,
    nested records and tuples.

    >>> parse_record("[x=o1|r=[y=o2]|l=(a, b)]") == Record.of(x="o1", r=Record.of(y="o2"), l=("a", "b"))
    True
    >>> parse_record("[x=o1|x=o2]")
    Traceback (most recent call last):
    ...
    ttr.errors.TTRError: not a record: duplicate label 'x' in record
    """
    tokens = [m.group(m.lastgroup or "") for m in _scan(text)]
    reader = _RecordReader(tokens)
    try:
        value = reader.value(0)
        if reader.pos != len(tokens) or not isinstance(value, Record):
            raise TTRError("a record is written [label=value|...]")
    except TTRError as exc:
        raise TTRError(f"not a record: {exc}") from None
    return value


def _scan(text: str) -> list[re.Match[str]]:
    out = []
    pos, n = 0, len(text.rstrip())
    while pos < n:
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            raise TTRError(f"not a record: unexpected {text[pos]!r} at {pos + 1}")
        out.append(m)
        pos = m.end()
    return out


class _RecordReader:
    def __init__(self, tokens: list[str]) -> None:
        self.tokens = tokens
        self.pos = 0

    def peek(self) -> str:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else ""

    def take(self, want: str | None = None) -> str:
        tok = self.peek()
        if tok == "" or (want is not None and tok != want):
            raise TTRError(f"expected {want or 'a value'} at token {self.pos + 1}, got {tok!r}")
        self.pos += 1
        return tok

    def value(self, depth: int) -> Value:
        if depth > MAX_RECORD_DEPTH:
            raise TTRError(f"nested deeper than {MAX_RECORD_DEPTH}")
        tok = self.peek()
        if tok == "[":
            return self.record(depth)
        if tok == "(":
            self.take("(")
            items = self.items(")", depth)
            return tuple(items)
        tok = self.take()
        if tok in "[]|,=()":
            raise TTRError(f"unexpected {tok!r}")
        return re.sub(r"\\(.)", r"\1", tok[1:-1]) if tok.startswith('"') else tok

    def items(self, close: str, depth: int) -> list[Value]:
        out: list[Value] = []
        while self.peek() != close:
            if out:
                self.take(",")
            out.append(self.value(depth + 1))
        self.take(close)
        return out

    def record(self, depth: int) -> Record:
        self.take("[")
        pairs: list[tuple[str, Value]] = []
        while self.peek() != "]":
            if pairs:
                sep = self.take()
                if sep not in ("|", ","):
                    raise TTRError(f"expected '|' between fields, got {sep!r}")
            label = self.take()
            self.take("=")
            pairs.append((label, self.value(depth + 1)))
        self.take("]")
        return Record(tuple(pairs))
