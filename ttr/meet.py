"""The meet (greatest lower bound) of two TTR types.

>>> from ttr.types import *
>>> a = RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),))))
>>> b = RecordType.of(("x", Singleton(E, Const("o1"))), ("q", PType("square", (Path.of("x"),))))
>>> print(meet(a, b))
[x==o1 : e|p==red(x) : t|q==square(x) : t]
>>> print(meet(RecordType.of(("x", Singleton(E, Const("o1")))), RecordType.of(("x", Singleton(E, Const("o2"))))))
Bot
"""

from __future__ import annotations

from typing import assert_never

from ttr.canonical import (
    Canonicaliser,
    CTerm,
    Key,
    distinct_ground,
    is_ground,
    normalise,
    singleton_leaves,
)
from ttr.capture import capturing_labels, keep_references
from ttr.substitute import evaluate_merges
from ttr.subtype import is_subtype
from ttr.types import (
    BOTTOM,
    Application,
    BasicType,
    Bottom,
    Field,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    PType,
    RecordType,
    Singleton,
    Top,
    Type,
    Var,
)

__all__ = ["meet", "symmetric_merge"]


def meet(s: Type, t: Type) -> Type:
    """The greatest lower bound of ``s`` and ``t``: what witnesses both.

    Record types meet label-wise (DyLan's symmetric merge, before normalisation): the
    union of the labels, a shared label getting the meet of its two types. Two manifest
    values for one label that resolve (through manifest chains, in the merged record type)
    to different constants clash, and the whole meet is ``Bottom`` (distinct constants
    name distinct individuals). Other pairs that are not subtypes of one another give a
    ``MeetType``. If one argument is a subtype of the other, it is the result.

    Laws (Hypothesis tests of the same name in ``tests/ttr/test_meet.py``), equalities up
    to equivalence (mutual subtyping):

    - meet is a lower bound: ``meet(a, b) <= a`` and ``meet(a, b) <= b``;
    - meet is the greatest lower bound: ``c <= a`` and ``c <= b`` imply ``c <= meet(a, b)``;
    - commutative ``meet(a, b) == meet(b, a)``, associative
      ``meet(meet(a, b), c) == meet(a, meet(b, c))``, idempotent ``meet(a, a) == a``;
    - bottom and top: ``meet(a, Bottom) == Bottom``, ``meet(a, Top) == a``.

    >>> from ttr.types import *
    >>> meet(E, TOP), meet(E, BOTTOM)
    (BasicType(name='e'), Bottom())
    >>> print(meet(PType("red", ()), PType("square", ())))
    (red() && square())
    """
    if isinstance(s, Top) or isinstance(t, Bottom):
        return t
    if isinstance(t, Top) or isinstance(s, Bottom):
        return s
    if s == t or is_subtype(s, t):
        return s
    if is_subtype(t, s):
        return t
    if isinstance(s, RecordType) and isinstance(t, RecordType):
        return _records(s, t)
    if isinstance(s, RecordType) and isinstance(t, MeetType) or \
            isinstance(t, RecordType) and isinstance(s, MeetType):
        return _into_conjunction(s, t)
    return _other(s, t)


def _conjuncts(t: Type) -> list[Type]:
    return _conjuncts(t.left) + _conjuncts(t.right) if isinstance(t, MeetType) else [t]


def _into_conjunction(s: Type, t: Type) -> Type:
    """A record type met with a conjunction that holds one: the record types meet
    label-wise, so a conjunction keeps at most one record type whichever way it was
    built (associativity)."""
    parts = _conjuncts(s) + _conjuncts(t)
    records = [p for p in parts if isinstance(p, RecordType)]
    if len(records) < 2:
        return _other(s, t)
    rec: Type = records[0]
    for r in records[1:]:
        rec = meet(rec, r)
    out = rec
    for p in parts:
        if not isinstance(p, RecordType):
            out = meet(out, p)
    return out


def _other(s: Type, t: Type) -> Type:
    """Meet of two types that are not both record types and not comparable."""
    match s:
        case Singleton(base, value):
            if isinstance(t, Singleton):
                if distinct_ground(
                    Canonicaliser().canon_term((), value), Canonicaliser().canon_term((), t.value)
                ):
                    return BOTTOM
                if value == t.value:
                    return _singleton(meet(base, t.base), value)
                return MeetType(s, t)
            return _singleton(meet(base, t), value)
        case ListType(element):
            if isinstance(t, ListType):
                m = meet(element, t.element)
                return ListType(m)
            return MeetType(s, t)
        case (
            BasicType()
            | PType()
            | RecordType()
            | FunctionType()
            | Lambda()
            | Var()
            | MergeType()
            | Application()
            | MeetType()
            | JoinType()
            | Top()
            | Bottom()
        ):
            if isinstance(t, Singleton):
                return _singleton(meet(s, t.base), t.value)
            return MeetType(s, t)
        case _:
            assert_never(s)


def _singleton(base: Type, value: object) -> Type:
    if isinstance(base, Bottom):
        return BOTTOM
    return Singleton(base, value)  # type: ignore[arg-type]


def _value_of(scope: Key, head: str, side: Canonicaliser) -> CTerm:
    # a label's ground value on its own side is its value in the meet too (or Bottom)
    value = side.walk(scope, (head,))
    return value if is_ground(value) else ("p", scope + (head,))


def _records(s: RecordType, t: RecordType) -> Type:
    s, t = (
        keep_references(s, t, _value_of, drop=False),
        keep_references(t, s, _value_of, drop=False),
    )
    fields: list[Field] = []
    tindex = t.index
    for f in s.fields:
        other = tindex.get(f.label)
        if other is None:
            fields.append(f)
        elif (
            isinstance(f.type, RecordType)
            and isinstance(other, RecordType)
            and (capturing_labels(f.type, other) or capturing_labels(other, f.type))
        ):
            # label-wise, one side's nested paths would read the other's labels: keep both
            fields.append(Field(f.label, MeetType(f.type, other)))
        else:
            m = _field_meet(f.type, other)
            if isinstance(m, Bottom):
                return BOTTOM
            fields.append(Field(f.label, m))
    sindex = s.index
    fields.extend(f for f in t.fields if f.label not in sindex)
    merged = RecordType(tuple(fields))
    return _check_clashes(merged)


def _field_meet(a: Type, b: Type) -> Type:
    """Meet of two field types; manifest values are compared later, in the merged record."""
    if a == b:
        return a
    if isinstance(a, Singleton) and isinstance(b, Singleton):
        if a.value == b.value:
            return _singleton(meet(a.base, b.base), a.value)
        return MeetType(a, b)
    if isinstance(a, Singleton) and not isinstance(b, (MeetType, JoinType)):
        return _singleton(meet(a.base, b), a.value)
    if isinstance(b, Singleton) and not isinstance(a, (MeetType, JoinType)):
        return _singleton(meet(a, b.base), b.value)
    return meet(a, b)


def _check_clashes(r: RecordType) -> Type:
    """Bottom if a field holds two manifest values that resolve to different constants;
    a field whose manifest values all resolve to one value keeps just one of them."""
    side = Canonicaliser.of(r)
    fields: list[Field] = []
    changed = False
    for f in r.fields:
        leaves = singleton_leaves(f.type)
        if len(leaves) >= 2:
            values = [side.canon_term((), s.value) for s in leaves]
            for v in values[1:]:
                if distinct_ground(values[0], v):
                    return BOTTOM
            if (
                isinstance(f.type, MeetType)
                and all(v == values[0] for v in values)
                and len(leaves) == _leaf_count(f.type)
            ):
                base: Type = leaves[0].base
                for s in leaves[1:]:
                    base = meet(base, s.base)
                if isinstance(base, Bottom):
                    return BOTTOM
                fields.append(Field(f.label, Singleton(base, leaves[0].value)))
                changed = True
                continue
        fields.append(f)
    return RecordType(tuple(fields)) if changed else r


def _leaf_count(t: Type) -> int:
    if isinstance(t, MeetType):
        return _leaf_count(t.left) + _leaf_count(t.right)
    return 1


def symmetric_merge(s: Type, t: Type) -> Type:
    """The symmetric merge: the meet, normalised (:func:`ttr.canonical.normalise`), after
    evaluating merge nodes: commutative up to field order, ``Bottom`` on a clash.

    Laws (tests of the same name in ``tests/ttr/test_meet.py``): the symmetric merge is the
    normalised meet, and commutative up to equivalence.

    >>> from ttr.types import *
    >>> a = RecordType.of(("x", E), ("y", Singleton(E, Path.of("x"))))
    >>> print(symmetric_merge(a, RecordType.of(("x", Singleton(E, Const("john"))))))
    [x==john : e|y==john : e]
    """
    return normalise(evaluate_merges(meet(evaluate_merges(s), evaluate_merges(t))))
