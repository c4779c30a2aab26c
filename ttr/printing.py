"""DyLan's one-line notation for types and terms: ``[x==john : e|p==man(x) : t]``.

``str(T)`` of every type is this form and :func:`ttr.parse` reads it back (round trip).

>>> from ttr.types import *
>>> print(Lambda("R", None, MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),)))))))
R^(R ++ [p==red(R.head) : t])
>>> print(JoinType(RecordType.EMPTY, TOP))
([] || Top)
"""

from __future__ import annotations

from typing import assert_never

from ttr.types import (
    Apply,
    BasicType,
    Bottom,
    Const,
    Field,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Top,
    Type,
    Var,
)

__all__ = ["to_dylan"]


def _term(term: Term) -> str:
    match term:
        case Const(name):
            return name
        case Path(labels):
            return ".".join(labels)
        case Apply(functor, args):
            return f"{functor}({', '.join(_term(a) for a in args)})"
        case _:
            assert_never(term)


def _field(f: Field) -> str:
    match f.type:
        case PType(pred, args):
            return f"{f.label}=={pred}({', '.join(_term(a) for a in args)}) : t"
        case Singleton(base, value):
            return f"{f.label}=={_term(value)} : {_type(base)}"
        case _:
            return f"{f.label} : {_type(f.type)}"


def _type(t: Type) -> str:
    match t:
        case BasicType(name):
            return name
        case PType(pred, args):
            return f"{pred}({', '.join(_term(a) for a in args)})"
        case Singleton(base, value):
            return f"{_type(base)}_{{{_term(value)}}}"
        case RecordType():
            return "[" + "|".join(_field(f) for f in t.fields) + "]"
        case FunctionType(domain, codomain):
            return f"({_type(domain)} -> {_type(codomain)})"
        case Lambda(var, domain, body):
            head = var if domain is None else f"{var}:{_type(domain)}"
            return f"{head}^{_type(body)}"
        case Var(name):
            return name
        case MergeType(left, right):
            return f"({_type(left)} ++ {_type(right)})"
        case ListType(element):
            return f"list({_type(element)})"
        case MeetType(left, right):
            return f"({_type(left)} && {_type(right)})"
        case JoinType(left, right):
            return f"({_type(left)} || {_type(right)})"
        case Top():
            return "Top"
        case Bottom():
            return "Bot"
        case _:
            assert_never(t)


def to_dylan(value: Type | Term | Field) -> str:
    """DyLan notation of a type, a term or a field."""
    if isinstance(value, Field):
        return _field(value)
    if isinstance(value, (Const, Path, Apply)):
        return _term(value)
    return _type(value)
