"""Field shapes: a field's type with its labels forgotten (``x==red : e`` is
``(m, e, red)``, ``pred==circle(x) : cn`` is ``(a, cn, circle, 1)``, ``+Q`` is
``question``), what the generator's estimate compares, and the admissible lower bound on
the words still needed (:func:`lower_bound`)."""

from __future__ import annotations

from collections import Counter
from typing import Any

import attrs

from ds_grammar.engine import labels as EL
from ttr.memo import Memo
from ttr.types import (
    Apply,
    BasicType,
    Const,
    JoinType,
    Lambda,
    MeetType,
    MergeType,
    PType,
    RecordType,
    Singleton,
    Type,
)

__all__ = ["QUESTION_MARK", "QUESTION_SHAPE", "Shape", "action_shapes", "content_names",
           "fingerprint", "formula_shapes", "is_content", "lower_bound", "name_counts",
           "provides", "same_content", "shape", "shape_distance", "wild"]

Shape = tuple[str, ...]


def shape(t: Type) -> Shape:
    """A field's type with its labels forgotten: what the heuristic compares."""
    match t:
        case BasicType(name=n):
            return ("b", n)
        case Singleton(base=BasicType(name=b), value=Const(name=v)):
            return ("m", b, v)
        case Singleton(base=BasicType(name=b), value=Apply(functor=f, args=args)):
            return ("a", b, f, str(len(args)))
        case Singleton(base=BasicType(name=b)):
            return ("s", b)
        case PType(pred=p, args=args):
            return ("p", p, str(len(args)))
        case _:
            return ("o", type(t).__name__)


def fingerprint(t: Type) -> Counter[Shape]:
    """The multiset of field shapes of a record type (``head`` left out)."""
    if not isinstance(t, RecordType):
        return Counter({("o", type(t).__name__): 1})
    return Counter(shape(f.type) for f in t.fields if f.label != "head")


def name_counts(t: Type) -> Counter[str]:
    """How many fields of a record type have each constant, predicate and functor.

    >>> from ttr.parse import parse
    >>> sorted(name_counts(parse("[x==this : e|p==def(x) : t|y : e|q==def(y) : t]")).items())
    [('def', 2), ('this', 1)]
    """
    out: Counter[str] = Counter()
    if isinstance(t, RecordType):
        for f in t.fields:
            match f.type:
                case Singleton(value=Const(name=v)):
                    out[v] += 1
                case Singleton(value=Apply(functor=fn)):
                    out[fn] += 1
                case PType(pred=p):
                    out[p] += 1
                case _:
                    pass
    return out


def content_names(t: Type) -> frozenset[str]:
    """Constants, predicates and functors of a record type (what words must say)."""
    return frozenset(name_counts(t))


def is_content(s: Shape) -> bool:
    """A content shape: a manifest value, an applied functor, a predicate."""
    return s[0] in "map"


def lower_bound(missing: frozenset[Shape], covers: dict[Shape, int]) -> int | None:
    """Words still needed to put ``missing`` (goal shapes) when ``covers[s]`` is the set
    (a bit mask) of candidate words that can put ``s``: the size of a set of missing shapes
    whose provider sets are pairwise disjoint, chosen greedily from the rarest; None when a
    shape has no provider at all.

    >>> lower_bound(frozenset({("m", "e", "red"), ("p", "color", "1"), ("m", "es", "eq")}),
    ...             {("m", "e", "red"): 0b01, ("p", "color", "1"): 0b01, ("m", "es", "eq"): 0b10})
    2
    >>> lower_bound(frozenset({("m", "e", "blorp")}), {}) is None
    True
    """
    masks = []
    for s in missing:
        m = covers.get(s, 0)
        if not m:
            return None
        masks.append(m)
    masks.sort(key=lambda m: (m.bit_count(), m))
    used = n = 0
    for m in masks:
        if not m & used:
            used |= m
            n += 1
    return n


def shape_distance(sem: Type, goal: Type) -> int:
    """How far a record type is from the goal: the fields (shapes, labels forgotten) one
    has and the other lacks."""
    a, b = fingerprint(sem), fingerprint(goal)
    return sum(((a - b) + (b - a)).values())


def same_content(sem: Type, gshapes: frozenset[Shape]) -> bool:
    """A necessary condition of equivalence, cheap: the same content shapes."""
    if not isinstance(sem, RecordType):
        return True
    return frozenset(s for s in fingerprint(sem) if is_content(s)) == gshapes


QUESTION_MARK = EL.Feature("+Q")
QUESTION_SHAPE: Shape = ("p", "question", "1")


def formula_shapes(t: Any) -> frozenset[Shape]:
    """Every field shape in the formula ``t`` (memoised by value: shapes forget labels
    and field order)."""
    hit = _SHAPES.get(t)
    if hit is not None:
        return hit
    out: set[Shape] = set()
    _walk_shapes(t, out)
    return _SHAPES.put(t, frozenset(out))


_SHAPES: Memo[Any, frozenset[Shape]] = Memo(200_000)


def _walk_shapes(t: Any, out: set[Shape]) -> None:
    if isinstance(t, RecordType):
        for f in t.fields:
            if f.label != "head":
                out.add(shape(f.type))
            if isinstance(f.type, RecordType):
                _walk_shapes(f.type, out)
        return
    if attrs.has(type(t)):
        for a in attrs.fields(type(t)):
            v = getattr(t, a.name)
            if attrs.has(type(v)):
                _walk_shapes(v, out)
            elif isinstance(v, tuple):
                for x in v:
                    if attrs.has(type(x)):
                        _walk_shapes(x, out)


def wild(s: Shape) -> Shape:
    """A shape with a metavariable value as the wildcard ``*`` (any value)."""
    match s:
        case ("m", b, v) if EL.is_meta_name(v):
            return ("m", b, "*")
        case ("a", b, f, n) if EL.is_meta_name(f):
            return ("a", b, "*", n)
        case ("p", p, n) if EL.is_meta_name(p):
            return ("p", "*", n)
        case _:
            return s


def provides(shapes: frozenset[Shape], s: Shape) -> bool:
    """Can a word whose formulas have ``shapes`` (wildcards included) put ``s``?"""
    if s in shapes:
        return True
    match s:
        case ("m", b, _):
            return ("m", b, "*") in shapes
        case ("a", b, _, n):
            return ("a", b, "*", n) in shapes
        case ("p", _, n):
            return ("p", "*", n) in shapes
        case _:
            return False


def action_shapes(action: Any) -> frozenset[Shape]:
    """Every shape a formula of a lexical action can put (``question`` for ``+Q``),
    metavariable values as wildcards: a generous reading, so the estimate stays a lower
    bound."""
    out: set[Shape] = set()

    def walk(x: Any) -> None:
        if isinstance(x, (RecordType, Lambda, MergeType, MeetType, JoinType)):
            out.update(wild(s) for s in formula_shapes(x))
        elif x == QUESTION_MARK:
            out.add(QUESTION_SHAPE)
        elif isinstance(x, (tuple, list)):
            for y in x:
                walk(y)
        elif attrs.has(type(x)):
            for a in attrs.fields(type(x)):
                walk(getattr(x, a.name))

    walk(action)
    return frozenset(out)
