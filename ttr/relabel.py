"""Relabelling: renaming the labels of record types, and equality up to renaming.

A label is a *binder*: a path ``r.l1.l2`` that reads it refers to the field of the nearest
enclosing record type that has the label ``r`` (or to the variable of an enclosing
:class:`~ttr.types.Lambda`), then to the field ``l1`` of that field's record type, and so
on. Relabelling renames binders and rewrites every path component that refers to them;
lambda-bound variables are not labels and are never renamed; a path whose head is bound
nowhere in the type (a *free* reference to an enclosing context) is left alone.

- :func:`relabel` - rename labels by a mapping (the outermost record types, or all);
- :func:`alpha_equivalent` - equal up to a consistent one-to-one renaming of labels;
- :class:`FreshLabels` - an immutable pool of fresh labels per prefix (``x1``, ``e2``, ``p3``);
- :func:`relabel_apart` - rename a type's labels so they do not clash with another's
  (DyLan's ``freshput``, before a word's record type is merged into the context).

>>> from ttr.types import *
>>> rt = RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),))))
>>> print(relabel(rt, {"x": "x1"}))
[x1 : e|p==red(x1) : t]
>>> alpha_equivalent(rt, relabel(rt, {"x": "y", "p": "q"}))
True
>>> print(relabel_apart(rt, RecordType.of(("x", E))))
[x1 : e|p==red(x1) : t]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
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
    "ALPHA_SEARCH_BUDGET",
    "DEFAULT_FIXED",
    "FreshLabels",
    "alpha_equivalent",
    "apart_mapping",
    "names",
    "prefix_of",
    "relabel",
    "relabel_apart",
    "top_labels",
]

DEFAULT_FIXED: frozenset[str] = frozenset({"head"})
ALPHA_SEARCH_BUDGET = 100_000
"""Individualisation steps :func:`alpha_equivalent` may take before it gives up."""

# ------------------------------------------------------------------------------- scopes


@attrs.frozen
class _RecScope:
    """A record type being traversed: its fields (old labels) and how they are renamed."""

    types: Mapping[str, Type]
    rename: Mapping[str, str]
    new_labels: frozenset[str]
    depth: int


@attrs.frozen
class _LamScope:
    var: str
    domain: Type | None
    depth: int


_Scope: TypeAlias = _RecScope | _LamScope
_EMPTY: Mapping[str, str] = {}


class _Relabeller:
    """One relabelling pass: ``mapping`` applies to record types at depth 0 (or all)."""

    def __init__(self, mapping: Mapping[str, str], deep: bool) -> None:
        self.mapping = mapping
        self.deep = deep

    def rename_at(self, depth: int) -> Mapping[str, str]:
        return self.mapping if (self.deep or depth == 0) else _EMPTY

    # -- terms
    def path(self, labels: tuple[str, ...], scopes: tuple[_Scope, ...]) -> tuple[str, ...]:
        head = labels[0]
        for i in range(len(scopes) - 1, -1, -1):
            s = scopes[i]
            if isinstance(s, _RecScope):
                if head in s.types:
                    new_head = s.rename.get(head, head)
                    self._check_capture(new_head, scopes, i + 1, labels)
                    return (new_head,) + self._tail(labels[1:], s.types[head], s.depth + 1)
            elif s.var == head:
                self._check_capture(head, scopes, i + 1, labels)
                domain = s.domain
                if isinstance(domain, RecordType):
                    return (head,) + self._tail(labels[1:], domain, s.depth)
                return labels
        self._check_capture(head, scopes, 0, labels)
        return labels

    def _tail(self, tail: tuple[str, ...], t: Type, depth: int) -> tuple[str, ...]:
        out: list[str] = []
        for k, comp in enumerate(tail):
            if isinstance(t, RecordType) and comp in t:
                out.append(self.rename_at(depth).get(comp, comp))
                t = t.index[comp]
                depth += 1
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
    def type(self, t: Type, scopes: tuple[_Scope, ...], depth: int) -> Type:
        # fast paths for the common classes, returning ``t`` itself when nothing changes
        cls = type(t)
        if cls is BasicType:
            return t
        if cls is PType:
            args = tuple(self.term(a, scopes) for a in t.args)  # type: ignore[union-attr]
            return t if args == t.args else PType(t.pred, args)  # type: ignore[union-attr]
        if cls is Singleton:
            base = self.type(t.base, scopes, depth)  # type: ignore[union-attr]
            value = self.term(t.value, scopes)  # type: ignore[union-attr]
            if base is t.base and value is t.value:  # type: ignore[union-attr]
                return t
            return Singleton(base, value)
        match t:
            case BasicType() | Var() | Top() | Bottom():
                return t
            case PType(pred, args):
                return PType(pred, tuple(self.term(a, scopes) for a in args))
            case Singleton(base, value):
                return Singleton(self.type(base, scopes, depth), self.term(value, scopes))
            case RecordType():
                rename = self.rename_at(depth)
                new_labels = frozenset(rename.get(f.label, f.label) for f in t.fields)
                if len(new_labels) != len(t.fields):
                    raise TTRError(f"relabelling merges two labels of {t}")
                inner = scopes + (_RecScope(t.index, rename, new_labels, depth),)
                return RecordType(
                    tuple(
                        Field(rename.get(f.label, f.label), self.type(f.type, inner, depth + 1))
                        for f in t.fields
                    )
                )
            case FunctionType(domain, codomain):
                return FunctionType(
                    self.type(domain, scopes, depth), self.type(codomain, scopes, depth)
                )
            case Lambda(var, domain, body):
                new_domain = None if domain is None else self.type(domain, scopes, depth)
                inner = scopes + (_LamScope(var, domain, depth),)
                return Lambda(var, new_domain, self.type(body, inner, depth))
            case MergeType(left, right):
                return MergeType(self.type(left, scopes, depth), self.type(right, scopes, depth))
            case Application(functor, argument):
                return Application(
                    self.type(functor, scopes, depth), self.type(argument, scopes, depth)
                )
            case ListType(element):
                return ListType(self.type(element, scopes, depth))
            case MeetType(left, right):
                return MeetType(self.type(left, scopes, depth), self.type(right, scopes, depth))
            case JoinType(left, right):
                return JoinType(self.type(left, scopes, depth), self.type(right, scopes, depth))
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
    return _Relabeller(mapping, deep).type(t, (), 0)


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


# ------------------------------------------------------------------- alpha-equivalence
#
# Both types are compiled to an intermediate form in which every field label is a binder
# id, every path component that refers to a field is that binder's id, and lambda variables
# are de Bruijn indices. Binders of both sides are then coloured by iterated refinement
# (Weisfeiler-Leman colour refinement: a binder's colour summarises its field type with
# the colours of what it reads, its parent, and who reads it). Differing colour histograms
# prove non-equivalence; otherwise a bijection respecting colours is built by
# individualisation-refinement (pick an ambiguous colour class, pair one binder of a with
# each candidate of b in turn, refine again) and verified exactly.

_IR: TypeAlias = tuple[object, ...]


class _Compiled:
    def __init__(self, offset: int) -> None:
        self.next_id = offset
        self.label: dict[int, str] = {}
        self.field_ir: dict[int, _IR] = {}
        self.parent: dict[int, int | None] = {}
        self.readers: dict[int, list[int]] = {}
        self.root_scope: dict[int, int] = {}
        self.root_scopes = 0
        self.root: _IR = ()

    def register(
        self, rt: RecordType, parent: int | None, pre: dict[int, dict[str, int]]
    ) -> dict[str, int]:
        ids: dict[str, int] = {}
        scope = self.root_scopes
        if parent is None:
            self.root_scopes += 1
        for f in rt.fields:
            i = self.next_id
            self.next_id += 1
            ids[f.label] = i
            self.label[i] = f.label
            self.parent[i] = parent
            self.readers[i] = []
            if parent is None:
                self.root_scope[i] = scope
            if isinstance(f.type, RecordType):
                pre[i] = self.register(f.type, i, pre)
        return ids


@attrs.frozen
class _CRec:
    ids: Mapping[str, int]


@attrs.frozen
class _CLam:
    var: str
    domain_ids: Mapping[str, int] | None


def _compile(t: Type, offset: int) -> _Compiled:
    """``t`` with labels as binder ids (from ``offset``), lambda variables as indices."""
    c = _Compiled(offset)
    children: dict[int, dict[str, int]] = {}

    def term(x: Term, scopes: tuple[_CRec | _CLam, ...], owner: int | None) -> _IR:
        match x:
            case Const(name):
                return ("c", name)
            case Apply(functor, args):
                return ("ap", functor, tuple(term(a, scopes, owner) for a in args))
            case Path(labels):
                return ("p", path(labels, scopes, owner))
            case _:
                assert_never(x)

    def path(
        labels: tuple[str, ...], scopes: tuple[_CRec | _CLam, ...], owner: int | None
    ) -> tuple[object, ...]:
        head = labels[0]
        index = 0
        for s in reversed(scopes):
            if isinstance(s, _CRec):
                if head in s.ids:
                    b = s.ids[head]
                    if owner is not None:
                        c.readers[b].append(owner)
                    return (("b", b),) + tail(labels[1:], children.get(b), owner)
            else:
                if s.var == head:
                    return (("v", index),) + tail(labels[1:], s.domain_ids, owner)
                index += 1
        return tuple(("s", comp) for comp in labels)

    def tail(
        comps: tuple[str, ...], ids: Mapping[str, int] | None, owner: int | None
    ) -> tuple[object, ...]:
        out: list[object] = []
        for k, comp in enumerate(comps):
            if ids is not None and comp in ids:
                b = ids[comp]
                out.append(("b", b))
                if owner is not None:
                    c.readers[b].append(owner)
                ids = children.get(b)
            else:
                out.extend(("s", x) for x in comps[k:])
                break
        return tuple(out)

    def typ(
        x: Type, scopes: tuple[_CRec | _CLam, ...], owner: int | None, pre: Mapping[str, int] | None
    ) -> _IR:
        match x:
            case BasicType(name):
                return ("B", name)
            case PType(pred, args):
                return ("P", pred, tuple(term(a, scopes, owner) for a in args))
            case Singleton(base, value):
                return ("S", typ(base, scopes, owner, None), term(value, scopes, owner))
            case RecordType():
                ids = pre if pre is not None else c.register(x, owner, children)
                inner = scopes + (_CRec(ids),)
                fields = []
                for f in x.fields:
                    b = ids[f.label]
                    c.field_ir[b] = typ(f.type, inner, b, children.get(b))
                    fields.append(b)
                return ("R", tuple(fields))
            case FunctionType(domain, codomain):
                return ("F", typ(domain, scopes, owner, None), typ(codomain, scopes, owner, None))
            case Lambda(var, domain, body):
                dom_ir: _IR | None = None
                dom_ids: Mapping[str, int] | None = None
                if domain is not None:
                    dom_ir = typ(domain, scopes, owner, None)
                    if isinstance(domain, RecordType):
                        dom_ids = _ids_of(dom_ir)
                lam = _CLam(var, dom_ids)
                return ("L", dom_ir, typ(body, scopes + (lam,), owner, None))
            case Var(name):
                index = 0
                for s in reversed(scopes):
                    if isinstance(s, _CLam):
                        if s.var == name:
                            return ("V", index)
                        index += 1
                return ("FV", name)
            case MergeType(left, right):
                return ("M", typ(left, scopes, owner, None), typ(right, scopes, owner, None))
            case Application(functor, argument):
                return ("A", typ(functor, scopes, owner, None), typ(argument, scopes, owner, None))
            case ListType(element):
                return ("Li", typ(element, scopes, owner, None))
            case MeetType(left, right):
                return ("&", typ(left, scopes, owner, None), typ(right, scopes, owner, None))
            case JoinType(left, right):
                return ("|", typ(left, scopes, owner, None), typ(right, scopes, owner, None))
            case Top():
                return ("T",)
            case Bottom():
                return ("Bot",)
            case _:
                assert_never(x)

    def _ids_of(ir: _IR) -> dict[str, int]:
        bs = ir[1]
        assert isinstance(bs, tuple)
        return {c.label[b]: b for b in bs}

    c.root = typ(t, (), None, None)
    return c


_Template: TypeAlias = tuple[int, tuple[int, ...], tuple[tuple[int, ...], ...]]


def _template(ir: object, skeletons: dict[object, int]) -> _Template:
    """``ir`` split into a binder-free skeleton (interned), the binders it reads in order,
    and the binder lists of its record types: a shape is then cheap to recompute."""
    refs: list[int] = []
    recs: list[tuple[int, ...]] = []

    def walk(x: object) -> object:
        if not isinstance(x, tuple) or not x:
            return x
        tag = x[0]
        if tag == "b":
            refs.append(x[1])
            return ("b",)
        if tag == "R":
            recs.append(x[1])
            return ("R", len(x[1]))
        return tuple(walk(y) for y in x)

    skeleton = walk(ir)
    return skeletons.setdefault(skeleton, len(skeletons)), tuple(refs), tuple(recs)


def _shape(tpl: _Template, colour: Mapping[int, int]) -> object:
    """A template with binders replaced by their colours, record types as sorted colours."""
    skeleton, refs, recs = tpl
    return (
        skeleton,
        tuple([colour[r] for r in refs]),
        tuple([tuple(sorted([colour[c] for c in ids])) for ids in recs]),
    )


def _refine(
    tpl: Mapping[int, _Template],
    parent: Mapping[int, int | None],
    readers: Mapping[int, list[int]],
    binders: list[int],
    colour: dict[int, int],
    table: dict[object, int],
) -> dict[int, int]:
    """Refine ``colour`` on ``binders`` (a set closed under the edges) until stable."""
    colour = dict(colour)
    count = len({colour[u] for u in binders})
    while True:
        new: dict[int, int] = {}
        for u in binders:
            p = parent[u]
            sig = (
                colour[u],
                _shape(tpl[u], colour),
                None if p is None else colour[p],
                tuple(sorted([colour[r] for r in readers[u]])),
            )
            new[u] = table.setdefault(sig, len(table))
        colour.update(new)
        new_count = len(set(new.values()))
        if new_count == count:
            return colour
        count = new_count


def _components(c: _Compiled) -> list[list[int]]:
    """Connected components of binders (edges: parent-child and reader-read)."""
    up: dict[int, int] = {u: u for u in c.label}

    def find(u: int) -> int:
        while up[u] != u:
            up[u] = up[up[u]]
            u = up[u]
        return u

    for u in c.label:
        p = c.parent[u]
        if p is not None:
            up[find(u)] = find(p)
        for r in c.readers[u]:
            up[find(u)] = find(r)
    groups: dict[int, list[int]] = {}
    for u in c.label:
        groups.setdefault(find(u), []).append(u)
    return list(groups.values())


class _Matcher:
    def __init__(self, ca: _Compiled, cb: _Compiled, table: dict[object, int]) -> None:
        self.ca, self.cb, self.table = ca, cb, table
        self.comp = {**ca.field_ir, **cb.field_ir}
        self.parent = {**ca.parent, **cb.parent}
        self.readers = {**ca.readers, **cb.readers}
        self.skeletons: dict[object, int] = {}
        self.tpl = {u: _template(ir, self.skeletons) for u, ir in self.comp.items()}
        self.budget = ALPHA_SEARCH_BUDGET

    def refine(self, binders: list[int], colour: dict[int, int]) -> dict[int, int]:
        return _refine(self.tpl, self.parent, self.readers, binders, colour, self.table)

    def root_shapes_agree(self, colour: Mapping[int, int]) -> bool:
        ta = _template(self.ca.root, self.skeletons)
        tb = _template(self.cb.root, self.skeletons)
        return _shape(ta, colour) == _shape(tb, colour)

    def match(
        self, us: list[int], vs: list[int], colour: dict[int, int], level: int = 0
    ) -> dict[int, int] | None:
        """A colour-respecting isomorphism from component ``us`` onto ``vs``, or None.

        ``colour`` is stable on entry at level 0 (refined globally); deeper levels refine
        after individualising a pair."""
        if level:
            self.budget -= 1
            if self.budget < 0:
                raise TTRError(
                    f"alpha-equivalence search exceeded its budget of {ALPHA_SEARCH_BUDGET} "
                    "individualisations (a highly symmetric type)"
                )
            colour = self.refine(us + vs, colour)
        cells: dict[int, tuple[list[int], list[int]]] = {}
        for u in us:
            cells.setdefault(colour[u], ([], []))[0].append(u)
        for v in vs:
            if colour[v] not in cells:
                return None
            cells[colour[v]][1].append(v)
        if any(len(x) != len(y) for x, y in cells.values()):
            return None
        ambiguous = [cell for cell in cells.values() if len(cell[0]) > 1]
        if not ambiguous:
            rename = {x[0]: y[0] for x, y in cells.values()}
            return rename if self.verify(us, rename) else None
        xs, ys = min(ambiguous, key=lambda cell: len(cell[0]))
        marker = self.table.setdefault(("individualised", level, len(self.table)), len(self.table))
        for v in ys:
            trial = dict(colour)
            trial[xs[0]] = marker
            trial[v] = marker
            found = self.match(us, vs, trial, level + 1)
            if found is not None:
                return found
        return None

    def verify(self, us: list[int], rename: Mapping[int, int]) -> bool:
        """Is ``rename`` an exact isomorphism on the fields of ``us`` (shallowly: each
        binder's field type, with binders renamed, is its image's; parents correspond)?"""
        for u in us:
            v = rename[u]
            pu, pv = self.parent[u], self.parent[v]
            if (pu is None) != (pv is None) or (pu is not None and rename.get(pu) != pv):
                return False
            if not _same(self.tpl[u], self.tpl[v], rename):
                return False
        return True

    def verify_root(self, rename: Mapping[int, int]) -> bool:
        ta = _template(self.ca.root, self.skeletons)
        tb = _template(self.cb.root, self.skeletons)
        return _same(ta, tb, rename)


def _same(ta: _Template, tb: _Template, rename: Mapping[int, int]) -> bool:
    """Do two templates agree once ``ta``'s binders are renamed (record types as sets)?"""
    if ta[0] != tb[0] or len(ta[2]) != len(tb[2]):
        return False
    if tuple([rename.get(r, -1) for r in ta[1]]) != tb[1]:
        return False
    return all(
        frozenset([rename.get(c, -1) for c in x]) == frozenset(y)
        for x, y in zip(ta[2], tb[2], strict=True)
    )


def alpha_equivalent(a: Type, b: Type, fixed: frozenset[str] = DEFAULT_FIXED) -> bool:
    """Are ``a`` and ``b`` equal up to a consistent one-to-one renaming of labels?

    Labels in ``fixed`` are not renamed (DyLan keeps ``head``); each record type's labels
    are renamed independently (they are distinct binders); lambda-bound variables are
    compared up to renaming too (``R^R`` and ``S^S`` are alpha-equivalent); free references
    and basic types, predicates and constants are compared as they are. Field order does
    not matter, as for ``==``.

    Method: both types are compiled so that labels are binder ids and lambda variables de
    Bruijn indices; the binders of both are coloured by colour refinement (a binder's
    colour summarises its field type with the colours of what it reads, its parent record
    and its readers). Differing colour histograms prove non-equivalence. Otherwise the
    connected components of the dependency graph are paired greedily by colour (isomorphic
    components are interchangeable, so greedy pairing is exact), each pair by
    individualisation-refinement restricted to it, and the whole bijection is verified.
    Cost: O(r * n log n) refinement for n fields and r rounds (r is about the longest
    dependency chain), plus, per component of size c, O(c) refinements only when the
    component has symmetries refinement cannot split. Only pathological, highly symmetric
    dependency graphs could need more; after :data:`ALPHA_SEARCH_BUDGET` individualisation
    steps the search raises :class:`~ttr.errors.TTRError` rather than run on.

    Laws: ``alpha_equivalent_is_reflexive``, ``alpha_equivalent_is_symmetric``,
    ``alpha_equivalent_is_transitive`` (an equivalence relation), and it contains ``==``
    (``alpha_equivalent_contains_equality``).

    >>> from ttr.types import *
    >>> a = RecordType.of(("x", E), ("y", E), ("p", PType("red", (Path.of("x"),))), ("q", PType("blue", (Path.of("y"),))))
    >>> b = RecordType.of(("u", E), ("v", E), ("p1", PType("blue", (Path.of("u"),))), ("p2", PType("red", (Path.of("v"),))))
    >>> alpha_equivalent(a, b)
    True
    >>> alpha_equivalent(a, relabel(b, {"p1": "head"}))
    False
    >>> alpha_equivalent(Lambda("R", None, Var("R")), Lambda("S", None, Var("S")))
    True
    """
    if a == b:
        return True
    ca = _compile(a, 0)
    cb = _compile(b, ca.next_id)
    if len(ca.label) != len(cb.label):
        return False
    table: dict[object, int] = {}
    colour: dict[int, int] = {}
    for c in (ca, cb):
        for u, label in c.label.items():
            key = ("init", label if label in fixed else None, c.root_scope.get(u))
            colour[u] = table.setdefault(key, len(table))
    m = _Matcher(ca, cb, table)
    colour = m.refine(list(ca.label) + list(cb.label), colour)
    if _histogram(ca, colour) != _histogram(cb, colour):
        return False
    if not m.root_shapes_agree(colour):
        return False
    groups: dict[tuple[int, ...], list[list[int]]] = {}
    for comp in _components(cb):
        groups.setdefault(tuple(sorted(colour[v] for v in comp)), []).append(comp)
    rename: dict[int, int] = {}
    for comp in _components(ca):
        candidates = groups.get(tuple(sorted(colour[u] for u in comp)), [])
        for k, vs in enumerate(candidates):
            found = m.match(comp, vs, colour)
            if found is not None:
                rename.update(found)
                del candidates[k]
                break
        else:
            return False
    return m.verify_root(rename)


def _histogram(c: _Compiled, colour: Mapping[int, int]) -> dict[int, int]:
    h: dict[int, int] = {}
    for u in c.label:
        h[colour[u]] = h.get(colour[u], 0) + 1
    return h
