"""Relabelling: renaming the labels of record types, and equality up to renaming.

A label is a *binder*: a path ``r.l1.l2`` that reads it refers to the field of the nearest
enclosing record type that has the label ``r`` (or to the variable of an enclosing
:class:`~ttr.types.Lambda`), then to the field ``l1`` of that field's record type, and so
on. Relabelling renames binders and rewrites every path component that refers to them;
lambda-bound variables are not labels and are never renamed; a path whose head is bound
nowhere in the type (a *free* reference to an enclosing context) is left alone.

- :func:`relabel` - rename labels by a mapping (the outermost record types, or all), and
  :func:`relabel_nested`, the labels of one nested record type;
- :class:`FreshLabels` - an immutable pool of fresh labels per prefix (``x1``, ``e2``, ``p3``);
- :func:`relabel_apart` - rename a type's labels so they do not clash with another's
  (DyLan's ``freshput``, before a word's record type is merged into the context).

>>> from ttr.types import *
>>> rt = RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),))))
>>> print(relabel(rt, {"x": "x1"}))
[x1 : e|p==red(x1) : t]
>>> print(relabel_apart(rt, RecordType.of(("x", E))))
[x1 : e|p==red(x1) : t]
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import TypeAlias, assert_never

import attrs

from ttr.errors import TTRError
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
    "DEFAULT_FIXED",
    "FreshLabels",
    "apart_mapping",
    "names",
    "prefix_of",
    "relabel",
    "relabel_apart",
    "relabel_nested",
    "top_labels",
]

DEFAULT_FIXED: frozenset[str] = frozenset({"head"})
"""Labels that are not renamed apart by default (DyLan keeps ``head``)."""

# ------------------------------------------------------------------------------- scopes


@attrs.frozen
class _RecScope:
    """A record type being traversed: its fields (old labels) and how they are renamed."""

    types: Mapping[str, Type]
    rename: Mapping[str, str]
    new_labels: frozenset[str]
    pos: tuple[str, ...]


@attrs.frozen
class _LamScope:
    var: str
    domain: Type | None
    pos: tuple[str, ...]


_Scope: TypeAlias = _RecScope | _LamScope
_EMPTY: Mapping[str, str] = {}


class _Relabeller:
    """One relabelling pass: ``rename_for(pos)`` is the renaming of the record types at
    position ``pos`` (the labels of the record-type fields on the way there, old labels)."""

    def __init__(self, rename_for: Callable[[tuple[str, ...]], Mapping[str, str]]) -> None:
        self.rename_for = rename_for

    # -- terms
    def path(self, labels: tuple[str, ...], scopes: tuple[_Scope, ...]) -> tuple[str, ...]:
        head = labels[0]
        for i in range(len(scopes) - 1, -1, -1):
            s = scopes[i]
            if isinstance(s, _RecScope):
                if head in s.types:
                    new_head = s.rename.get(head, head)
                    self._check_capture(new_head, scopes, i + 1, labels)
                    return (new_head,) + self._tail(labels[1:], s.types[head], s.pos + (head,))
            elif s.var == head:
                self._check_capture(head, scopes, i + 1, labels)
                domain = s.domain
                if isinstance(domain, RecordType):
                    return (head,) + self._tail(labels[1:], domain, s.pos)
                return labels
        self._check_capture(head, scopes, 0, labels)
        return labels

    def _tail(self, tail: tuple[str, ...], t: Type, pos: tuple[str, ...]) -> tuple[str, ...]:
        out: list[str] = []
        for k, comp in enumerate(tail):
            if isinstance(t, RecordType) and comp in t:
                out.append(self.rename_for(pos).get(comp, comp))
                t = t.index[comp]
                pos = pos + (comp,)
            else:
                out.extend(tail[k:])
                break
        return tuple(out)

    @staticmethod
    def _check_capture(
        new_head: str, scopes: tuple[_Scope, ...], start: int, labels: tuple[str, ...]
    ) -> None:
        for s in scopes[start:]:
            if (isinstance(s, _RecScope) and new_head in s.new_labels) or (
                isinstance(s, _LamScope) and s.var == new_head
            ):
                raise TTRError(
                    f"relabelling captures the path {'.'.join(labels)!r}: "
                    f"{new_head!r} would refer to an inner binder"
                )

    def term(self, term: Term, scopes: tuple[_Scope, ...]) -> Term:
        if type(term) is Path:
            new = self.path(term.labels, scopes)
            return term if new == term.labels else Path(new)
        match term:
            case Const():
                return term
            case Path(labels):
                new = self.path(labels, scopes)
                return term if new == labels else Path(new)
            case Apply(functor, args):
                return Apply(functor, tuple(self.term(a, scopes) for a in args))
            case _:
                assert_never(term)

    # -- types
    def type(self, t: Type, scopes: tuple[_Scope, ...], pos: tuple[str, ...]) -> Type:
        # fast paths for the common classes, returning ``t`` itself when nothing changes
        cls = type(t)
        if cls is BasicType:
            return t
        if cls is PType:
            args = tuple(self.term(a, scopes) for a in t.args)  # type: ignore[union-attr]
            return t if args == t.args else PType(t.pred, args)  # type: ignore[union-attr]
        if cls is Singleton:
            base = self.type(t.base, scopes, pos)  # type: ignore[union-attr]
            value = self.term(t.value, scopes)  # type: ignore[union-attr]
            if base is t.base and value is t.value:  # type: ignore[union-attr]
                return t
            return Singleton(base, value)
        if cls is RecordType:
            return self.record(t, scopes, pos)  # type: ignore[arg-type]
        return self._other(t, scopes, pos)

    def record(self, t: RecordType, scopes: tuple[_Scope, ...], pos: tuple[str, ...]) -> Type:
        rename = self.rename_for(pos)
        new_labels = frozenset(rename.get(f.label, f.label) for f in t.fields)
        if len(new_labels) != len(t.fields):
            raise TTRError(f"relabelling merges two labels of {t}")
        inner = scopes + (_RecScope(t.index, rename, new_labels, pos),)
        return RecordType(
            tuple(
                Field(rename.get(f.label, f.label), self.type(f.type, inner, pos + (f.label,)))
                for f in t.fields
            )
        )

    def _other(self, t: Type, scopes: tuple[_Scope, ...], pos: tuple[str, ...]) -> Type:
        match t:
            case BasicType() | Var() | Top() | Bottom():
                return t
            case PType(pred, args):
                return PType(pred, tuple(self.term(a, scopes) for a in args))
            case Singleton(base, value):
                return Singleton(self.type(base, scopes, pos), self.term(value, scopes))
            case RecordType():
                return self.record(t, scopes, pos)
            case FunctionType(domain, codomain):
                return FunctionType(
                    self.type(domain, scopes, pos), self.type(codomain, scopes, pos)
                )
            case Lambda(var, domain, body):
                new_domain = None if domain is None else self.type(domain, scopes, pos)
                inner = scopes + (_LamScope(var, domain, pos),)
                return Lambda(var, new_domain, self.type(body, inner, pos))
            case MergeType(left, right):
                return MergeType(self.type(left, scopes, pos), self.type(right, scopes, pos))
            case Application(functor, argument):
                return Application(
                    self.type(functor, scopes, pos), self.type(argument, scopes, pos)
                )
            case ListType(element):
                return ListType(self.type(element, scopes, pos))
            case MeetType(left, right):
                return MeetType(self.type(left, scopes, pos), self.type(right, scopes, pos))
            case JoinType(left, right):
                return JoinType(self.type(left, scopes, pos), self.type(right, scopes, pos))
            case _:
                assert_never(t)


def relabel(t: Type, mapping: Mapping[str, str], *, deep: bool = False) -> Type:
    """Rename labels by ``mapping``, rewriting every path component that refers to them.

    The mapping applies to the outermost record types of ``t`` (those not inside a field of
    another record type, e.g. the record types of a lambda's body), or with ``deep=True`` to
    record types at every depth. Labels not in the mapping stay. Paths follow their binders:
    ``r.l1`` is rewritten component by component through nested record types (and through
    a lambda's record-type domain); lambda-bound variables and free references are untouched.

    Raises :class:`~ttr.errors.TTRError` when the renaming would give one record type two
    equal labels, or would *capture* a path (make it refer to a different binder).

    Laws (each a Hypothesis test of the same name):

    - ``relabel_inverse_is_identity``: for a one-to-one ``m`` without capture,
      ``relabel(relabel(t, m), inverse(m)) == t``;
    - ``relabel_is_alpha_equivalent``: ``alpha_equivalent(relabel(t, m), t, fixed=frozenset())``;
    - ``relabel_preserves_subtyping``: ``a <= b`` implies ``relabel(a, m) <= relabel(b, m)``.

    >>> from ttr.types import *
    >>> rt = RecordType.of(("x", E), ("r", RecordType.of(("y", E), ("p", PType("near", (Path.of("x"), Path.of("y")))))),
    ...                    ("q", PType("red", (Path.of("r.y"),))))
    >>> print(relabel(rt, {"x": "x1", "r": "r1"}))
    [x1 : e|r1 : [y : e|p==near(x1, y) : t]|q==red(r1.y) : t]
    >>> print(relabel(rt, {"y": "y2"}, deep=True))
    [x : e|r : [y2 : e|p==near(x, y2) : t]|q==red(r.y2) : t]
    >>> relabel(RecordType.of(("x", E), ("y", E)), {"x": "y"})
    Traceback (most recent call last):
    ...
    ttr.errors.TTRError: relabelling merges two labels of [x : e|y : e]
    """
    if not mapping:
        return t

    def rename_for(pos: tuple[str, ...]) -> Mapping[str, str]:
        return mapping if (deep or not pos) else _EMPTY

    return _Relabeller(rename_for).type(t, (), ())


def relabel_nested(t: Type, at: tuple[str, ...], mapping: Mapping[str, str]) -> Type:
    """Rename the labels of the record type reached from ``t``'s outermost record types by
    the label path ``at`` (through record-type fields), rewriting every path that reaches
    them (``r.y`` outside ``r``, ``y`` inside); other labels stay. ``at == ()`` is
    :func:`relabel`.

    >>> from ttr.parse import parse
    >>> print(relabel_nested(parse("[r : [y : e|p==red(y) : t]|q==red(r.y) : t]"), ("r",), {"y": "y1"}))
    [r : [y1 : e|p==red(y1) : t]|q==red(r.y1) : t]
    """
    if not mapping:
        return t

    def rename_for(pos: tuple[str, ...]) -> Mapping[str, str]:
        return mapping if pos == at else _EMPTY

    return _Relabeller(rename_for).type(t, (), ())


# --------------------------------------------------------------------------------- names


def names(t: Type | Term) -> frozenset[str]:
    """Every string ``t`` uses as a label, a path component or a variable (at any depth).

    >>> from ttr.types import *
    >>> sorted(names(Lambda("R", None, MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),))))))))
    ['R', 'head', 'p']
    """
    out: set[str] = set()
    _collect_names(t, out)
    return frozenset(out)


def _collect_names(t: Type | Term, out: set[str]) -> None:
    # fast paths for the classes record types are mostly made of (this is on the hot path
    # of relabel_apart); everything else goes through the exhaustive match below
    cls = type(t)
    if cls is Path:
        out.update(t.labels)  # type: ignore[union-attr]
        return
    if cls is BasicType or cls is Const:
        return
    if cls is PType:
        for a in t.args:  # type: ignore[union-attr]
            if type(a) is Path:
                out.update(a.labels)
            else:
                _collect_names(a, out)
        return
    if cls is RecordType:
        for f in t.fields:  # type: ignore[union-attr]
            out.add(f.label)
            _collect_names(f.type, out)
        return
    if cls is Singleton:
        _collect_names(t.base, out)  # type: ignore[union-attr]
        _collect_names(t.value, out)  # type: ignore[union-attr]
        return
    _collect_names_slow(t, out)


def _collect_names_slow(t: Type | Term, out: set[str]) -> None:
    match t:
        case Const() | BasicType() | Top() | Bottom():
            pass
        case Path(labels):
            out.update(labels)
        case Apply(_, args) | PType(_, args):
            for a in args:
                _collect_names(a, out)
        case Singleton(base, value):
            _collect_names(base, out)
            _collect_names(value, out)
        case RecordType():
            for f in t.fields:
                out.add(f.label)
                _collect_names(f.type, out)
        case Var(name):
            out.add(name)
        case Lambda(var, domain, body):
            out.add(var)
            if domain is not None:
                _collect_names(domain, out)
            _collect_names(body, out)
        case (
            FunctionType(left, right)
            | MergeType(left, right)
            | Application(left, right)
            | MeetType(left, right)
            | JoinType(left, right)
        ):
            _collect_names(left, out)
            _collect_names(right, out)
        case ListType(element):
            _collect_names(element, out)
        case _:
            assert_never(t)


def top_labels(t: Type) -> frozenset[str]:
    """The labels of ``t``'s outermost record types (those :func:`relabel` renames by default).

    >>> from ttr.types import *
    >>> sorted(top_labels(MeetType(RecordType.of(("x", E)), RecordType.of(("r", RecordType.of(("y", E)))))))
    ['r', 'x']
    """
    out: set[str] = set()
    stack: list[Type] = [t]
    while stack:
        u = stack.pop()
        match u:
            case RecordType():
                out.update(u.labels)
            case BasicType() | PType() | Singleton() | Var() | Top() | Bottom():
                pass
            case Lambda(_, domain, body):
                if domain is not None:
                    stack.append(domain)
                stack.append(body)
            case (
                FunctionType(left, right)
                | MergeType(left, right)
                | Application(left, right)
                | MeetType(left, right)
                | JoinType(left, right)
            ):
                stack += (left, right)
            case ListType(element):
                stack.append(element)
            case _:
                assert_never(u)
    return frozenset(out)


# --------------------------------------------------------------------------- fresh labels


def prefix_of(label: str) -> str:
    """A label's prefix: the label without its trailing digits (``x12`` -> ``x``).

    >>> prefix_of("x12"), prefix_of("head"), prefix_of("p"), prefix_of("7")
    ('x', 'head', 'p', '7')
    """
    stem = label.rstrip("0123456789")
    return stem or label


@attrs.frozen
class FreshLabels:
    """An immutable pool of fresh labels: ``prefix`` + the least unused number >= 1.

    ``used`` are the labels to avoid; :meth:`fresh` returns a label and the pool that
    remembers it was handed out (the pool itself never changes), so one pool value can be
    threaded through a computation, and two pools never interfere.

    >>> pool = FreshLabels.avoiding({"x1", "x2", "p"})
    >>> x, pool = pool.fresh("x")
    >>> p, pool = pool.fresh("p")
    >>> y, pool = pool.fresh("x")
    >>> x, p, y
    ('x3', 'p1', 'x4')
    >>> labels, _ = FreshLabels.avoiding(()).take("e", 3)
    >>> labels
    ('e1', 'e2', 'e3')
    """

    used: frozenset[str] = frozenset()
    next_index: Mapping[str, int] = attrs.field(factory=dict, eq=False, repr=False)
    _key: frozenset[tuple[str, int]] = attrs.field(init=False, repr=False)

    def __attrs_post_init__(self) -> None:
        object.__setattr__(self, "_key", frozenset(self.next_index.items()))

    @classmethod
    def avoiding(cls, used: Iterable[str]) -> FreshLabels:
        return cls(frozenset(used))

    def fresh(self, prefix: str) -> tuple[str, FreshLabels]:
        """A label ``prefix<n>`` not in ``used`` nor handed out before, and the next pool."""
        i = self.next_index.get(prefix, 1)
        while f"{prefix}{i}" in self.used:
            i += 1
        index = dict(self.next_index)
        index[prefix] = i + 1
        return f"{prefix}{i}", FreshLabels(self.used, index)

    def take(self, prefix: str, n: int) -> tuple[tuple[str, ...], FreshLabels]:
        """``n`` fresh labels with one prefix, and the next pool."""
        out: list[str] = []
        pool = self
        for _ in range(n):
            label, pool = pool.fresh(prefix)
            out.append(label)
        return tuple(out), pool


def apart_mapping(
    a: Type,
    b: Type | frozenset[str],
    *,
    fixed: frozenset[str] = DEFAULT_FIXED,
    pool: FreshLabels | None = None,
) -> tuple[dict[str, str], FreshLabels]:
    """The renaming :func:`relabel_apart` applies, and the pool after it.

    Every outermost label of ``a`` that ``b`` uses anywhere (:func:`names`) and that is not
    ``fixed`` gets a fresh label with its prefix, avoiding every name of ``a`` and ``b`` (and
    ``pool.used``). ``b`` may be given as its precomputed ``names(b)``.

    >>> from ttr.types import *
    >>> apart_mapping(RecordType.of(("x", E), ("head", E)), frozenset({"x", "x1", "head"}))[0]
    {'x': 'x2'}
    """
    b_names = b if isinstance(b, frozenset) else names(b)
    clashing = sorted(top_labels(a) & b_names - fixed)
    if not clashing:
        return {}, pool if pool is not None else FreshLabels()
    a_names = names(a)
    base = pool if pool is not None else FreshLabels()
    pool = FreshLabels(base.used | a_names | b_names, base.next_index)
    mapping: dict[str, str] = {}
    for label in clashing:
        mapping[label], pool = pool.fresh(prefix_of(label))
    return mapping, pool


def relabel_apart(
    a: Type, b: Type | frozenset[str], *, fixed: frozenset[str] = DEFAULT_FIXED
) -> Type:
    """``a`` with its outermost labels renamed apart from ``b``'s names (``fixed`` stay).

    Cost: linear in the sizes of ``a`` and ``b``; to rename many types apart from one
    context, pass ``names(context)`` (a frozenset) once computed as ``b``.

    Laws:

    - ``relabel_apart_is_alpha_equivalent``: ``alpha_equivalent(relabel_apart(a, b), a)``;
    - ``relabel_apart_is_apart``: ``top_labels(relabel_apart(a, b)) & names(b) <= fixed``.

    >>> from ttr.types import *
    >>> w = RecordType.of(("x", E), ("head", Singleton(E, Path.of("x"))), ("p", PType("red", (Path.of("x"),))))
    >>> ctx = RecordType.of(("x", Singleton(E, Const("o1"))), ("x1", E), ("head", Singleton(E, Path.of("x"))), ("p", T))
    >>> print(relabel_apart(w, ctx))
    [x2 : e|head==x2 : e|p1==red(x2) : t]
    """
    mapping, _ = apart_mapping(a, b, fixed=fixed)
    return relabel(a, mapping)
