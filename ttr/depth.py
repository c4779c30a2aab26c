"""How deep a type, term or field nests (what :func:`ttr.parse.parse` bounds).

>>> from ttr.parse import parse
>>> depth(parse("[x : e|p==red(x) : t]")), depth(parse("[r : [y : e]]")), depth(parse("(A ++ B) ++ C"))
(3, 3, 3)
"""

from __future__ import annotations

from ttr.types import (
    Application,
    Apply,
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
    Term,
    Type,
)

__all__ = ["depth"]


def depth(value: Type | Term | Field) -> int:
    """How deep ``value`` nests: 1 for a leaf, one more for each type or term inside a type
    or term (a record type's fields count at the record type's depth plus one).

    >>> from ttr.types import E, RecordType
    >>> depth(E), depth(RecordType.of(("r", RecordType.of(("y", E)))))
    (1, 3)
    """
    best = 0
    stack: list[tuple[object, int]] = [(value, 1)]
    while stack:
        node, d = stack.pop()
        best = max(best, d)
        for child in _children(node):
            stack.append((child, d + 1))
    return best


def _children(node: object) -> tuple[object, ...]:
    match node:
        case Field(_, t):
            return _children(t)
        case RecordType():
            return tuple(f.type for f in node.fields)
        case PType(_, args) | Apply(_, args):
            return args
        case Singleton(base, value):
            return (base, value)
        case Lambda(_, domain, body):
            return (body,) if domain is None else (domain, body)
        case (
            FunctionType(a, b)
            | MergeType(a, b)
            | Application(a, b)
            | MeetType(a, b)
            | JoinType(a, b)
        ):
            return (a, b)
        case ListType(element):
            return (element,)
        case _:
            return ()
