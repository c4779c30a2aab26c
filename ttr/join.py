"""The join (least upper bound) of two TTR types.

>>> from ttr.types import *
>>> a = RecordType.of(("x", Singleton(E, Const("o1"))), ("p", PType("red", (Path.of("x"),))))
>>> b = RecordType.of(("x", Singleton(E, Const("o1"))), ("q", PType("square", (Path.of("x"),))))
>>> print(join(a, b))
[x==o1 : e]
>>> print(join(RecordType.of(("x", Singleton(E, Const("o1")))), RecordType.of(("x", Singleton(E, Const("o2"))))))
[x : (e_{o1} || e_{o2})]
"""

from __future__ import annotations

from ttr.canonical import path_heads
from ttr.subtype import is_subtype
from ttr.types import (
    TOP,
    Bottom,
    Field,
    JoinType,
    RecordType,
    Singleton,
    Top,
    Type,
)

__all__ = ["join"]


def join(s: Type, t: Type) -> Type:
    """The least upper bound of ``s`` and ``t``: what witnesses either.

    If one argument is a subtype of the other, the other is the result. Two record types
    join label-wise: the labels they share, each with the join of its two types (two
    record types recursively, equal manifest values kept, otherwise a ``JoinType`` of the
    field types); a field that reads a label that did not survive is dropped too (it would
    be ill-formed). Any other pair gives a ``JoinType``.

    Laws (Hypothesis tests of the same name in ``tests/ttr/test_join.py``), equalities up
    to equivalence (mutual subtyping):

    - join is an upper bound: ``a <= join(a, b)`` and ``b <= join(a, b)``;
    - join is the least upper bound among record types: ``a <= c`` and ``b <= c`` imply
      ``join(a, b) <= c``;
    - commutative, idempotent ``join(a, a) == a``;
    - absorption with meet: ``meet(a, join(a, b)) == a`` and ``join(a, meet(a, b)) == a``;
    - bottom and top: ``join(a, Bottom) == a``, ``join(a, Top) == Top``.

    >>> from ttr.types import *
    >>> join(E, BOTTOM), join(E, TOP)
    (BasicType(name='e'), Top())
    >>> print(join(RecordType.of(("x", E), ("y", E)), RecordType.of(("y", E))))
    [y : e]
    """
    if isinstance(s, Bottom) or isinstance(t, Top):
        return t
    if isinstance(t, Bottom) or isinstance(s, Top):
        return s
    if s == t or is_subtype(t, s):
        return s
    if is_subtype(s, t):
        return t
    if isinstance(s, RecordType) and isinstance(t, RecordType):
        return _records(s, t)
    return JoinType(s, t)


def _field_join(a: Type, b: Type) -> Type:
    if a == b:
        return a
    if isinstance(a, RecordType) and isinstance(b, RecordType):
        return join(a, b)
    if isinstance(a, Singleton) and isinstance(b, Singleton) and a.value == b.value:
        return Singleton(_field_join(a.base, b.base), a.value)
    if isinstance(a, Top) or isinstance(b, Top):
        return TOP
    return JoinType(a, b)


def _records(s: RecordType, t: RecordType) -> RecordType:
    tindex = t.index
    fields = [
        Field(f.label, _field_join(f.type, tindex[f.label])) for f in s.fields if f.label in tindex
    ]
    # drop fields that read a label that is gone, until none does
    while True:
        present = {f.label for f in fields}
        outer = (set(s.labels) | set(t.labels)) - present
        keep = []
        for f in fields:
            if path_heads(f.type) & outer:
                continue
            keep.append(f)
        if len(keep) == len(fields):
            return RecordType(tuple(fields))
        fields = keep
