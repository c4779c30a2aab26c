"""Canonical terms: what a path or a manifest value denotes inside record types.

A path is resolved lexically (in the innermost enclosing record type that has its first
label) and followed through manifest fields (``head==x``, ``x==john``) to a constant or to
the first unrestricted field of its chain. The result is a *canonical term*, a plain tuple
(:data:`CTerm`) that two sides of a comparison can compare with ``==``:

- ``("c", name)`` - a constant;
- ``("p", key)`` - the unrestricted field at position ``key`` (a tuple of labels);
- ``("f", labels)`` - a free path (bound by no record type in sight);
- ``("a", functor, args)`` - a functor applied to canonical terms;
- ``("x", term, labels)`` - a projection out of a value that is not a field position.

>>> from ttr.types import *
>>> rt = RecordType.of(("x", Singleton(E, Const("john"))), ("head", Singleton(E, Path.of("x"))),
...                    ("y", E), ("p", PType("near", (Path.of("head"), Path.of("y")))))
>>> c = Canonicaliser.of(rt)
>>> c.walk((), ("head",)), c.walk((), ("y",))
(('c', 'john'), ('p', ('y',)))
>>> sorted(path_heads(rt.index["p"])), signature(rt.index["p"])
(['head', 'y'], ('p', 'near', 2))

The same machinery gives a normal form, :func:`normalise`, in which every manifest value and
ptype argument is written as its canonical value.
"""

from __future__ import annotations

from typing import TypeAlias, assert_never

from ttr.types import (
    BOTTOM,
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
    "WILD",
    "CTerm",
    "Canonicaliser",
    "Key",
    "closed_term",
    "distinct_ground",
    "is_ground",
    "normalise",
    "path_heads",
    "signature",
    "singleton_leaves",
]

CTerm: TypeAlias = tuple[object, ...]
"""A canonical term (see the module docstring)."""
Key: TypeAlias = tuple[str, ...]
"""A position: the labels from the root; markers starting with ``#`` step into a type that
is not a field (a list element, a meet component...), so record types there are opaque."""

_MAX_CHAIN = 64


class Canonicaliser:
    """One type's record types by position, and the canonical terms read in them.

    ``records`` maps a position to the record type there; a term at a position is resolved
    in the innermost enclosing record type that has its first label (lexical scoping).
    Canonical values are memoised per ``(scope, labels)``.
    """

    __slots__ = ("cache", "records")

    def __init__(self) -> None:
        self.records: dict[Key, RecordType] = {}
        self.cache: dict[tuple[Key, tuple[str, ...]], CTerm] = {}

    @classmethod
    def of(cls, root: RecordType) -> Canonicaliser:
        """A canonicaliser with ``root`` as the record type at the root position."""
        c = cls()
        c.records[()] = root
        return c

    def scope_of(self, pos: Key, head: str) -> Key | None:
        """The position of the record type that binds ``head`` read at ``pos``."""
        records = self.records
        if len(pos) == 1 and pos not in records:  # a top-level field's own type
            root = records.get(())
            return () if root is not None and head in root.index else None
        for j in range(len(pos), -1, -1):
            p = pos[:j]
            r = records.get(p)
            if r is not None and head in r.index:
                return p
        return None

    def canon_path(self, pos: Key, labels: tuple[str, ...], depth: int = 0) -> CTerm:
        scope = self.scope_of(pos, labels[0])
        if scope is None:
            return ("f", labels)
        return self.walk(scope, labels, depth)

    def walk(self, scope: Key, labels: tuple[str, ...], depth: int = 0) -> CTerm:
        """Canonical value of ``labels`` read in the record type at ``scope``."""
        ck = (scope, labels)
        hit = self.cache.get(ck)
        if hit is not None:
            return hit
        out = self._walk(scope, labels, depth)
        self.cache[ck] = out
        return out

    def _walk(self, scope: Key, labels: tuple[str, ...], depth: int) -> CTerm:
        rt = self.records[scope]
        head, rest = labels[0], labels[1:]
        full = scope + (head,)
        t = rt.index.get(head)
        if t is None or depth > _MAX_CHAIN:
            return ("p", scope + labels)
        if isinstance(t, Singleton):
            value = self.canon_term(scope, t.value, depth + 1)
            if not rest:
                return value
            if value[0] == "p":
                target: Key = value[1]  # type: ignore[assignment]
                return self.follow(target, rest, depth + 1)
            return ("x", value, rest)
        if not rest:
            return ("p", full)
        if isinstance(t, RecordType):
            self.records.setdefault(full, t)
            return self.walk(full, rest, depth + 1)
        return ("p", scope + labels)

    def follow(self, target: Key, rest: tuple[str, ...], depth: int) -> CTerm:
        """Canonical value of ``target.rest`` where ``target`` is a field position."""
        parent = target[:-1]
        if parent in self.records:
            t = self.records[parent].index.get(target[-1])
            if isinstance(t, RecordType):
                self.records.setdefault(target, t)
                return self.walk(target, rest, depth)
        return ("p", target + rest)

    def canon_term(self, pos: Key, term: Term, depth: int = 0) -> CTerm:
        """The canonical value of ``term`` read at ``pos``."""
        match term:
            case Const(name):
                return ("c", name)
            case Path(labels):
                return self.canon_path(pos, labels, depth)
            case Apply(functor, args):
                return ("a", functor, tuple(self.canon_term(pos, a, depth) for a in args))
            case _:
                assert_never(term)


def is_ground(c: CTerm) -> bool:
    """A constant, or a functor applied to ground terms."""
    if c[0] == "c":
        return True
    return c[0] == "a" and all(is_ground(x) for x in c[2])  # type: ignore[attr-defined]


def distinct_ground(a: CTerm, b: CTerm) -> bool:
    """Two ground terms that differ denote different objects: terms are read as a free
    term algebra (unique names), so ``shape(john)`` and ``mary`` clash as ``john`` and
    ``mary`` do."""
    return a != b and is_ground(a) and is_ground(b)


def closed_term(c: CTerm) -> Term | None:
    """A ground canonical term written back as a term (``None`` if it is not ground).

    >>> closed_term(("a", "shape", (("c", "o1"),)))
    Apply(functor='shape', args=(Const(name='o1'),))
    """
    if c[0] == "c":
        return Const(str(c[1]))
    if c[0] == "a":
        args = [closed_term(a) for a in c[2]]  # type: ignore[attr-defined]
        if any(a is None for a in args):
            return None
        return Apply(str(c[1]), tuple(a for a in args if a is not None))
    return None


def singleton_leaves(t: Type) -> list[Singleton]:
    """The singleton types ``t`` is a meet of, looking through meets and singletons'
    bases (``(e_{o1} && e_{x})``, ``(e_{o2})_{o1}``): all the values ``t`` is equal to."""
    out: list[Singleton] = []
    stack = [t]
    while stack:
        u = stack.pop()
        if isinstance(u, MeetType):
            stack += (u.right, u.left)
        elif isinstance(u, Singleton):
            out.append(u)
            stack.append(u.base)
    return out


# ----------------------------------------------------------------------------- heads


def path_heads(t: Type | Term, bound: frozenset[str] = frozenset()) -> frozenset[str]:
    """First labels of the paths in ``t`` that no record type or lambda inside ``t`` binds
    (nor ``bound``): the labels ``t`` reads from its context.

    >>> from ttr.types import *
    >>> sorted(path_heads(RecordType.of(("y", E), ("p", PType("near", (Path.of("x"), Path.of("y"),))))))
    ['x']
    """
    out: set[str] = set()
    _heads(t, bound, out)
    return frozenset(out)


def _heads(t: Type | Term, bound: frozenset[str], out: set[str]) -> None:
    match t:
        case Path(labels):
            if labels[0] not in bound:
                out.add(labels[0])
        case Apply(_, args) | PType(_, args):
            for a in args:
                _heads(a, bound, out)
        case Const() | BasicType() | Var() | Top() | Bottom():
            pass
        case Singleton(base, value):
            _heads(base, bound, out)
            _heads(value, bound, out)
        case RecordType():
            inner = bound | frozenset(t.labels)
            for f in t.fields:
                _heads(f.type, inner, out)
        case (
            FunctionType(a, b)
            | MeetType(a, b)
            | JoinType(a, b)
            | MergeType(a, b)
            | Application(a, b)
        ):
            _heads(a, bound, out)
            _heads(b, bound, out)
        case ListType(a):
            _heads(a, bound, out)
        case Lambda(var, domain, body):
            if domain is not None:
                _heads(domain, bound, out)
            _heads(body, bound | {var}, out)
        case _:
            assert_never(t)


# ------------------------------------------------------------------------- signatures

WILD: tuple[object, ...] = ("*",)
"""The signature of a type that may stand below a type of any signature (a meet, a join,
an unevaluated merge or application, Top, Bottom)."""


def signature(t: Type) -> tuple[object, ...]:
    """What a field type shares with every subtype's field type, as a hashable key: the
    constructor, a basic type's name, a ptype's predicate and arity (a singleton has its
    base's signature; :data:`WILD` for the types that escape the classification)."""
    k = type(t)
    if k is BasicType:
        return ("b", t.name)  # type: ignore[union-attr]
    if k is PType:
        return ("p", t.pred, len(t.args))  # type: ignore[union-attr]
    match t:
        case BasicType(name):
            return ("b", name)
        case PType(pred, args):
            return ("p", pred, len(args))
        case Singleton(base, _):
            return signature(base)
        case RecordType():
            return ("r",)
        case FunctionType():
            return ("fn",)
        case ListType():
            return ("l",)
        case Lambda():
            return ("lam",)
        case Var(name):
            return ("v", name)
        case MeetType() | JoinType() | MergeType() | Application() | Top() | Bottom():
            return WILD
        case _:
            assert_never(t)


# ------------------------------------------------------------------------ normal form


def normalise(t: Type) -> Type:
    """A normal form for record types: every manifest value and ptype argument is replaced
    by its canonical value, and chains of manifest paths point at one representative.

    Within one record type, labels whose canonical values coincide form a class. A class
    with a constant keeps it as every member's manifest value; otherwise its first member
    in field order stays unrestricted and the others become ``==`` that member. A record
    type with a Bottom field normalises to Bottom. Other types are returned with their
    record-type parts normalised.

    >>> from ttr.types import *
    >>> print(normalise(RecordType.of(("x", Singleton(E, Const("john"))),
    ...                               ("y", Singleton(E, Path.of("x"))),
    ...                               ("p", PType("man", (Path.of("y"),))))))
    [x==john : e|y==john : e|p==man(john) : t]
    >>> print(normalise(RecordType.of(("x", Singleton(E, Path.of("y"))), ("y", E))))
    [x : e|y==x : e]
    """
    return _Normaliser().type(t, ())


def _relative(key: Key, at: Key) -> tuple[str, ...]:
    """``key`` as a path read at ``at``: drop the longest common prefix."""
    for j in range(min(len(at), len(key) - 1), -1, -1):
        if key[:j] == at[:j]:
            return key[j:]
    return key


class _Normaliser:
    """One normalisation: the canonicaliser of the type, and each unrestricted class's
    members by position (representative first)."""

    def __init__(self) -> None:
        self.side = Canonicaliser()
        self.reps: dict[Key, list[Key]] = {}

    def term(self, c: CTerm, at: Key) -> Term:
        """A canonical term written back as a term read from the record type at ``at``."""
        tag = c[0]
        if tag == "c":
            return Const(str(c[1]))
        if tag == "a":
            args: tuple[CTerm, ...] = c[2]  # type: ignore[assignment]
            return Apply(str(c[1]), tuple(self.term(a, at) for a in args))
        if tag == "f":
            return Path(c[1])  # type: ignore[arg-type]
        if tag == "p":
            target: Key = c[1]  # type: ignore[assignment]
            for key in [*self.reps.get(target, []), target]:
                rel = _relative(key, at)
                if self.side.scope_of(at, rel[0]) == key[: len(key) - len(rel)]:
                    return Path(rel)
            return Path(_relative(target, at))
        if tag == "x":
            base = self.term(c[1], at)  # type: ignore[arg-type]
            if isinstance(base, Path):
                return Path(base.labels + c[2])  # type: ignore[operator]
            return base
        raise AssertionError(tag)

    def record(self, t: RecordType, pos: Key) -> Type:
        if any(isinstance(f.type, Bottom) for f in t.fields):
            return BOTTOM
        side = self.side
        side.records[pos] = t
        canon = {f.label: side.walk(pos, (f.label,)) for f in t.fields}
        for label in sorted(canon):
            c = canon[label]
            if c[0] == "p":
                self.reps.setdefault(c[1], []).append(pos + (label,))  # type: ignore[arg-type]
        fields = []
        for f in t.fields:
            c = canon[f.label]
            base = f.type.base if isinstance(f.type, Singleton) else f.type
            own = pos + (f.label,)
            nbase = self.type(base, own)
            if isinstance(nbase, Bottom) or self._clash(nbase, own):
                return BOTTOM
            if c[0] == "p" and self.reps[c[1]][0] == own:  # type: ignore[index]
                fields.append(Field(f.label, nbase))
            else:
                fields.append(Field(f.label, Singleton(nbase, self.term(c, pos))))
        return RecordType(tuple(fields))

    def _clash(self, t: Type, pos: Key) -> bool:
        """Singletons of distinct ground values met: uninhabited."""
        values = [self.side.canon_term(pos, leaf.value) for leaf in singleton_leaves(t)]
        return any(distinct_ground(values[0], v) for v in values[1:])

    def type(self, t: Type, pos: Key) -> Type:
        side = self.side
        match t:
            case RecordType():
                return self.record(t, pos)
            case PType(pred, args):
                return PType(
                    pred, tuple(self.term(side.canon_term(pos, a), pos[:-1]) for a in args)
                )
            case Singleton(base, value):
                return Singleton(
                    self.type(base, pos), self.term(side.canon_term(pos, value), pos[:-1])
                )
            case ListType(element):
                return ListType(self.type(element, pos + ("#e",)))
            case FunctionType(domain, codomain):
                return FunctionType(normalise(domain), self.type(codomain, pos + ("#c",)))
            case MeetType(left, right):
                return MeetType(self.type(left, pos + ("#l",)), self.type(right, pos + ("#r",)))
            case JoinType(left, right):
                return JoinType(self.type(left, pos + ("#l",)), self.type(right, pos + ("#r",)))
            case BasicType() | Lambda() | Var() | MergeType() | Application() | Top() | Bottom():
                return t
            case _:
                assert_never(t)
