"""One structural rewrite of types and terms, shared by the operations that replace paths
or variables under binders (:mod:`ttr.flatten`, :mod:`ttr.restrict`, :mod:`ttr.substitute`).

:class:`Rewrite` rebuilds every type and term from its rewritten parts, carrying a context
(what is in scope) down the tree. An operation subclasses it and says only what is its
own: what a path becomes (:meth:`Rewrite.rewrite_path`), what a type variable becomes
(:meth:`Rewrite.rewrite_var`), the context inside a record type and inside a lambda
(:meth:`Rewrite.inside_record`, :meth:`Rewrite.inside_lambda`), or a lambda as a whole
(:meth:`Rewrite.rewrite_lambda`).

>>> from ttr.types import *
>>> class Rename(Rewrite[frozenset[str]]):
...     def rewrite_path(self, term, bound):
...         return term if term.labels[0] in bound else Path(("y",) + term.labels[1:])
...     def inside_record(self, t, bound):
...         return bound | frozenset(t.labels)
...     def inside_lambda(self, var, bound):
...         return bound | {var}
>>> print(Rename().type(RecordType.of(("z", PType("red", (Path.of("x"), Path.of("z"))))), frozenset()))
[z==red(y, z) : t]
"""

from __future__ import annotations

from typing import Generic, TypeVar, assert_never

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

__all__ = ["Rewrite"]

Ctx = TypeVar("Ctx")


class Rewrite(Generic[Ctx]):
    """A structural map over types and terms in a context ``Ctx`` (the identity, by
    default, but for the context inside record types and lambdas, which a subclass gives)."""

    def rewrite_path(self, term: Path, ctx: Ctx) -> Term:
        """What the path ``term`` becomes (itself, by default)."""
        return term

    def rewrite_var(self, t: Var, ctx: Ctx) -> Type:
        """What the type variable ``t`` becomes (itself, by default)."""
        return t

    def inside_record(self, t: RecordType, ctx: Ctx) -> Ctx:
        """The context for the fields of the record type ``t``."""
        raise NotImplementedError

    def inside_lambda(self, var: str, ctx: Ctx) -> Ctx:
        """The context for the body of a lambda binding ``var``."""
        raise NotImplementedError

    def rewrite_lambda(self, t: Lambda, ctx: Ctx) -> Type:
        """The lambda ``t`` rewritten: its domain in ``ctx``, its body inside it."""
        domain = None if t.domain is None else self.type(t.domain, ctx)
        return Lambda(t.var, domain, self.type(t.body, self.inside_lambda(t.var, ctx)))

    def term(self, term: Term, ctx: Ctx) -> Term:
        match term:
            case Const():
                return term
            case Path():
                return self.rewrite_path(term, ctx)
            case Apply(functor, args):
                return Apply(functor, tuple(self.term(a, ctx) for a in args))
            case _:
                assert_never(term)

    def type(self, t: Type, ctx: Ctx) -> Type:
        match t:
            case BasicType() | Top() | Bottom():
                return t
            case Var():
                return self.rewrite_var(t, ctx)
            case PType(pred, args):
                return PType(pred, tuple(self.term(a, ctx) for a in args))
            case Singleton(base, value):
                return Singleton(self.type(base, ctx), self.term(value, ctx))
            case RecordType():
                inner = self.inside_record(t, ctx)
                return RecordType(tuple(Field(f.label, self.type(f.type, inner)) for f in t.fields))
            case FunctionType(domain, codomain):
                return FunctionType(self.type(domain, ctx), self.type(codomain, ctx))
            case Lambda():
                return self.rewrite_lambda(t, ctx)
            case MergeType(left, right):
                return MergeType(self.type(left, ctx), self.type(right, ctx))
            case Application(functor, argument):
                return Application(self.type(functor, ctx), self.type(argument, ctx))
            case ListType(element):
                return ListType(self.type(element, ctx))
            case MeetType(left, right):
                return MeetType(self.type(left, ctx), self.type(right, ctx))
            case JoinType(left, right):
                return JoinType(self.type(left, ctx), self.type(right, ctx))
            case _:
                assert_never(t)
