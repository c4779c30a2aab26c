"""The subtype check itself: one :class:`SubtypeChecker` per problem ``left <= right``.

:func:`ttr.subtype.is_subtype` is the entry point and states the relation; this module is
the machinery it shares with the relabelling search (:mod:`ttr.relabelling`) and
anti-unification: a checker holds both sides' record types by position
(:class:`~ttr.canonical.Canonicaliser`), the pairing of right record positions with left
ones, an optional renaming ``sigma`` of the right side's top-level labels, and the pairing
of lambda variables.

>>> from ttr.parse import parse
>>> SubtypeChecker().check(parse("[x==john : e|p==man(x) : t]"), parse("[x : e|p : t]"))
True
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import assert_never

from ttr.canonical import (
    Canonicaliser,
    CTerm,
    Key,
    distinct_ground,
    path_heads,
    singleton_leaves,
)
from ttr.substitute import evaluate_merges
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

__all__ = ["SubtypeChecker", "conjunction", "conjuncts"]


def _maybe_empty(t: Type) -> bool:
    """Is a field of type ``t`` worth an inhabitation check (cheap, on the hot path)?"""
    k = type(t)
    if k is Singleton:
        k = type(t.base)  # type: ignore[union-attr]
        return k is MeetType or k is Singleton or k is Bottom
    return k is Bottom or k is MeetType


def conjuncts(t: Type) -> list[Type]:
    """The leaves of a tree of :class:`~ttr.types.MeetType` nodes, left to right."""
    out: list[Type] = []
    stack = [t]
    while stack:
        u = stack.pop()
        if isinstance(u, MeetType):
            stack += (u.right, u.left)
        else:
            out.append(u)
    return out


def conjunction(a: Type, b: Type) -> Type | None:
    """``a && b`` as one type, without simplification, where that is expressible: two
    record types label-wise (a shared label gets the meet node of its two types), two list
    types element-wise. ``None`` for other pairs, and for two record types one of which
    reads, from its context, a label the other defines (the union would capture it).

    >>> from ttr.parse import parse
    >>> print(conjunction(parse("[x : e]"), parse("[x : e|y : e]")))
    [x : e|y : e]
    >>> print(conjunction(parse("[p : [z : e]]"), parse("[p : [x==z : e]]")))
    [p : ([z : e] && [x==z : e])]
    >>> conjunction(parse("[z : e]"), parse("[x==z : e]")) is None
    True
    """
    if isinstance(a, ListType) and isinstance(b, ListType):
        return ListType(MeetType(a.element, b.element))
    if not (isinstance(a, RecordType) and isinstance(b, RecordType)):
        return None
    la, lb = frozenset(a.labels), frozenset(b.labels)
    if (path_heads(a) & (lb - la)) or (path_heads(b) & (la - lb)):
        return None
    fields = []
    for f in a.fields:
        g = b.index.get(f.label)
        fields.append(f if g is None or g == f.type else Field(f.label, MeetType(f.type, g)))
    fields.extend(f for f in b.fields if f.label not in la)
    return RecordType(tuple(fields))


class SubtypeChecker:
    """State of one subtype problem: the two sides, the pairing of right record positions
    with left ones, the top-level renaming ``sigma`` of the right side and the pairing of
    lambda variables. :meth:`check` answers a whole problem; :meth:`field` one field of
    two record types already registered at the root."""

    __slots__ = ("left", "r2l", "right", "sigma", "vars")

    def __init__(self) -> None:
        self.left = Canonicaliser()
        self.right = Canonicaliser()
        self.r2l: dict[Key, Key] = {}
        self.sigma: Mapping[str, str] | None = None
        self.vars: dict[str, str] = {}

    @classmethod
    def rooted(cls, left: RecordType, right: RecordType) -> SubtypeChecker:
        """A checker with ``left`` and ``right`` registered at the root (for :meth:`field`)."""
        ch = cls()
        ch.left.records[()] = left
        ch.right.records[()] = right
        ch.r2l[()] = ()
        return ch

    def check(self, left: Type, right: Type) -> bool:
        """``left <= right``, the whole problem."""
        return self.sub(left, (), right, ())

    # ------------------------------------------------------------------------ terms

    def left_term(self, pos: Key, term: Term) -> CTerm:
        return self.left.canon_term(pos, term)

    def right_term(self, pos: Key, term: Term) -> CTerm:
        """Translate a right term to the left side and canonicalise it there."""
        match term:
            case Const(name):
                return ("c", name)
            case Path(labels):
                scope = self.right.scope_of(pos, labels[0])
                if scope is None:
                    return ("f", (self.vars.get(labels[0], labels[0]),) + labels[1:])
                lscope = self.r2l.get(scope)
                if lscope is None:
                    return ("f", labels)
                if not scope and self.sigma is not None:
                    labels = (self.sigma.get(labels[0], labels[0]),) + labels[1:]
                if labels[0] not in self.left.records[lscope].index:
                    return ("p", lscope + labels)
                return self.left.walk(lscope, labels)
            case Apply(functor, args):
                return ("a", functor, tuple(self.right_term(pos, a) for a in args))
            case _:
                assert_never(term)

    def same_args(self, p1: Key, t1: PType, p2: Key, t2: PType) -> bool:
        if t1.pred != t2.pred or len(t1.args) != len(t2.args):
            return False
        for a1, a2 in zip(t1.args, t2.args):
            if self.left_term(p1, a1) != self.right_term(p2, a2):
                return False
        return True

    # ------------------------------------------------------------------------ types

    def sub(self, t1: Type, p1: Key, t2: Type, p2: Key) -> bool:
        """``t1 <= t2`` where ``t1`` sits at left position ``p1`` and ``t2`` at ``p2``."""
        # fast paths for the atomic fields that make up most record types
        k1, k2 = type(t1), type(t2)
        if k2 is BasicType:
            if k1 is BasicType:
                return t1.name == t2.name  # type: ignore[union-attr]
            if k1 is Singleton:
                return self.sub(t1.base, p1, t2, p2)  # type: ignore[union-attr]
            if k1 is PType:
                return t2.name == "t"  # type: ignore[union-attr]
        elif k2 is PType and k1 is PType:
            return self.same_args(p1, t1, p2, t2)  # type: ignore[arg-type]
        verdict = self._connectives(t1, p1, t2, p2)
        if verdict is not None:
            return verdict
        return self._structural(t1, p1, t2, p2)

    def _connectives(self, t1: Type, p1: Key, t2: Type, p2: Key) -> bool | None:
        """Top, Bottom, joins, meets and unevaluated nodes, or ``None`` to go on. Order
        matters for completeness: the universally quantified sides (a join on the left, a
        meet on the right) are split before the existential ones."""
        if isinstance(t2, Top) or isinstance(t1, Bottom):
            return True
        if isinstance(t1, JoinType):
            return self.sub(t1.left, p1 + ("#l",), t2, p2) and self.sub(
                t1.right, p1 + ("#r",), t2, p2
            )
        if isinstance(t2, MeetType):
            return self.sub(t1, p1, t2.left, p2 + ("#l",)) and self.sub(
                t1, p1, t2.right, p2 + ("#r",)
            )
        if isinstance(t2, JoinType) and (
            self.sub(t1, p1, t2.left, p2 + ("#l",)) or self.sub(t1, p1, t2.right, p2 + ("#r",))
        ):
            return True
        if isinstance(t1, MeetType):
            return self._meet_below(t1, p1, t2, p2)
        if isinstance(t2, JoinType):
            return False
        if isinstance(t1, (MergeType, Application)) or isinstance(t2, (MergeType, Application)):
            e1, e2 = evaluate_merges(t1), evaluate_merges(t2)
            if isinstance(e1, (MergeType, Application)) or isinstance(e2, (MergeType, Application)):
                return e1 == e2
            return self.sub(e1, p1 + ("#e",), e2, p2 + ("#e",))
        return None

    def _meet_below(self, t1: MeetType, p1: Key, t2: Type, p2: Key) -> bool:
        """A meet on the left: below ``t2`` when one conjunct is, or their conjunction as
        one type (:func:`conjunction`) is; a singleton of ``v`` when one conjunct is."""
        if isinstance(t2, Singleton):
            want = self.right_term(p2, t2.value)
            return any(
                self.left_term(p1, leaf.value) == want
                for leaf in conjuncts(t1)
                if isinstance(leaf, Singleton)
            ) and self.sub(t1, p1, t2.base, p2)
        if self.sub(t1.left, p1 + ("#l",), t2, p2) or self.sub(t1.right, p1 + ("#r",), t2, p2):
            return True
        if self._uninhabited(t1, p1):
            return True
        m = conjunction(t1.left, t1.right)
        return m is not None and self.sub(m, p1 + ("#m",), t2, p2)

    def _structural(self, t1: Type, p1: Key, t2: Type, p2: Key) -> bool:
        """The per-constructor rules, dispatched on the right type."""
        if isinstance(t1, Singleton) and not isinstance(t2, (Singleton, Lambda, Var, Bottom)):
            return self.sub(t1.base, p1, t2, p2)
        match t2:
            case BasicType(name):
                if isinstance(t1, PType):
                    return name == "t"
                return isinstance(t1, BasicType) and t1.name == name
            case PType():
                return isinstance(t1, PType) and self.same_args(p1, t1, p2, t2)
            case Singleton(base, value):
                if not isinstance(t1, Singleton):
                    return False
                return self.left_term(p1, t1.value) == self.right_term(p2, value) and self.sub(
                    t1.base, p1, base, p2
                )
            case RecordType():
                return isinstance(t1, RecordType) and self.records(t1, p1, t2, p2)
            case FunctionType(dom2, cod2):
                if not isinstance(t1, FunctionType):
                    return False
                # contravariant domain: checked as a closed problem the other way round
                return SubtypeChecker().check(dom2, t1.domain) and self.sub(
                    t1.codomain, p1 + ("#c",), cod2, p2 + ("#c",)
                )
            case Lambda():
                return isinstance(t1, Lambda) and self._lambdas(t1, p1, t2, p2)
            case Var(name):
                return isinstance(t1, Var) and t1.name == self.vars.get(name, name)
            case ListType(elem2):
                return isinstance(t1, ListType) and self.sub(
                    t1.element, p1 + ("#e",), elem2, p2 + ("#e",)
                )
            case Bottom():
                return self._uninhabited(t1, p1)
            case Top() | MeetType() | JoinType() | MergeType() | Application():
                raise AssertionError("handled by _connectives")
            case _:
                assert_never(t2)

    def _lambdas(self, t1: Lambda, p1: Key, t2: Lambda, p2: Key) -> bool:
        """Bodies compared up to the renaming of the variable; domains contravariantly."""
        dom2 = t2.domain
        if dom2 is not None and not (t1.domain is None or SubtypeChecker().check(dom2, t1.domain)):
            return False
        if dom2 is None and t1.domain is not None and not isinstance(t1.domain, Top):
            return False
        saved = self.vars.get(t2.var)
        self.vars[t2.var] = t1.var
        try:
            return self.sub(t1.body, p1 + ("#b",), t2.body, p2 + ("#b",))
        finally:
            if saved is None:
                del self.vars[t2.var]
            else:
                self.vars[t2.var] = saved

    def records(self, r1: RecordType, p1: Key, r2: RecordType, p2: Key) -> bool:
        """Fig. 2, label-indexed: every field of ``r2`` has a field in ``r1`` below it."""
        self.left.records[p1] = r1
        if self._uninhabited(r1, p1):
            return True
        if len(r2.fields) > len(r1.fields):
            return False
        self.right.records[p2] = r2
        self.r2l[p2] = p1
        index1 = r1.index
        sigma = self.sigma if not p2 else None
        for f2 in r2.fields:
            l1 = f2.label if sigma is None else sigma.get(f2.label, f2.label)
            t1 = index1.get(l1)
            if t1 is None or not self.field(p1, l1, t1, p2, f2.label, f2.type):
                return False
        return True

    def field(self, p1: Key, l1: str, t1: Type, p2: Key, l2: str, t2: Type) -> bool:
        """Field ``l1 : t1`` of the left record at ``p1`` below field ``l2 : t2`` at ``p2``.

        A manifest right field ``l2 == v : B`` is met when the left field's canonical value
        is ``v``'s (through manifest chains: ``[x : e | y==x : e] <= [x==y : e | y : e]``).
        """
        if t1 is t2 and not p2 and self.sigma is None and isinstance(t1, BasicType):
            return True
        if isinstance(t2, Singleton) and isinstance(t1, (MeetType, JoinType)):
            # the field is the object it holds: manifest if what it is equal to is v
            if self.left.walk(p1, (l1,)) == self.right_term(p2, t2.value) and self.sub(
                t1, p1 + (l1,), t2.base, p2 + (l2,)
            ):
                return True
        elif isinstance(t2, Singleton) and not isinstance(t1, Bottom):
            base1 = t1.base if isinstance(t1, Singleton) else t1
            return self.left.walk(p1, (l1,)) == self.right_term(p2, t2.value) and self.sub(
                base1, p1 + (l1,), t2.base, p2 + (l2,)
            )
        return self.sub(t1, p1 + (l1,), t2, p2 + (l2,))

    # ------------------------------------------------------------------ inhabitation

    def _uninhabited(self, t: Type, pos: Key) -> bool:
        """Is ``t`` (at left position ``pos``) recognisably uninhabited: Bottom, a record
        type with an uninhabited field, or a meet whose conjuncts are singletons of distinct
        ground values (read in the left context) or record types whose conjunction is?"""
        match t:
            case Bottom():
                return True
            case RecordType():
                fields = t.fields
                if not any(_maybe_empty(f.type) for f in fields):
                    return False
                self.left.records.setdefault(pos, t)
                return any(self._uninhabited(f.type, pos + (f.label,)) for f in fields)
            case MeetType() | Singleton():
                values = [self.left_term(pos, leaf.value) for leaf in singleton_leaves(t)]
                if any(distinct_ground(values[0], v) for v in values[1:]):
                    return True
                if not isinstance(t, MeetType):
                    return False
                if any(self._uninhabited(leaf, pos + ("#l",)) for leaf in conjuncts(t)):
                    return True
                m = conjunction(t.left, t.right)
                return isinstance(m, RecordType) and self._uninhabited(m, pos + ("#m",))
            case _:
                return False
