"""Well-formedness: is every path bound, every manifest chain finite, every application typed?

A path is read in the innermost enclosing record type that has its first label, or as the
variable of an enclosing lambda. A path bound by neither is *free*: it refers to a context
outside the type (DyLan's lexical entries are open in this way, which is why
:func:`ttr.parse.parse` accepts them), and in a type meant to stand alone it is a mistake.

>>> from ttr.parse import parse
>>> sorted(str(p) for p in free_paths(parse("[x : e|p==red(y) : t|r : [q==near(x, z) : t]]")))
['y', 'z']
>>> [str(p) for p in check(parse("[x : e|p==red(y) : t]"))]
['p: the path y is bound by no record type or lambda around it']
>>> check(parse("R^(R ++ [p==red(R.head) : t])"))
()
"""

from __future__ import annotations

from collections.abc import Iterator

import attrs

from ttr.subtype import is_subtype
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

__all__ = ["Problem", "check", "free_paths", "is_well_formed"]

_FREE_HINT = (
    "define the label in an enclosing record type (read without strict, an unbound label "
    "refers to a context)"
)


@attrs.frozen
class Problem:
    """One way a type is ill-formed: ``where`` the labels of the field concerned (from
    the outside in; empty for the type itself), ``message`` what is wrong, ``name`` the
    name to point at in the text, ``hint`` what to do about it."""

    where: tuple[str, ...]
    message: str
    name: str | None = None
    hint: str | None = None

    def __str__(self) -> str:
        return f"{'.'.join(self.where)}: {self.message}" if self.where else self.message


@attrs.frozen
class _Rec:
    rt: RecordType


@attrs.frozen
class _Lam:
    var: str
    domain: Type | None


_Scope = _Rec | _Lam


class _Checker:
    def __init__(self) -> None:
        self.problems: list[Problem] = []
        self.free: list[Path] = []

    def report(
        self, where: tuple[str, ...], message: str, name: str | None, hint: str | None = None
    ) -> None:
        self.problems.append(Problem(where, message, name, hint))

    def path(self, p: Path, scopes: tuple[_Scope, ...], where: tuple[str, ...]) -> None:
        head = p.labels[0]
        for s in reversed(scopes):
            if isinstance(s, _Rec) and head in s.rt.index:
                self._tail(p, s.rt.index[head], where)
                return
            if isinstance(s, _Lam) and s.var == head:
                if isinstance(s.domain, RecordType):
                    self._tail(p, s.domain, where)
                return
        self.free.append(p)
        self.report(
            where, f"the path {p} is bound by no record type or lambda around it", head, _FREE_HINT
        )

    def _tail(self, p: Path, t: Type, where: tuple[str, ...]) -> None:
        """Follow ``p``'s components after its head through ``t`` (the head's field type,
        or a lambda's record-type domain) and the record types nested in it."""
        for comp in p.labels[1:]:
            if isinstance(t, Singleton) and isinstance(t.value, Path):
                return  # a manifest path: the chain is followed where it leads
            base = t.base if isinstance(t, Singleton) else t
            if not isinstance(base, RecordType):
                self.report(where, f"the path {p} reads {comp!r} out of a non-record field", comp)
                return
            if comp not in base.index:
                self.report(where, f"the path {p}: no label {comp!r} there", comp)
                return
            t = base.index[comp]

    def term(self, x: Term, scopes: tuple[_Scope, ...], where: tuple[str, ...]) -> None:
        match x:
            case Const():
                pass
            case Path():
                self.path(x, scopes, where)
            case Apply(_, args):
                for a in args:
                    self.term(a, scopes, where)

    def record(self, t: RecordType, scopes: tuple[_Scope, ...], where: tuple[str, ...]) -> None:
        inner = scopes + (_Rec(t),)
        for f in t.fields:
            self.type(f.type, inner, where + (f.label,))
        for cycle in _manifest_cycles(t):
            names = ", ".join(cycle)
            self.report(where + (cycle[0],), f"circular manifest fields {names}", cycle[0])

    def type(self, t: Type, scopes: tuple[_Scope, ...], where: tuple[str, ...]) -> None:
        for child in self._visit(t, scopes, where):
            self.type(child, scopes, where)

    def _visit(self, t: Type, scopes: tuple[_Scope, ...], where: tuple[str, ...]) -> Iterator[Type]:
        """Check what is particular to ``t``; yield its parts read in the same scopes."""
        match t:
            case BasicType() | Top() | Bottom():
                pass
            case PType(_, args):
                for a in args:
                    self.term(a, scopes, where)
            case Singleton(base, value):
                self.term(value, scopes, where)
                yield base
            case RecordType():
                self.record(t, scopes, where)
            case Lambda(var, domain, body):
                if domain is not None:
                    yield domain
                self.type(body, scopes + (_Lam(var, domain),), where)
            case Var(name):
                if not any(isinstance(s, _Lam) and s.var == name for s in scopes):
                    self.report(where, f"the type variable {name} is bound by no lambda", name)
            case Application(functor, argument):
                self._application(functor, argument, where)
                yield functor
                yield argument
            case FunctionType(a, b) | MergeType(a, b) | MeetType(a, b) | JoinType(a, b):
                yield a
                yield b
            case ListType(element):
                yield element

    def _application(self, functor: Type, argument: Type, where: tuple[str, ...]) -> None:
        if not isinstance(functor, Lambda) or not isinstance(functor.domain, RecordType):
            return
        if isinstance(argument, RecordType) and not is_subtype(argument, functor.domain):
            self.report(
                where,
                f"the argument {argument} is not of the lambda's domain {functor.domain}",
                functor.var,
            )


def _manifest_cycles(t: RecordType) -> list[list[str]]:
    """Cycles of manifest fields whose values are sibling labels (``x==y``, ``y==x``)."""
    step: dict[str, str] = {}
    for f in t.fields:
        v = f.type.value if isinstance(f.type, Singleton) else None
        if isinstance(v, Path) and len(v.labels) == 1 and v.labels[0] in t.index:
            step[f.label] = v.labels[0]
    cycles: list[list[str]] = []
    done: set[str] = set()
    for start in step:
        seen: list[str] = []
        x: str | None = start
        while x is not None and x not in done and x not in seen:
            seen.append(x)
            x = step.get(x)
        if x is not None and x in seen:
            cycles.append(seen[seen.index(x) :])
        done.update(seen)
    return cycles


def check(t: Type | Field) -> tuple[Problem, ...]:
    """Every way ``t`` is ill-formed, in the order met (empty when it is well-formed):

    - a path bound by no enclosing record type or lambda (see :func:`free_paths`);
    - a path whose later components are not labels of the record types it goes through
      (``r.z`` with ``r : [y : e]``);
    - manifest fields equal to one another in a circle (``x==y : e``, ``y==x : e``);
    - a type variable bound by no lambda;
    - a lambda with a record-type domain applied to a record type that is not a subtype
      of it (an ill-typed application).

    Law (``test_parse_strict_accepts_exactly_the_well_formed``): ``parse(text, strict=True)``
    succeeds exactly when ``parse(text)`` does and ``check`` of the result is empty.

    >>> from ttr.parse import parse
    >>> [str(p) for p in check(parse("[r : [y : e]|q==red(r.z) : t|x==y1 : e|y1==x : e]"))]
    ["q: the path r.z: no label 'z' there", 'x: circular manifest fields x, y1']
    >>> [str(p) for p in check(parse("(R:[x : e]^R) @ [y : e]"))]
    ["the argument [y : e] is not of the lambda's domain [x : e]"]
    """
    c = _Checker()
    if isinstance(t, Field):
        c.type(t.type, (), (t.label,))
    else:
        c.type(t, (), ())
    return tuple(c.problems)


def is_well_formed(t: Type | Field) -> bool:
    """No problem found by :func:`check`.

    >>> from ttr.parse import parse
    >>> is_well_formed(parse("[x : e|p==red(x) : t]")), is_well_formed(parse("[c : man(x)]"))
    (True, False)
    """
    return not check(t)


def free_paths(t: Type | Field) -> frozenset[Path]:
    """The paths in ``t`` bound by no enclosing record type or lambda: the references ``t``
    makes to a context outside it.

    >>> from ttr.parse import parse
    >>> sorted(str(p) for p in free_paths(parse("[x : e|p==near(x, y.z) : t]")))
    ['y.z']
    """
    c = _Checker()
    if isinstance(t, Field):
        c.type(t.type, (), (t.label,))
    else:
        c.type(t, (), ())
    return frozenset(c.free)
