"""References that combining nested record types label-wise would capture.

A path is read in the innermost enclosing record type that has its first label. When two
record types are combined label-wise (merge, meet) and both have a record type under one
label ``p``, the combined ``p`` has the labels of both: a path inside one side's ``p`` that
read a label of an enclosing record type would be read, afterwards, by a label of ``p``
that only the other side has. :func:`capturing_labels` finds those labels;
:func:`keep_references` rewrites the captured paths of one side to the values they read
(when these are ground) or drops the fields that hold them.

>>> from ttr.parse import parse
>>> a, b = parse("[z : e|p : [x==z : e]]"), parse("[p : [z : e]]")
>>> capturing_labels(b.index["p"], a.index["p"])
frozenset({'z'})
>>> print(keep_references(parse("[z==o1 : e|p : [x==z : e]]"), b, lambda pos, head, side: side.walk(pos, (head,))))
[z==o1 : e|p : [x==o1 : e]]
"""

from __future__ import annotations

from collections.abc import Callable

from ttr.canonical import Canonicaliser, CTerm, Key, closed_term, path_heads
from ttr.restrict import inline_paths, remove
from ttr.types import Field, RecordType, Term

__all__ = ["ValueOf", "capturing_labels", "keep_references", "shared_records"]

ValueOf = Callable[[Key, str, Canonicaliser], CTerm]
"""Given a scope position, a label bound there in the side being fixed, and that side's
canonicaliser, the canonical value the label has once the two sides are combined."""


def capturing_labels(a: RecordType, b: RecordType) -> frozenset[str]:
    """The labels of ``a`` that would capture a path of ``b`` reading an enclosing record
    type, were the two combined label-wise: ``b``'s free heads that ``a`` has and ``b``
    has not."""
    return path_heads(b) & (frozenset(a.labels) - frozenset(b.labels))


def shared_records(
    s: RecordType, t: RecordType, pos: Key = ()
) -> list[tuple[Key, RecordType, RecordType]]:
    """The positions below the top where both sides have a record type, outermost first,
    with the two record types there."""
    out: list[tuple[Key, RecordType, RecordType]] = []
    for f in t.fields:
        old = s.index.get(f.label)
        if isinstance(old, RecordType) and isinstance(f.type, RecordType):
            here = pos + (f.label,)
            out.append((here, old, f.type))
            out.extend(shared_records(old, f.type, here))
    return out


def keep_references(
    s: RecordType, t: RecordType, value_of: ValueOf, *, drop: bool = True
) -> RecordType:
    """``s`` with every field of its nested record types that would, once combined with
    ``t`` label-wise, read one of ``t``'s labels instead of the enclosing label it reads now:
    that path is replaced by the label's ground value (``value_of``); a field left with a
    captured path is removed (``drop=True``, with the fields that read it) or kept."""
    side = Canonicaliser.of(s)
    fields = []
    for f in s.fields:
        g = t.index.get(f.label)
        if isinstance(f.type, RecordType) and isinstance(g, RecordType):
            fixer = _Fixer(side, value_of, drop)
            f = Field(f.label, fixer.fix(f.type, g, frozenset(), (f.label,), ((), s)))
        fields.append(f)
    return RecordType(tuple(fields))


class _Fixer:
    def __init__(self, side: Canonicaliser, value_of: ValueOf, drop: bool) -> None:
        self.side = side
        self.value_of = value_of
        self.drop = drop

    def fix(
        self,
        a: RecordType,
        b: RecordType,
        outer: frozenset[str],
        pos: Key,
        *enclosing: tuple[Key, RecordType],
    ) -> RecordType:
        """``a`` (the fixed side's record type at ``pos``; ``b`` the other's) without
        captured paths; ``outer`` are the labels that, read from here outward, the other
        side's enclosing record types would capture."""
        self.side.records[pos] = a
        la, lb = frozenset(a.labels), frozenset(b.labels)
        captured = (outer - la) | (lb - la)
        fields: list[Field] = []
        gone: list[str] = []
        for f in a.fields:
            g = b.index.get(f.label)
            if isinstance(f.type, RecordType) and isinstance(g, RecordType):
                inner = self.fix(f.type, g, captured, pos + (f.label,), *enclosing, (pos, a))
                fields.append(Field(f.label, inner))
                continue
            heads = path_heads(f.type) & captured
            if heads:
                f = Field(f.label, inline_paths(f.type, self._values(heads, enclosing)))
                if path_heads(f.type) & captured:
                    gone.append(f.label)
            fields.append(f)
        out = RecordType(tuple(fields))
        if gone and self.drop:
            return remove(out, gone)
        return out

    def _values(
        self, heads: frozenset[str], enclosing: tuple[tuple[Key, RecordType], ...]
    ) -> dict[str, Term]:
        out: dict[str, Term] = {}
        for head in heads:
            scope = next((p for p, r in reversed(enclosing) if head in r.index), None)
            if scope is None:
                continue
            value = closed_term(self.value_of(scope, head, self.side))
            if value is not None:
                out[head] = value
        return out
