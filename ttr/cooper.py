"""Cooper's notation on one line: ``[x = john : e, c1 : man(x)]``.

The TTR literature (Cooper 2012, 2023) writes a ptype field as ``c1 : man(x)`` where DyLan
writes ``c1==man(x) : t``, a manifest field as ``x = john : e``, fields separated by
commas, lambdas as ``λr:T . body`` and the type operators as symbols (``∧`` meet, ``∨``
join, ``∧.`` asymmetric merge, ``→`` function, ``⊤``, ``⊥``). :func:`ttr.parse` reads
this form too.

>>> from ttr.parse import parse
>>> t = parse("R^(R ++ [x==john : e|head==x : e|c1==man(x) : t])")
>>> print(to_cooper(t))
λR . (R ∧. [x = john : e, head = x : e, c1 : man(x)])
>>> parse(to_cooper(t)) == t
True
>>> from ttr.records import Record
>>> print(to_cooper(Record.of(x="john", c1="e1")))
[x = john, c1 = e1]
"""

from __future__ import annotations

from typing import assert_never

from ttr.printing import Names, functor_text, leaf_text, operand_needs_parens, term_text
from ttr.records import Record, Value
from ttr.types import (
    Application,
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

__all__ = ["to_cooper"]

_T = BasicType("t")
_OPS = {FunctionType: "→", JoinType: "∨", MeetType: "∧", MergeType: "∧.", Application: "@"}


class _Cooper:
    def __init__(self, names: Names) -> None:
        self.names = names

    def field(self, f: Field) -> str:
        match f.type:
            case PType(pred, args):
                args_text = ", ".join(term_text(a, self.names) for a in args)
                return f"{f.label} : {functor_text(pred, False)}({args_text})"
            case Singleton(base, value) if not (isinstance(value, Apply) and base == _T):
                return f"{f.label} = {term_text(value, self.names)} : {self.type(base)}"
            case _:
                return f"{f.label} : {self.type(f.type)}"

    def operand(self, t: Type) -> str:
        text = self.type(t)
        return f"({text})" if operand_needs_parens(t) else text

    def type(self, t: Type) -> str:
        match t:
            case RecordType():
                return "[" + ", ".join(self.field(f) for f in t.fields) + "]"
            case Singleton(base, value):
                return f"{self.operand(base)}_{{{term_text(value, self.names)}}}"
            case Lambda(var, domain, body):
                head = var if domain is None else f"{var}:{self.operand(domain)}"
                return f"λ{head} . {self.type(body)}"
            case FunctionType(a, b) | JoinType(a, b) | MeetType(a, b) | MergeType(a, b):
                return f"({self.operand(a)} {_OPS[type(t)]} {self.operand(b)})"
            case Application(a, b):
                return f"({self.operand(a)} @ {self.operand(b)})"
            case ListType(element):
                return f"list({self.type(element)})"
            case Top():
                return "⊤"
            case Bottom():
                return "⊥"
            case BasicType() | PType() | Var():
                return leaf_text(t, self.names)
            case _:
                assert_never(t)


def _value(v: Value) -> str:
    if isinstance(v, Record):
        return "[" + ", ".join(f"{label} = {_value(x)}" for label, x in v.fields) + "]"
    if isinstance(v, tuple):
        return "(" + ", ".join(_value(x) for x in v) + ")"
    return str(v)


def to_cooper(value: Type | Term | Field | Record) -> str:
    """Cooper's notation of a type, a term, a field or a record.

    Law (``test_cooper_round_trip``): ``parse(to_cooper(T)) == T`` for every type ``T``.

    >>> from ttr.parse import parse
    >>> print(to_cooper(parse("([x==o1 : e] && [p==red(x) : t]) -> Top")))
    (([x = o1 : e] ∧ [p : red(x)]) → ⊤)
    """
    if isinstance(value, Record):
        return _value(value)
    names = Names(value)
    if isinstance(value, Field):
        return _Cooper(names).field(value)
    if isinstance(value, (Const, Path, Apply)):
        return term_text(value, names)
    return _Cooper(names).type(value)
