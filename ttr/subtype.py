"""The TTR subtype relation ``left <= right``, plain and modulo relabelling.

The paper's Fig. 2: ``R1 <= R2`` iff every field ``l : T2`` of ``R2`` has a field
``l : T1`` in ``R1`` with ``T1 <= T2``; a manifest field is a subtype of its unrestricted
type, and every record type is a subtype of the empty record type ``R3 = []``.

>>> from ttr.types import *
>>> T1, T2, T3 = BasicType("T1"), BasicType("T2"), BasicType("T3")
>>> R1 = RecordType.of(("l1", T1), ("l2", Singleton(T2, Const("a"))),
...                    ("l3", PType("p", (Path.of("l2"),))))
>>> R2 = RecordType.of(("l1", T1), ("l2", T2))
>>> R3 = RecordType.EMPTY
>>> is_subtype(R1, R2), is_subtype(R2, R1)
(True, False)
>>> is_subtype(R1, R3), is_subtype(R2, R3), is_subtype(R3, R3)
(True, True, True)

With ``T2 <= T2'`` failing (here ``T2'`` is another basic type) ``R1 <= R2'`` fails:

>>> is_subtype(R1, RecordType.of(("l1", T1), ("l2", BasicType("T2'"))))
False

Dependent fields are compared through manifest chains in the left type's context: with
``x==john`` and ``head==x`` a record's ``head`` *is* ``john``.

>>> left = RecordType.of(("x", Singleton(E, Const("john"))), ("head", Singleton(E, Path.of("x"))),
...                      ("p", PType("man", (Path.of("head"),))))
>>> is_subtype(left, RecordType.of(("x", E), ("p", PType("man", (Path.of("x"),)))))
True
>>> is_subtype(left, RecordType.of(("head", Singleton(E, Const("john")))))
True

Modulo relabelling (``relabel=True``) the labels of ``right`` may be renamed one-to-one:

>>> q = RecordType.of(("y", E), ("c", PType("man", (Path.of("y"),))))
>>> is_subtype(left, q), is_subtype(left, q, relabel=True)
(False, True)
>>> sorted(find_relabelling(left, q).items())
[('c', 'p'), ('y', 'x')]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TypeAlias, assert_never

from ttr.errors import TTRError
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
    "DEFAULT_BUDGET",
    "RelabellingBudgetExceeded",
    "find_relabelling",
    "is_equivalent",
    "is_subtype",
    "normalise",
]

DEFAULT_BUDGET = 20_000
"""Search nodes :func:`find_relabelling` may visit before it gives up."""


class RelabellingBudgetExceeded(TTRError):
    """The relabelling search visited more nodes than its budget allowed."""


# A canonical term: ("c", name) a constant, ("p", key) a field of the left type at position
# ``key`` that is not manifest, ("f", labels) a free path, ("a", functor, args) an
# application, ("x", term, labels) a projection out of a non-path value.
CTerm: TypeAlias = tuple[object, ...]
Key: TypeAlias = tuple[str, ...]

_MAX_CHAIN = 64


class _Side:
    """One side's record types by position, and (for the left side) canonical terms.

    A *position* is a tuple of labels from the root; structural steps that are not field
    access (list element, meet component...) add a marker starting with ``#``, so record
    types there are opaque scopes. A term at a position is resolved in the innermost
    enclosing record type that has its first label (lexical scoping).
    """

    __slots__ = ("cache", "records")

    def __init__(self) -> None:
        self.records: dict[Key, RecordType] = {}
        self.cache: dict[tuple[Key, tuple[str, ...]], CTerm] = {}

    def scope_of(self, pos: Key, head: str) -> Key | None:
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
        match term:
            case Const(name):
                return ("c", name)
            case Path(labels):
                return self.canon_path(pos, labels, depth)
            case Apply(functor, args):
                return ("a", functor, tuple(self.canon_term(pos, a, depth) for a in args))
            case _:
                assert_never(term)


class _Checker:
    """State of one subtype problem: the two sides, the pairing of right record positions
    with left ones, the top-level relabelling and the lambda-variable pairing."""

    __slots__ = ("left", "r2l", "right", "sigma", "vars")

    def __init__(self, left: Type, right: Type) -> None:
        self.left = _Side()
        self.right = _Side()
        self.r2l: dict[Key, Key] = {}
        self.sigma: Mapping[str, str] | None = None
        self.vars: dict[str, str] = {}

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
        elif k2 is PType and k1 is PType:
            args1, args2 = t1.args, t2.args  # type: ignore[union-attr]
            if t1.pred != t2.pred or len(args1) != len(args2):  # type: ignore[union-attr]
                return False
            for a1, a2 in zip(args1, args2):
                if self.left_term(p1, a1) != self.right_term(p2, a2):
                    return False
            return True
        # The easy and symmetric cases first (order matters for completeness: split the
        # universally quantified sides before the existential ones).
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
        if isinstance(t1, MeetType) and isinstance(t2, Singleton):
            # a conjunction is a singleton of v if one conjunct is, and is below the base
            want = self.right_term(p2, t2.value)
            return any(
                self.left_term(p1, leaf.value) == want
                for leaf in _conjuncts(t1)
                if isinstance(leaf, Singleton)
            ) and self.sub(t1, p1, t2.base, p2)
        if isinstance(t1, MeetType):
            if self.sub(t1.left, p1 + ("#l",), t2, p2) or self.sub(t1.right, p1 + ("#r",), t2, p2):
                return True
            from ttr.meet import meet

            m = meet(t1.left, t1.right)
            return not isinstance(m, MeetType) and self.sub(m, p1 + ("#m",), t2, p2)
        if isinstance(t2, JoinType):
            return False
        if isinstance(t1, (MergeType, Application)) or isinstance(t2, (MergeType, Application)):
            e1, e2 = _evaluate(t1), _evaluate(t2)
            if isinstance(e1, (MergeType, Application)) or isinstance(e2, (MergeType, Application)):
                return e1 == e2
            return self.sub(e1, p1 + ("#e",), e2, p2 + ("#e",))
        match t2:
            case BasicType(name):
                match t1:
                    case BasicType(name1):
                        return name1 == name
                    case Singleton(base, _):
                        return self.sub(base, p1, t2, p2)
                    case _:
                        return False
            case PType(pred, args):
                if isinstance(t1, Singleton):
                    return self.sub(t1.base, p1, t2, p2)
                if not isinstance(t1, PType) or t1.pred != pred or len(t1.args) != len(args):
                    return False
                return all(
                    self.left_term(p1, a1) == self.right_term(p2, a2)
                    for a1, a2 in zip(t1.args, args)
                )
            case Singleton(base, value):
                if not isinstance(t1, Singleton):
                    return False
                return self.left_term(p1, t1.value) == self.right_term(p2, value) and self.sub(
                    t1.base, p1, base, p2
                )
            case RecordType():
                if isinstance(t1, Singleton):
                    return self.sub(t1.base, p1, t2, p2)
                if not isinstance(t1, RecordType):
                    return False
                return self.records(t1, p1, t2, p2)
            case FunctionType(dom2, cod2):
                if isinstance(t1, Singleton):
                    return self.sub(t1.base, p1, t2, p2)
                if not isinstance(t1, FunctionType):
                    return False
                # contravariant domain: checked as a closed problem the other way round
                return is_subtype(dom2, t1.domain) and self.sub(
                    t1.codomain, p1 + ("#c",), cod2, p2 + ("#c",)
                )
            case Lambda(var2, dom2, body2):
                if not isinstance(t1, Lambda):
                    return False
                if dom2 is not None and not (t1.domain is None or is_subtype(dom2, t1.domain)):
                    return False
                if dom2 is None and t1.domain is not None and not isinstance(t1.domain, Top):
                    return False
                saved = self.vars.get(var2)
                self.vars[var2] = t1.var
                try:
                    return self.sub(t1.body, p1 + ("#b",), body2, p2 + ("#b",))
                finally:
                    if saved is None:
                        del self.vars[var2]
                    else:
                        self.vars[var2] = saved
            case Var(name):
                return isinstance(t1, Var) and t1.name == self.vars.get(name, name)
            case ListType(elem2):
                if isinstance(t1, Singleton):
                    return self.sub(t1.base, p1, t2, p2)
                return isinstance(t1, ListType) and self.sub(
                    t1.element, p1 + ("#e",), elem2, p2 + ("#e",)
                )
            case Bottom():
                return _uninhabited(t1)
            case Top() | MeetType() | JoinType() | MergeType() | Application():  # above
                raise AssertionError("unreachable")
            case _:
                assert_never(t2)

    def records(self, r1: RecordType, p1: Key, r2: RecordType, p2: Key) -> bool:
        """Fig. 2, label-indexed: every field of ``r2`` has a field in ``r1`` below it."""
        if len(r2.fields) > len(r1.fields) and not _has_bottom_field(r1):
            return False
        self.left.records[p1] = r1
        self.right.records[p2] = r2
        self.r2l[p2] = p1
        if _has_bottom_field(r1):
            return True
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
        if isinstance(t2, Singleton) and not isinstance(t1, (Bottom, MeetType, JoinType)):
            base1 = t1.base if isinstance(t1, Singleton) else t1
            return self.left.walk(p1, (l1,)) == self.right_term(p2, t2.value) and self.sub(
                base1, p1 + (l1,), t2.base, p2 + (l2,)
            )
        return self.sub(t1, p1 + (l1,), t2, p2 + (l2,))


def _conjuncts(t: Type) -> list[Type]:
    if isinstance(t, MeetType):
        return _conjuncts(t.left) + _conjuncts(t.right)
    return [t]


def _evaluate(t: Type) -> Type:
    """Reduce merges (and, when ``ttr.substitute`` is available, beta-redexes)."""
    from ttr.merge import evaluate_merges

    return evaluate_merges(t)


def _has_bottom_field(r: RecordType) -> bool:
    return any(isinstance(f.type, Bottom) for f in r.fields)


def _uninhabited(t: Type) -> bool:
    """Bottom, or a record type with a field of type Bottom."""
    return isinstance(t, Bottom) or (isinstance(t, RecordType) and _has_bottom_field(t))


def is_subtype(left: Type, right: Type, relabel: bool = False) -> bool:
    """Is ``left`` a subtype of ``right`` (every witness of ``left`` witnesses ``right``)?

    Record types follow the paper's Fig. 2 (width and depth subtyping, label-indexed, so
    linear in the number of fields up to manifest chains); a manifest field ``l==a : T`` is
    below ``l : T``; every record type is below ``[]``. Paths (ptype arguments, manifest
    values) of both sides are resolved in the *left* type's context and compared by their
    canonical value: a path is followed through manifest fields (``head==x``, ``x==john``)
    to a constant or to the first unrestricted field of its chain. A record type with a
    field of type Bottom is uninhabited and below everything. Function types are
    contravariant in the domain, lists covariant; lambda abstracts compare bodies up to the
    renaming of their variable (domains contravariantly); ``MergeType`` and
    ``Application`` nodes are evaluated first (:func:`ttr.merge.evaluate_merges`, which
    beta-reduces), and compared structurally if they stay unevaluated. A join on the left
    and a meet on the right are split (both parts must hold), then a join on the right or
    a meet on the left (one part must hold, or, on the left, the computed meet; a meet is
    a singleton of ``v`` when one conjunct is). The check is label-indexed: ``O(|right|)``
    field look-ups plus the manifest chains followed (memoised per call).

    With ``relabel=True`` and two record types, ``right``'s top-level labels may be renamed
    one-to-one into ``left``'s (see :func:`find_relabelling`; a search that exceeds its
    node budget raises :class:`RelabellingBudgetExceeded`, a :class:`TTRError`); in any
    other case ``relabel`` changes nothing.

    Complete for this fragment, read with a flat order of basic types (no declared basic
    subtypes), distinct constants naming distinct objects, and no equations between
    objects other than those manifest fields state: record types nested to any depth whose
    fields are basic types, ptypes, singletons over basic or record types, record types,
    lists and non-dependent function types of these, ``Top`` and ``Bottom``, with a join
    on the left or a meet on the right at any depth; manifest values and ptype arguments
    are constants, paths or functor applications, compared after canonicalisation. Sound
    but not complete beyond it: a meet on the left is below a type when one conjunct is
    (or, for two record types, their computed meet), so meets of other types that only
    together fall below a type are missed, as are equations a meet of two singletons
    implies; a join on the right is met by one disjunct, so distributive facts such as
    ``[a : (A||B)] <= ([a : A] || [a : B])`` are missed; function domains that read
    enclosing labels are compared as closed types; lambdas and unevaluated merges or
    applications only up to the renaming of bound variables.

    Laws (each with a Hypothesis test of the same name in ``tests/ttr/test_subtype.py``):

    - reflexivity: ``is_subtype(a, a)``;
    - transitivity: ``a <= b`` and ``b <= c`` imply ``a <= c``;
    - antisymmetry up to equivalence: ``a <= b`` and ``b <= a`` imply
      ``normalise(a) == normalise(b)``;
    - bottom and top: ``Bottom <= a <= Top``, and every record type ``<= []``;
    - relabel invariance: ``is_subtype(a, b, relabel=True)`` equals
      ``is_subtype(a, rho(b), relabel=True)`` for any one-to-one relabelling ``rho``, and
      ``a <= b`` implies ``is_subtype(a, b, relabel=True)``.

    >>> from ttr.types import *
    >>> is_subtype(RecordType.of(("x", Singleton(E, Const("john")))), RecordType.of(("x", E)))
    True
    >>> is_subtype(FunctionType(RecordType.EMPTY, E), FunctionType(RecordType.of(("x", E)), E))
    True
    >>> is_subtype(RecordType.of(("x", E)), JoinType(RecordType.of(("x", E)), BOTTOM))
    True
    """
    if relabel and isinstance(left, RecordType) and isinstance(right, RecordType):
        return find_relabelling(left, right) is not None
    return _Checker(left, right).sub(left, (), right, ())


def is_equivalent(a: Type, b: Type) -> bool:
    """Mutual subtyping: ``a <= b`` and ``b <= a``.

    >>> from ttr.types import *
    >>> is_equivalent(RecordType.of(("x", E), ("y", Singleton(E, Path.of("x")))),
    ...               RecordType.of(("x", Singleton(E, Path.of("y"))), ("y", E)))
    True
    """
    return is_subtype(a, b) and is_subtype(b, a)


# ------------------------------------------------------------------------- normal form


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
    return _normalise(t, _Side(), (), {})


def _term_of(c: CTerm, at: Key, reps: Mapping[Key, list[Key]], side: _Side) -> Term:
    """A canonical term written back as a term read from the record type at ``at``."""
    tag = c[0]
    if tag == "c":
        return Const(str(c[1]))
    if tag == "a":
        args: tuple[CTerm, ...] = c[2]  # type: ignore[assignment]
        return Apply(str(c[1]), tuple(_term_of(a, at, reps, side) for a in args))
    if tag == "f":
        return Path(c[1])  # type: ignore[arg-type]
    if tag == "p":
        target: Key = c[1]  # type: ignore[assignment]
        for key in [*reps.get(target, []), target]:
            rel = _relative(key, at)
            if side.scope_of(at, rel[0]) == key[: len(key) - len(rel)]:
                return Path(rel)
        return Path(_relative(target, at))
    if tag == "x":
        base = _term_of(c[1], at, reps, side)  # type: ignore[arg-type]
        if isinstance(base, Path):
            return Path(base.labels + c[2])  # type: ignore[operator]
        return base
    raise AssertionError(tag)


def _relative(key: Key, at: Key) -> tuple[str, ...]:
    """``key`` as a path read at ``at``: drop the longest common prefix."""
    for j in range(min(len(at), len(key) - 1), -1, -1):
        if key[:j] == at[:j]:
            return key[j:]
    return key


def _normalise(t: Type, side: _Side, pos: Key, reps: dict[Key, list[Key]]) -> Type:
    def term(c: CTerm, at: Key) -> Term:
        return _term_of(c, at, reps, side)

    match t:
        case RecordType():
            if _has_bottom_field(t):
                return BOTTOM
            side.records[pos] = t
            canon = {f.label: side.walk(pos, (f.label,)) for f in t.fields}
            # representative of each unrestricted class: its least label at this level
            for label in sorted(canon):
                c = canon[label]
                if c[0] == "p":
                    # the class's members, its representative first
                    reps.setdefault(c[1], []).append(pos + (label,))  # type: ignore[arg-type]
            fields = []
            for f in t.fields:
                c = canon[f.label]
                base = f.type.base if isinstance(f.type, Singleton) else f.type
                own = pos + (f.label,)
                nbase = _normalise(base, side, own, reps)
                if c[0] == "p" and reps[c[1]][0] == own:  # type: ignore[index]
                    fields.append(Field(f.label, nbase))
                else:
                    fields.append(Field(f.label, Singleton(nbase, term(c, pos))))
            return RecordType(tuple(fields))
        case PType(pred, args):
            return PType(pred, tuple(term(side.canon_term(pos, a), pos[:-1]) for a in args))
        case Singleton(base, value):
            return Singleton(
                _normalise(base, side, pos, reps), term(side.canon_term(pos, value), pos[:-1])
            )
        case ListType(element):
            return ListType(_normalise(element, side, pos + ("#e",), reps))
        case FunctionType(domain, codomain):
            return FunctionType(normalise(domain), _normalise(codomain, side, pos + ("#c",), reps))
        case MeetType(left, right):
            return MeetType(
                _normalise(left, side, pos + ("#l",), reps),
                _normalise(right, side, pos + ("#r",), reps),
            )
        case JoinType(left, right):
            return JoinType(
                _normalise(left, side, pos + ("#l",), reps),
                _normalise(right, side, pos + ("#r",), reps),
            )
        case BasicType() | Lambda() | Var() | MergeType() | Application() | Top() | Bottom():
            return t
        case _:
            assert_never(t)


# ------------------------------------------------------------------ relabelling search


def find_relabelling(
    left: RecordType,
    right: RecordType,
    *,
    fixed: Iterable[str] = (),
    budget: int | None = DEFAULT_BUDGET,
    on_budget: str = "raise",
) -> Mapping[str, str] | None:
    """A one-to-one map ``sigma`` of ``right``'s top-level labels into ``left``'s such that
    ``left <= sigma(right)``, or ``None`` if there is none.

    Only top-level labels are renamed (labels inside nested record types are attribute
    names and stay fixed); every path to a renamed label follows it. By default no label is
    fixed, as in DyLan (``head`` may map to any label); pass ``fixed={"head"}`` to keep
    some labels as they are. Deterministic: the same inputs give the same mapping (which
    of several valid mappings is returned is not otherwise specified). Labels inside
    types other than record types, ptypes and singletons are compared as they are.

    Three stages, cheapest first:

    1. the identity, when ``right``'s labels are all ``left``'s (one plain check);
    2. one greedy pass: each right field (those that bind others first) takes the first
       free left field of its signature whose implied bindings agree with those made so
       far, and the guess is checked;
    3. a constraint-satisfaction search over ``right``'s labels. Each gets a domain: the
       ``left`` labels whose field has the same signature (constructor, basic type name,
       predicate and arity; meets, joins, Top and Bottom on the left are wildcards); a
       field with no dependencies is checked outright. A ptype or manifest field implies
       bindings for the labels it reads (if ``p==red(x)`` goes to ``p'==red(y)`` then
       ``x`` must go to a label whose canonical value is ``y``'s); these are propagated
       to a fixpoint (arc consistency, forward checking after every decision),
       injectivity is enforced when a label is decided and by a bipartite-matching
       (all-different) check at the root (and at every node for up to 24 right labels),
       and the label with the smallest domain is branched on first, its own name tried
       first. Fields whose check the bindings do not capture exactly (nested record
       types, functions, lists...) are verified with the plain checker as soon as what
       they read is decided, so the result is exact whenever the search finishes.

    Complexity: stage 1 is one plain check, ``O(|right|)``; stage 2 is
    ``O(sum of candidates per field)`` plus one check; stage 3 preprocesses in
    ``O(|left| + sum of candidates * arity)``, each propagation round costs
    ``O(sum of domain sizes * arity)`` on bit-mask domains and the matching
    ``O(|right| * edges)``. The number of search nodes is exponential in the worst case
    (the problem contains subgraph isomorphism), so it is capped by ``budget`` nodes
    (the greedy pass counts as one): beyond it a :class:`RelabellingBudgetExceeded` is
    raised (``on_budget="raise"``), or ``None`` is returned (``on_budget="none"``);
    ``budget=None`` searches without a cap. On DyLan-style scenes (objects with a colour
    and a shape) the true cases need no search node at all and the false ones are
    refuted at the root: see ``bench/ttr_subtype.py``.

    Law (``test_subtyping_modulo_relabelling_invariant_under_relabelling``): the answer
    does not change when ``right`` is relabelled one-to-one.

    >>> from ttr.types import *
    >>> scene = RecordType.of(("x1", Singleton(E, Const("o1"))), ("p1", PType("red", (Path.of("x1"),))),
    ...                       ("x2", Singleton(E, Const("o2"))), ("p2", PType("square", (Path.of("x2"),))))
    >>> q = RecordType.of(("y", E), ("c", PType("square", (Path.of("y"),))))
    >>> sorted(find_relabelling(scene, q).items())
    [('c', 'p2'), ('y', 'x2')]
    >>> find_relabelling(scene, RecordType.of(("y", E), ("c", PType("blue", (Path.of("y"),))))) is None
    True
    """
    if on_budget not in ("raise", "none"):
        raise TTRError(f"on_budget must be 'raise' or 'none', not {on_budget!r}")
    search = _Search(left, right, frozenset(fixed), budget)
    try:
        return search.run()
    except RelabellingBudgetExceeded:
        if on_budget == "none":
            return None
        raise


_WILD = ("*",)
_MATCH_EVERY_NODE = 24  # up to this many right labels, check all-different at every node


def _signature(t: Type) -> tuple[object, ...]:
    """What a field type must share with its counterpart (a necessary condition)."""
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
            return _signature(base)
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
            return _WILD
        case _:
            assert_never(t)


def _heads(t: Type | Term, bound: frozenset[str], out: set[str]) -> None:
    """First labels of paths in ``t`` that are not captured by a nested record type."""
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


class _Search:
    """The pruned, bounded search behind :func:`find_relabelling`."""

    def __init__(
        self, left: RecordType, right: RecordType, fixed: frozenset[str], budget: int | None
    ) -> None:
        self.left, self.right = left, right
        self.budget = budget
        self.nodes = 0
        self.checker = _Checker(left, right)
        self.checker.left.records[()] = left
        self.checker.right.records[()] = right
        self.checker.r2l[()] = ()
        self.fixed = fixed
        lside = self.checker.left
        self.canon: dict[str, CTerm] = {}
        groups: dict[CTerm, set[str]] = {}
        for f in left.fields:
            t = f.type
            if type(t) is Singleton and type(t.value) is Const:
                c: CTerm = ("c", t.value.name)
            elif type(t) is not Singleton:
                c = ("p", (f.label,))
            else:
                c = lside.walk((), (f.label,))
            self.canon[f.label] = c
            groups.setdefault(c, set()).add(f.label)
        self.cls: dict[CTerm, frozenset[str]] = {c: frozenset(g) for c, g in groups.items()}
        self.rlabels = right.labels
        self.deps: dict[str, frozenset[str]] = {}  # filled lazily (see _deps_of)
        self.lindex, self.rindex = left.index, right.index
        self.lorder = {f.label: i for i, f in enumerate(left.fields)}
        self.largs: dict[str, tuple[CTerm, ...]] = {}
        self.verified: dict[tuple[object, ...], bool] = {}
        self.holders: list[tuple[int, ...]] = []

    # --------------------------------------------------------------- field constraints

    def _deps_of(self, label: str) -> frozenset[str]:
        """The right top-level labels that right field ``label`` reads."""
        ds = self.deps.get(label)
        if ds is None:
            t2 = self.rindex[label]
            if type(t2) is BasicType:
                ds = frozenset()
            else:
                heads: set[str] = set()
                _heads(t2, frozenset(), heads)
                ds = frozenset(h for h in heads if h in self.rindex)
            self.deps[label] = ds
        return ds

    def _implications(self, f2: str, l1: str) -> dict[str, CTerm] | None:
        """Bindings ``x -> canonical left term`` that mapping ``f2`` to ``l1`` forces, or
        ``None`` if the two fields cannot match whatever the other labels map to."""
        t2 = self.rindex[f2]
        if not isinstance(t2, (Singleton, PType)):
            return {}
        t1 = self.lindex[l1]
        out: dict[str, CTerm] | None = {}
        if isinstance(t2, Singleton):
            out = self._bind_term(t2.value, self.canon[l1], {})
        elif isinstance(t2, PType):
            base1 = t1.base if isinstance(t1, Singleton) else t1
            if isinstance(base1, PType):
                if base1.pred != t2.pred or len(base1.args) != len(t2.args):
                    out = None
                else:
                    cargs = self.largs.get(l1)
                    if cargs is None:
                        lside = self.checker.left
                        cargs = tuple(lside.canon_term((l1,), a1) for a1 in base1.args)
                        self.largs[l1] = cargs
                    rindex, cls = self.rindex, self.cls
                    for c1, a2 in zip(cargs, t2.args):
                        if type(a2) is Path and len(a2.labels) == 1 and a2.labels[0] in rindex:
                            x = a2.labels[0]  # the common case, inlined
                            if c1 not in cls or out.get(x, c1) != c1:  # type: ignore[union-attr]
                                return None
                            out[x] = c1  # type: ignore[index]
                            continue
                        out = self._bind_term(a2, c1, out)
                        if out is None:
                            break
        return out

    def _bind_term(
        self, a2: Term, c1: CTerm, out: dict[str, CTerm] | None
    ) -> dict[str, CTerm] | None:
        if out is None:
            return None
        match a2:
            case Const(name):
                return out if c1 == ("c", name) else None
            case Path(labels):
                if len(labels) == 1 and labels[0] in self.right.index:
                    x = labels[0]
                    if x in out and out[x] != c1:
                        return None
                    if c1 not in self.cls:
                        return None
                    out[x] = c1
                return out
            case Apply(functor, args):
                if c1[0] == "a":
                    if c1[1] != functor or len(c1[2]) != len(args):  # type: ignore[arg-type]
                        return None
                    for s, c in zip(args, c1[2]):  # type: ignore[call-overload]
                        out = self._bind_term(s, c, out)
                        if out is None:
                            return None
                    return out
                return None
            case _:
                assert_never(a2)

    def _verify_closed(self, f2: str, l1: str) -> bool:
        """The plain check of a right field that reads no other right label, shared by
        all left fields of the same type (and, for a manifest field, canonical value)."""
        t2 = self.right.index[f2]
        t1 = self.left.index[l1]
        if isinstance(t2, BasicType) and _signature(t1) == ("b", t2.name):
            return True  # a basic type, or a singleton over it
        key = ("closed", t2, t1, self.canon[l1] if isinstance(t2, Singleton) else None)
        hit = self.verified.get(key)
        if hit is None:
            hit = self._verify({f2: l1}, f2)
            self.verified[key] = hit
        return hit

    def _verify(self, sigma: Mapping[str, str], f2: str) -> bool:
        """The plain check of right field ``f2`` under the (partial) relabelling."""
        ds = self._deps_of(f2)
        key = (f2,) + tuple(sorted((x, sigma[x]) for x in ds | {f2}))
        hit = self.verified.get(key)
        if hit is not None:
            return hit
        ch = self.checker
        ch.sigma = sigma
        l1 = sigma[f2]
        ok = ch.field((), l1, self.left.index[l1], (), f2, self.right.index[f2])
        self.verified[key] = ok
        return ok

    # ------------------------------------------------------------------------- search
    #
    # Domains are bit masks over the left labels (bit i: ``self.llabels[i]``), one per
    # right label (index j: ``self.rlabels[j]``); a node copies the list of masks only.

    def run(self) -> Mapping[str, str] | None:
        left, right = self.left, self.right
        if len(right.fields) > len(left.fields):
            return None
        # identity first: the common, cheap case
        if all(label in left.index for label in right.labels):
            self.checker.sigma = None
            if self.checker.records(left, (), right, ()):
                return {label: label for label in right.labels}
        by_sig: dict[tuple[object, ...], list[str]] = {}
        wild: list[str] = []
        for f in left.fields:
            sig = _signature(f.type)
            if sig == _WILD:
                wild.append(f.label)
            else:
                by_sig.setdefault(sig, []).append(f.label)
        guess = self._greedy(by_sig, wild)
        if guess is not None:
            return guess
        self.llabels = left.labels
        # per right index: candidates whose check the implied bindings capture exactly
        self.exact: dict[int, int] = {}
        lpos = {label: i for i, label in enumerate(self.llabels)}
        rpos = {label: j for j, label in enumerate(self.rlabels)}
        self.clsmask = {c: _mask(lpos[x] for x in members) for c, members in self.cls.items()}
        domains: list[int] = []
        # per right label: for each candidate bit, the (right index, mask) pairs it forces
        self.imp: list[dict[int, tuple[tuple[int, int], ...]]] = []
        # per right label: the right labels every candidate constrains
        self.always: list[tuple[int, ...]] = []
        shared: dict[tuple[object, ...], dict[int, tuple[tuple[int, int], ...]]] = {}
        for f in right.fields:
            if f.label in self.fixed:
                cands = [f.label] if f.label in left.index else []
            else:
                sig = _signature(f.type)
                if isinstance(f.type, BasicType) and not wild:
                    # every left field of this signature is a basic type or a singleton
                    # over it: all are below; one candidate table serves all such fields
                    imps0 = shared.get(sig)
                    if imps0 is None:
                        imps0 = dict.fromkeys((lpos[x] for x in by_sig.get(sig, ())), ())
                        shared[sig] = imps0
                    if not imps0:
                        return None
                    self.exact[len(domains)] = _mask(imps0)
                    domains.append(self.exact[len(domains)])
                    self.imp.append(imps0)
                    self.always.append(())
                    continue
                cands = list(left.labels) if sig == _WILD else by_sig.get(sig, []) + wild
            deps = self._deps_of(f.label)
            closed = not deps or deps == {f.label}
            imps: dict[int, tuple[tuple[int, int], ...]] = {}
            exact = 0
            right_simple = _captured_right(f.type)
            clsmask = self.clsmask
            for l1 in cands:
                implied = self._implications(f.label, l1)
                if implied is None or (closed and not self._verify_closed(f.label, l1)):
                    continue
                i = lpos[l1]
                if f.label in implied:
                    imps[i] = tuple(
                        (rpos[x], clsmask[c]) for x, c in implied.items() if x != f.label
                    )
                else:
                    imps[i] = tuple((rpos[x], clsmask[c]) for x, c in implied.items())
                    if right_simple and _captured_left(f.type, left.index[l1]):
                        exact |= 1 << i
            if not imps:
                return None
            self.exact[len(domains)] = exact
            domains.append(_mask(imps))
            self.imp.append(imps)
            common: set[int] | None = None
            for pairs in imps.values():
                xs = {x for x, _ in pairs}
                common = xs if common is None else common & xs
            self.always.append(tuple(sorted(common or ())))
        # fields that read label x (to requeue when x's domain changes)
        self.readers: dict[str, list[str]] = {x: [] for x in self.rlabels}
        for label in self.rlabels:
            for x in self._deps_of(label):
                self.readers[x].append(label)
        self.rdeps = [tuple(sorted(rpos[x] for x in self.deps[label])) for label in self.rlabels]
        self.rreaders = [
            tuple(sorted(rpos[g] for g in self.readers[label])) for label in self.rlabels
        ]
        self.holders = [tuple(range(len(self.rlabels)))] * len(self.llabels)
        return self._search(domains, list(range(len(self.rlabels))))

    def _greedy(
        self, by_sig: Mapping[tuple[object, ...], list[str]], wild: list[str]
    ) -> Mapping[str, str] | None:
        """One cheap pass before the search: give each right field the first free left
        field of its signature that agrees with the bindings made so far (fields that
        bind others first), then check the guess with the plain checker. Counts as one
        search node."""
        self._tick()
        sigma: dict[str, str] = {}
        used: set[str] = set()
        settled: set[str] = set()
        lorder = self.lorder
        order = sorted(self.right.fields, key=lambda f: not isinstance(f.type, (PType, Singleton)))
        for f in order:
            if f.label in sigma:
                continue
            if f.label in self.fixed:
                cands = [f.label]
            else:
                sig = _signature(f.type)
                cands = by_sig.get(sig, []) + wild
                own = self.lindex.get(f.label)
                if own is not None and _signature(own) == sig:
                    cands = [f.label, *cands]
            for l1 in cands:
                if l1 in used:
                    continue
                implied = self._implications(f.label, l1)
                if implied is None:
                    continue
                tentative: dict[str, str] = {}
                taken: set[str] = {l1}
                ok = True
                for x, c in implied.items():
                    have = sigma.get(x, tentative.get(x))
                    if have is not None:
                        if self.canon[have] != c:
                            ok = False
                            break
                        continue
                    members = self.cls.get(c, frozenset())
                    if x == f.label:
                        if l1 not in members:
                            ok = False
                            break
                        continue
                    free = [m for m in members if m not in used and m not in taken]
                    if x in self.fixed:
                        free = [x] if x in free else []
                    if not free:
                        ok = False
                        break
                    pick = x if x in free else min(free, key=lorder.__getitem__)
                    tentative[x] = pick
                    taken.add(pick)
                if not ok:
                    continue
                sigma[f.label] = l1
                used.add(l1)
                if l1 not in wild and (
                    isinstance(f.type, BasicType)
                    or (_captured_right(f.type) and _captured_left(f.type, self.lindex[l1]))
                ):
                    settled.add(f.label)  # its check is what the bindings just enforced
                for x, pick in tentative.items():
                    sigma[x] = pick
                    used.add(pick)
                break
            else:
                return None
        rindex, lindex = self.rindex, self.lindex
        for label in self.rlabels:
            if label in settled:
                continue
            t2, t1 = rindex[label], lindex[sigma[label]]
            if (
                type(t2) is BasicType
                and sigma[label] not in wild
                and _signature(t1) == ("b", t2.name)
            ):
                continue
            if not self._verify(sigma, label):
                return None
        return sigma

    def _tick(self) -> None:
        self.nodes += 1
        if self.budget is not None and self.nodes > self.budget:
            raise RelabellingBudgetExceeded(
                f"relabelling search exceeded its budget of {self.budget} nodes "
                f"({len(self.right.fields)} fields against {len(self.left.fields)})"
            )

    def _sigma_of(self, domains: list[int], js: Iterable[int]) -> dict[str, str]:
        return {self.rlabels[j]: self.llabels[domains[j].bit_length() - 1] for j in js}

    def _propagate(self, domains: list[int], queue: list[int]) -> bool:
        """Arc consistency between fields and the labels they read, and injectivity of
        decided labels, to a fixpoint. False when some domain empties."""
        pending = set(queue)
        imp, always, rdeps, rreaders = self.imp, self.always, self.rdeps, self.rreaders

        def touch(j: int) -> None:
            if j not in pending:
                pending.add(j)
                queue.append(j)

        while queue:
            f = queue.pop()
            pending.discard(f)
            dom = domains[f]
            if dom & (dom - 1) == 0:  # decided: no other right label may take this one
                for u in self.holders[dom.bit_length() - 1]:
                    if u != f and domains[u] & dom:
                        left_over = domains[u] & ~dom
                        if not left_over:
                            return False
                        domains[u] = left_over
                        touch(u)
                        if left_over & (left_over - 1) == 0:
                            # newly decided: what reads it can now be narrowed
                            for g in rreaders[u]:
                                touch(g)
            if not rdeps[f]:
                continue
            # prune candidates of f without support in the domains of what f reads
            keep = 0
            support = dict.fromkeys(always[f], 0)
            imps = imp[f]
            m = dom
            while m:
                low = m & -m
                m ^= low
                pairs = imps[low.bit_length() - 1]
                if all(mask & domains[x] for x, mask in pairs):
                    keep |= low
                    for x, mask in pairs:
                        if x in support:
                            support[x] |= mask
            if not keep:
                return False
            if keep != dom:
                domains[f] = keep
                touch(f)
                for g in rreaders[f]:
                    touch(g)
            for x, sup in support.items():
                new = domains[x] & sup
                if new != domains[x]:
                    if not new:
                        return False
                    domains[x] = new
                    touch(x)
                    for g in rreaders[x]:
                        touch(g)
            # verify a field once its own label and what it reads are all decided
            keep = domains[f]
            if (
                keep & (keep - 1) == 0
                and not keep & self.exact[f]
                and all(domains[x] & (domains[x] - 1) == 0 for x in rdeps[f])
            ):
                label = self.rlabels[f]
                if not self._verify(self._sigma_of(domains, rdeps[f] + (f,)), label):
                    return False
        return True

    def _matching_ok(self, domains: list[int]) -> bool:
        """All-different: can every right label get a distinct left label from its domain?"""
        owner: dict[int, int] = {}

        def augment(u: int, seen: int) -> tuple[bool, int]:
            m = domains[u] & ~seen
            while m:
                low = m & -m
                m ^= low
                seen |= low
                w = owner.get(low)
                if w is None:
                    owner[low] = u
                    return True, seen
                ok, seen = augment(w, seen)
                if ok:
                    owner[low] = u
                    return True, seen
            return False, seen

        for u in sorted(range(len(domains)), key=lambda j: domains[j].bit_count()):
            if not augment(u, 0)[0]:
                return False
        return True

    def _search(
        self, domains: list[int], queue: list[int], root: bool = True
    ) -> Mapping[str, str] | None:
        self._tick()
        if not self._propagate(domains, queue):
            return None
        if (root or len(domains) <= _MATCH_EVERY_NODE) and not self._matching_ok(domains):
            return None
        if root:
            # which right labels may still take each left label (for injectivity)
            holders: list[list[int]] = [[] for _ in self.llabels]
            for j, dom in enumerate(domains):
                m = dom
                while m:
                    low = m & -m
                    m ^= low
                    holders[low.bit_length() - 1].append(j)
            self.holders = [tuple(h) for h in holders]
        best, best_size = -1, 0
        for j, dom in enumerate(domains):
            size = dom.bit_count()
            if size > 1 and (best < 0 or size < best_size):
                best, best_size = j, size
                if size == 2:
                    break
        if best < 0:
            # a complete assignment: the bindings already decide the exactly captured
            # fields; check the others as the plain checker does
            sigma = self._sigma_of(domains, range(len(domains)))
            for j, dom in enumerate(domains):
                if not dom & self.exact[j] and not self._verify(sigma, self.rlabels[j]):
                    return None
            return sigma
        var = best
        dom = domains[var]
        own = self.llabels.index(self.rlabels[var]) if self.rlabels[var] in self.left.index else -1
        bits = []
        m = dom
        while m:
            low = m & -m
            m ^= low
            bits.append(low)
        if own >= 0 and dom >> own & 1:
            bits.remove(1 << own)
            bits.insert(0, 1 << own)
        for low in bits:
            trial = list(domains)
            trial[var] = low
            found = self._search(trial, [var, *self.rreaders[var]], root=False)
            if found is not None:
                return found
        return None


def _simple_term(term: Term) -> bool:
    return isinstance(term, Const) or (isinstance(term, Path) and len(term.labels) == 1)


def _captured_right(t2: Type) -> bool:
    """Is right field type ``t2`` one whose check :meth:`_Search._implications` captures
    exactly, given a left field of the same kind (see :func:`_captured_left`)?"""
    if isinstance(t2, PType):
        return all(_simple_term(a) for a in t2.args)
    if isinstance(t2, Singleton):
        return isinstance(t2.base, BasicType) and _simple_term(t2.value)
    return False


def _captured_left(t2: Type, t1: Type) -> bool:
    if isinstance(t2, PType):
        return isinstance(t1, PType)
    return _signature(t1)[0] == "b"


def _mask(bits: Iterable[int]) -> int:
    out = 0
    for i in bits:
        out |= 1 << i
    return out
