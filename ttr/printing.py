"""DyLan's one-line notation for types and terms: ``[x==john : e|p==man(x) : t]``.

``str(T)`` of every type is this form and :func:`ttr.parse` reads it back (round trip).

>>> from ttr.types import *
>>> print(Lambda("R", None, MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),)))))))
R^(R ++ [p==red(R.head) : t])
>>> print(JoinType(RecordType.EMPTY, TOP))
([] || Top)

DyLan tells a path (``x``) from a constant (``john``) by the name alone (see
:mod:`ttr.parse`, "Names"); for the few values where that reading would be wrong this
printer writes ``"name"`` (always a constant) or ``@name`` (always a path or variable):

>>> print(RecordType.of(("x", Singleton(E, Const("x")))), RecordType.of(("y", Singleton(E, Path.of("john")))))
[x=="x" : e] [y==@john : e]
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import assert_never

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

__all__ = [
    "Names",
    "functor_text",
    "leaf_text",
    "operand_needs_parens",
    "term_text",
    "to_dylan",
]

# Kept in step with ttr/notation.lark (NAME) and ttr/parse.py (DyLan's variable names).
_NAME = re.compile(r"(?:[A-Za-z0-9']|_(?!\{))+")
_DYLAN_VARIABLE = re.compile(r"(?:[a-hj-np-z][0-9]*|R[0-9]*|reftime|head|pred[0-9]*)")
_T = BasicType("t")


class Names:
    """Field labels and lambda variables anywhere in the value being printed: which bare
    names read back as paths (so which constants need quotes)."""

    __slots__ = ("binders", "labels")

    def __init__(self, value: Type | Term | Field) -> None:
        self.labels: set[str] = set()
        self.binders: set[str] = set()
        for node in _walk(value):
            if isinstance(node, Field):
                self.labels.add(node.label)
            elif isinstance(node, Lambda):
                self.binders.add(node.var)

    def reads_as_path(self, name: str) -> bool:
        return (
            name in self.labels
            or name in self.binders
            or _DYLAN_VARIABLE.fullmatch(name) is not None
        )


def _walk(value: object) -> Iterator[object]:
    stack = [value]
    while stack:
        node = stack.pop()
        yield node
        match node:
            case Field(_, type_):
                stack.append(type_)
            case RecordType():
                stack.extend(node.fields)
            case Lambda(_, domain, body):
                stack.append(body)
                if domain is not None:
                    stack.append(domain)
            case Singleton(base, _):
                stack.append(base)
            case (
                FunctionType(a, b)
                | MergeType(a, b)
                | MeetType(a, b)
                | JoinType(a, b)
                | Application(a, b)
            ):
                stack.extend((a, b))
            case ListType(element):
                stack.append(element)
            case _:
                pass


def _quote(name: str) -> str:
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _plain(name: str) -> bool:
    return _NAME.fullmatch(name) is not None


def functor_text(name: str, tuple_ok: bool = True) -> str:
    """An application's functor; the empty one makes DyLan's tuples ``(iota, r.head, r)``
    (except where a type is expected: there ``(x)`` would be a parenthesised type)."""
    if (_plain(name) and name != "list") or (name == "" and tuple_ok):
        return name
    return _quote(name)


def term_text(term: Term, names: Names) -> str:
    match term:
        case Const(name):
            if _plain(name) and not names.reads_as_path(name):
                return name
            return _quote(name)
        case Path(labels):
            if len(labels) == 1 and not names.reads_as_path(labels[0]):
                return "@" + labels[0]
            return ".".join(labels)
        case Apply(functor, args):
            return f"{functor_text(functor)}({', '.join(term_text(a, names) for a in args)})"
        case _:
            assert_never(term)


def _field(f: Field, names: Names) -> str:
    match f.type:
        case PType() if "t" in names.binders:  # (a lambda variable t would capture ": t")
            return f"{f.label} : {_type(f.type, names)}"
        case PType(pred, args):
            return f"{f.label}=={functor_text(pred)}({', '.join(term_text(a, names) for a in args)}) : t"
        case Singleton(base, value) if not (isinstance(value, Apply) and base == _T):
            # (a singleton of t holding an application would read back as a ptype field)
            return f"{f.label}=={term_text(value, names)} : {_type(base, names)}"
        case _:
            return f"{f.label} : {_type(f.type, names)}"


def operand_needs_parens(t: Type) -> bool:
    """A lambda's body extends as far as it can, so a lambda operand needs parentheses."""
    return isinstance(t, Lambda)


def _operand(t: Type, names: Names) -> str:
    text = _type(t, names)
    return f"({text})" if operand_needs_parens(t) else text


def _type(t: Type, names: Names) -> str:
    match t:
        case BasicType(name):
            if _plain(name) and name not in names.binders and name not in ("Top", "Bot"):
                return name
            return _quote(name)
        case PType(pred, args):
            return f"{functor_text(pred, False)}({', '.join(term_text(a, names) for a in args)})"
        case Singleton(base, value):
            return f"{_operand(base, names)}_{{{term_text(value, names)}}}"
        case RecordType():
            return "[" + "|".join(_field(f, names) for f in t.fields) + "]"
        case FunctionType(domain, codomain):
            return f"({_operand(domain, names)} -> {_operand(codomain, names)})"
        case Lambda(var, domain, body):
            head = var if domain is None else f"{var}:{_operand(domain, names)}"
            return f"{head}^{_type(body, names)}"
        case Var(name):
            bare = name in names.binders and name not in ("Top", "Bot")
            return name if bare else "@" + name
        case MergeType(left, right):
            return f"({_operand(left, names)} ++ {_operand(right, names)})"
        case Application(functor, argument):
            return f"({_operand(functor, names)} @ {_operand(argument, names)})"
        case ListType(element):
            return f"list({_type(element, names)})"
        case MeetType(left, right):
            return f"({_operand(left, names)} && {_operand(right, names)})"
        case JoinType(left, right):
            return f"({_operand(left, names)} || {_operand(right, names)})"
        case Top():
            return "Top"
        case Bottom():
            return "Bot"
        case _:
            assert_never(t)


def leaf_text(t: BasicType | PType | Var, names: Names) -> str:
    """A basic type, ptype or variable as DyLan writes it (the other printers share it)."""
    return _type(t, names)


def to_dylan(value: Type | Term | Field) -> str:
    """DyLan notation of a type, a term or a field.

    Law (``test_dylan_round_trip``): ``parse(to_dylan(T)) == T`` for every type ``T``.

    >>> from ttr.types import Apply, Const, Path
    >>> to_dylan(Apply("subj", (Path.of("e5"), Const("john"))))
    'subj(e5, john)'
    """
    names = Names(value)
    if isinstance(value, Field):
        return _field(value, names)
    if isinstance(value, (Const, Path, Apply)):
        return term_text(value, names)
    return _type(value, names)
