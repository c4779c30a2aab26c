"""Alpha-equivalence: equality of types up to a consistent one-to-one renaming of labels.

>>> from ttr.parse import parse
>>> alpha_equivalent(parse("[x : e|p==red(x) : t]"), parse("[y : e|q==red(y) : t]"))
True
>>> alpha_equivalent(parse("[x : e|p==red(x) : t]"), parse("[y : e|q==blue(y) : t]"))
False

Both types are compiled to an intermediate form in which every field label is a binder
id, every path component that refers to a field is that binder's id, and lambda variables
are de Bruijn indices. Binders of both sides are then coloured by iterated refinement
(Weisfeiler-Leman colour refinement: a binder's colour summarises its field type with
the colours of what it reads, its parent, and who reads it). Differing colour histograms
prove non-equivalence; otherwise a bijection respecting colours is built by
individualisation-refinement (pick an ambiguous colour class, pair one binder of a with
each candidate of b in turn, refine again) and verified exactly.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeAlias, assert_never

import attrs

from ttr.errors import TTRError
from ttr.relabel import DEFAULT_FIXED
from ttr.types import (
    Application,
    Apply,
    BasicType,
    Bottom,
    Const,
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

__all__ = ["ALPHA_SEARCH_BUDGET", "alpha_equivalent"]

ALPHA_SEARCH_BUDGET = 100_000
"""Individualisation steps :func:`alpha_equivalent` may take before it gives up."""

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


class _Compiler:
    """Compiles one type: labels become binder ids (from ``c``'s offset), lambda variables
    de Bruijn indices, paths sequences of binder ids (``("b", id)``), variable indices
    (``("v", i)``) or plain components (``("s", label)``) where they leave the type."""

    def __init__(self, c: _Compiled) -> None:
        self.c = c
        self.children: dict[int, dict[str, int]] = {}

    def term(self, x: Term, scopes: tuple[_CRec | _CLam, ...], owner: int | None) -> _IR:
        match x:
            case Const(name):
                return ("c", name)
            case Apply(functor, args):
                return ("ap", functor, tuple(self.term(a, scopes, owner) for a in args))
            case Path(labels):
                return ("p", self.path(labels, scopes, owner))
            case _:
                assert_never(x)

    def path(
        self, labels: tuple[str, ...], scopes: tuple[_CRec | _CLam, ...], owner: int | None
    ) -> tuple[object, ...]:
        head = labels[0]
        index = 0
        for s in reversed(scopes):
            if isinstance(s, _CRec):
                if head in s.ids:
                    b = s.ids[head]
                    if owner is not None:
                        self.c.readers[b].append(owner)
                    return (("b", b),) + self.tail(labels[1:], self.children.get(b), owner)
            else:
                if s.var == head:
                    return (("v", index),) + self.tail(labels[1:], s.domain_ids, owner)
                index += 1
        return tuple(("s", comp) for comp in labels)

    def tail(
        self, comps: tuple[str, ...], ids: Mapping[str, int] | None, owner: int | None
    ) -> tuple[object, ...]:
        out: list[object] = []
        for k, comp in enumerate(comps):
            if ids is not None and comp in ids:
                b = ids[comp]
                out.append(("b", b))
                if owner is not None:
                    self.c.readers[b].append(owner)
                ids = self.children.get(b)
            else:
                out.extend(("s", x) for x in comps[k:])
                break
        return tuple(out)

    def record(
        self,
        x: RecordType,
        scopes: tuple[_CRec | _CLam, ...],
        owner: int | None,
        pre: Mapping[str, int] | None,
    ) -> _IR:
        ids = pre if pre is not None else self.c.register(x, owner, self.children)
        inner = scopes + (_CRec(ids),)
        fields = []
        for f in x.fields:
            b = ids[f.label]
            self.c.field_ir[b] = self.typ(f.type, inner, b, self.children.get(b))
            fields.append(b)
        return ("R", tuple(fields))

    def lam(self, x: Lambda, scopes: tuple[_CRec | _CLam, ...], owner: int | None) -> _IR:
        dom_ir: _IR | None = None
        dom_ids: Mapping[str, int] | None = None
        if x.domain is not None:
            dom_ir = self.typ(x.domain, scopes, owner, None)
            if isinstance(x.domain, RecordType):
                bs = dom_ir[1]
                assert isinstance(bs, tuple)
                dom_ids = {self.c.label[b]: b for b in bs}
        return ("L", dom_ir, self.typ(x.body, scopes + (_CLam(x.var, dom_ids),), owner, None))

    def typ(
        self,
        x: Type,
        scopes: tuple[_CRec | _CLam, ...],
        owner: int | None,
        pre: Mapping[str, int] | None,
    ) -> _IR:
        def sub(y: Type) -> _IR:
            return self.typ(y, scopes, owner, None)

        match x:
            case BasicType(name):
                return ("B", name)
            case PType(pred, args):
                return ("P", pred, tuple(self.term(a, scopes, owner) for a in args))
            case Singleton(base, value):
                return ("S", sub(base), self.term(value, scopes, owner))
            case RecordType():
                return self.record(x, scopes, owner, pre)
            case FunctionType(domain, codomain):
                return ("F", sub(domain), sub(codomain))
            case Lambda():
                return self.lam(x, scopes, owner)
            case Var(name):
                index = 0
                for s in reversed(scopes):
                    if isinstance(s, _CLam):
                        if s.var == name:
                            return ("V", index)
                        index += 1
                return ("FV", name)
            case MergeType(left, right):
                return ("M", sub(left), sub(right))
            case Application(functor, argument):
                return ("A", sub(functor), sub(argument))
            case ListType(element):
                return ("Li", sub(element))
            case MeetType(left, right):
                return ("&", sub(left), sub(right))
            case JoinType(left, right):
                return ("|", sub(left), sub(right))
            case Top():
                return ("T",)
            case Bottom():
                return ("Bot",)
            case _:
                assert_never(x)


def _compile(t: Type, offset: int) -> _Compiled:
    """``t`` with labels as binder ids (from ``offset``), lambda variables as indices."""
    c = _Compiled(offset)
    c.root = _Compiler(c).typ(t, (), None, None)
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
    >>> from ttr.relabel import relabel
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
