"""Merging record types: DyLan's asymmetric ``++`` and the symmetric merge.

>>> from ttr.types import *
>>> s = RecordType.of(("x", E), ("head", Singleton(E, Path.of("x"))))
>>> t = RecordType.of(("x", Singleton(E, Const("john"))), ("p", PType("man", (Path.of("x"),))))
>>> print(merge(s, t))
[head==x : e|x==john : e|p==man(x) : t]
>>> print(evaluate_merges(Lambda("R", None, MergeType(s, t))))
R^[head==x : e|x==john : e|p==man(x) : t]
"""

from __future__ import annotations

from typing import assert_never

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

__all__ = ["evaluate_merges", "merge", "symmetric_merge"]


def merge(s: Type, t: Type) -> Type:
    """DyLan's asymmetric merge ``s ++ t``: the right side wins on shared labels.

    For record types: ``s``'s fields whose labels ``t`` lacks, in order, then ``t``'s
    fields; a label both have gets ``t``'s type, except that two record types under one
    label are merged recursively (as DyLan does). ``Bottom`` absorbs; ``Top`` and ``[]``
    are neutral. When a side is not a record type (a variable, a lambda still to be
    applied) the merge stays unevaluated as a ``MergeType``.

    Laws (tests of the same name in ``tests/ttr/test_merge.py``):

    - asymmetric merge right side wins: every field of ``t`` is, in ``merge(s, t)``,
      exactly ``t``'s (or, for two record types, their merge), so ``merge(s, t) <= t``;
      a label only ``s`` has keeps ``s``'s type;
    - merge with the empty record type is the identity on either side.

    >>> from ttr.types import *
    >>> print(merge(RecordType.of(("x", E)), RecordType.of(("x", Singleton(E, Const("john"))))))
    [x==john : e]
    >>> merge(Var("R"), RecordType.EMPTY)
    MergeType(left=Var(name='R'), right=RecordType(fields=()))
    """
    if isinstance(s, Bottom) or isinstance(t, Bottom):
        return BOTTOM
    if isinstance(s, Top):
        return t
    if isinstance(t, Top):
        return s
    if isinstance(s, RecordType) and isinstance(t, RecordType):
        return _records(s, t)
    return MergeType(s, t)


def _records(s: RecordType, t: RecordType) -> RecordType:
    sindex = s.index
    out = [f for f in s.fields if f.label not in t.index]
    for f in t.fields:
        old = sindex.get(f.label)
        if isinstance(old, RecordType) and isinstance(f.type, RecordType):
            out.append(Field(f.label, _records(old, f.type)))
        else:
            out.append(f)
    return RecordType(tuple(out))


def symmetric_merge(s: Type, t: Type) -> Type:
    """The symmetric merge: the normalised meet (see :func:`ttr.meet.meet` and
    :func:`ttr.subtype.normalise`): commutative up to field order, ``Bottom`` on a clash.

    >>> from ttr.types import *
    >>> a = RecordType.of(("x", E), ("y", Singleton(E, Path.of("x"))))
    >>> print(symmetric_merge(a, RecordType.of(("x", Singleton(E, Const("john"))))))
    [x==john : e|y==john : e]
    """
    from ttr.meet import meet
    from ttr.subtype import normalise

    return normalise(evaluate_merges(meet(evaluate_merges(s), evaluate_merges(t))))


def _beta(app: Application) -> Type | None:
    """One beta step by ``ttr.substitute.beta_reduce`` when that module is available."""
    if not isinstance(app.functor, Lambda):
        return None
    try:
        from ttr.substitute import beta_reduce  # type: ignore[import-not-found, unused-ignore]
    except ImportError:
        return None
    out = beta_reduce(app)
    return None if out == app else out  # type: ignore[no-any-return, unused-ignore]


def evaluate_merges(t: Type) -> Type:
    """Reduce every ``MergeType`` node whose sides (once reduced) are record types.

    A lambda applied to an argument (``Application``) is beta-reduced first when
    ``ttr.substitute`` provides ``beta_reduce``.

    Law: the result has no ``MergeType`` node with two record-type sides; a type without
    ``MergeType`` or ``Application`` nodes is returned unchanged.

    >>> from ttr.types import *
    >>> m = MergeType(RecordType.of(("x", E)), MergeType(RecordType.EMPTY, RecordType.of(("y", E))))
    >>> print(evaluate_merges(m))
    [x : e|y : e]
    >>> evaluate_merges(MergeType(Var("R"), RecordType.EMPTY))
    MergeType(left=Var(name='R'), right=RecordType(fields=()))
    """
    match t:
        case MergeType(left, right):
            a, b = evaluate_merges(left), evaluate_merges(right)
            if isinstance(a, (RecordType, Top, Bottom)) and isinstance(
                b, (RecordType, Top, Bottom)
            ):
                return merge(a, b)
            return t if (a is left and b is right) else MergeType(a, b)
        case RecordType():
            fields = tuple(Field(f.label, evaluate_merges(f.type)) for f in t.fields)
            if all(f.type is g.type for f, g in zip(fields, t.fields)):
                return t
            return RecordType(fields)
        case Singleton(base, value):
            b2 = evaluate_merges(base)
            return t if b2 is base else Singleton(b2, value)
        case FunctionType(domain, codomain):
            d, c = evaluate_merges(domain), evaluate_merges(codomain)
            return t if (d is domain and c is codomain) else FunctionType(d, c)
        case Lambda(var, domain, body):
            d2 = None if domain is None else evaluate_merges(domain)
            b3 = evaluate_merges(body)
            return t if (d2 is domain and b3 is body) else Lambda(var, d2, b3)
        case ListType(element):
            e2 = evaluate_merges(element)
            return t if e2 is element else ListType(e2)
        case MeetType(left, right):
            a2, b4 = evaluate_merges(left), evaluate_merges(right)
            return t if (a2 is left and b4 is right) else MeetType(a2, b4)
        case JoinType(left, right):
            a3, b5 = evaluate_merges(left), evaluate_merges(right)
            return t if (a3 is left and b5 is right) else JoinType(a3, b5)
        case Application(functor, argument):
            f2, a4 = evaluate_merges(functor), evaluate_merges(argument)
            reduced = _beta(Application(f2, a4))
            if reduced is not None:
                return evaluate_merges(reduced)
            return t if (f2 is functor and a4 is argument) else Application(f2, a4)
        case BasicType() | PType() | Var() | Top() | Bottom():
            return t
        case _:
            assert_never(t)
