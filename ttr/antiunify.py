"""Anti-unification: the most specific common supertype of two record types, modulo
relabelling (what two descriptions have in common, whatever their labels).

>>> from ttr.types import *
>>> a = RecordType.of(("x", Singleton(E, Const("o1"))), ("p", PType("red", (Path.of("x"),))),
...                   ("q", PType("square", (Path.of("x"),))))
>>> b = RecordType.of(("y", Singleton(E, Const("o2"))), ("r", PType("square", (Path.of("y"),))),
...                   ("s", PType("blue", (Path.of("y"),))))
>>> print(most_specific_common_supertype(a, b))
[x : e|q==square(x) : t]
"""

from __future__ import annotations

from collections.abc import Mapping

import attrs

from ttr.canonical import Canonicaliser, CTerm, path_heads, signature
from ttr.checker import SubtypeChecker
from ttr.join import join
from ttr.subtype import is_subtype
from ttr.types import (
    Const,
    Field,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Top,
    Type,
)
from ttr.unify import rename_top_labels

__all__ = ["AntiUnification", "anti_unify", "most_specific_common_supertype"]


@attrs.frozen
class AntiUnification:
    """``type`` is above ``left`` as it is (its labels are ``left``'s) and above ``right``
    after renaming its labels by ``right_labels`` (result label -> ``right`` label)."""

    type: RecordType
    right_labels: Mapping[str, str] = attrs.field(eq=False)
    _key: frozenset[tuple[str, str]] = attrs.field(init=False, repr=False)

    def __attrs_post_init__(self) -> None:
        object.__setattr__(self, "_key", frozenset(self.right_labels.items()))


def most_specific_common_supertype(a: RecordType, b: RecordType) -> RecordType:
    """A most specific common supertype of ``a`` and ``b`` up to relabelling (labels
    taken from ``a``); see :func:`anti_unify` for the pairing it is built on.

    Laws (tests of the same name in ``tests/ttr/test_antiunify.py``):

    - anti-unification result is a supertype of both: ``a <= r`` and
      ``is_subtype(b, r, relabel=True)``;
    - deterministic: the same arguments give the same result;
    - for a subtype ``a <= b`` the result is equivalent to ``b``, and
      ``most_specific_common_supertype(a, a) == a``.

    >>> from ttr.types import *
    >>> a = RecordType.of(("x", Singleton(E, Const("john"))), ("head", Singleton(E, Path.of("x"))))
    >>> print(most_specific_common_supertype(a, RecordType.of(("z", Singleton(E, Const("john"))))))
    [x==john : e]
    """
    return anti_unify(a, b).type


def anti_unify(a: RecordType, b: RecordType) -> AntiUnification:
    """Pair ``a``'s fields with ``b``'s one-to-one and keep what each pair shares.

    The pairing is greedy and deterministic: ``a``'s ptype fields first (in field order),
    each with the first ``b`` field of the same predicate and arity whose arguments agree
    with the pairs made so far (preferring the same label), which pairs the arguments'
    labels too; then ``a``'s other fields, each with the first unpaired ``b`` field of the
    same signature (same label first). A pair keeps a field of the join of the two types;
    fields whose type would read an unpaired label are dropped, and a final check drops
    anything that is not above both sides. Greedy pairing is not guaranteed maximal (the
    optimum is an NP-hard maximum common subgraph), but the result is always a common
    supertype, in ``O(|a| * |b|)`` field comparisons.
    """
    if is_subtype(a, b):
        return _above(b)
    if is_subtype(b, a):
        return _above(a)
    pairing = _Pairing(a, b)
    pairing.ptypes()
    pairing.others()
    return _prune(a, b, pairing.common(), pairing.pairs)


class _Pairing:
    """The one-to-one pairing of ``a``'s fields with ``b``'s that :func:`anti_unify` builds."""

    def __init__(self, a: RecordType, b: RecordType) -> None:
        self.a, self.b = a, b
        self.pairs: dict[str, str] = {}
        self.used: set[str] = set()
        self.aside, self.bside = Canonicaliser.of(a), Canonicaliser.of(b)
        self.border = {label: i for i, label in enumerate(b.labels)}

    def canon_a(self, term: Term) -> CTerm:
        return self.aside.canon_term((), term)

    def canon_b(self, term: Term) -> CTerm:
        return self.bside.canon_term((), term)

    def try_pair(self, la: str, lb: str) -> bool:
        if la in self.pairs:
            return self.pairs[la] == lb
        if lb in self.used:
            return False
        ta, tb = self.a.index.get(la), self.b.index.get(lb)
        if ta is None or tb is None or signature(ta) != signature(tb):
            return False
        self.pairs[la] = lb
        self.used.add(lb)
        return True

    def args_agree(self, pa: PType, pb: PType) -> bool:
        saved = dict(self.pairs)
        for x, y in zip(pa.args, pb.args):
            if isinstance(x, Path) and isinstance(y, Path) and len(x.labels) == len(y.labels) == 1:
                if not self.try_pair(x.labels[0], y.labels[0]):
                    _restore(self.pairs, self.used, saved)
                    return False
            elif self.canon_a(x) != self.canon_b(y):
                _restore(self.pairs, self.used, saved)
                return False
        return True

    def ptypes(self) -> None:
        """``a``'s ptype fields, each with the first ``b`` ptype field that agrees."""
        for fa in self.a.fields:
            if not isinstance(fa.type, PType):
                continue
            pa = fa.type
            cands = [
                f.label
                for f in self.b.fields
                if isinstance(f.type, PType)
                and f.type.pred == pa.pred
                and len(f.type.args) == len(pa.args)
                and f.label not in self.used
            ]
            la = fa.label
            for lb in sorted(cands, key=lambda x: (x != la, self.border[x])):
                pb = self.b.index[lb]
                assert isinstance(pb, PType)
                saved = dict(self.pairs)
                if self.try_pair(fa.label, lb) and self.args_agree(pa, pb):
                    break
                _restore(self.pairs, self.used, saved)

    def others(self) -> None:
        """``a``'s other fields, each with the first unpaired ``b`` field of its signature
        (a manifest field preferring a partner with the same value, then the same label)."""
        for fa in self.a.fields:
            if fa.label in self.pairs:
                continue
            sig = signature(fa.type)
            cands = [
                f.label
                for f in self.b.fields
                if f.label not in self.used and signature(f.type) == sig
            ]
            value = self.canon_a(fa.type.value) if isinstance(fa.type, Singleton) else None

            def rank(
                lb: str, la: str = fa.label, value: CTerm | None = value
            ) -> tuple[int, int, int]:
                tb = self.b.index[lb]
                same = (
                    value is not None
                    and isinstance(tb, Singleton)
                    and self.canon_b(tb.value) == value
                )
                return (not same, lb != la, self.border[lb])

            for lb in sorted(cands, key=rank):
                if self.try_pair(fa.label, lb):
                    break

    def common(self) -> RecordType:
        """What each pair has in common, in ``a``'s labels."""
        fields = []
        for fa in self.a.fields:
            partner = self.pairs.get(fa.label)
            if partner is None:
                continue
            t = _pair_type(
                fa.type,
                self.b.index[partner],
                self.canon_a(Path((fa.label,))),
                self.canon_b(Path((partner,))),
                self.pairs,
            )
            if t is not None and not isinstance(t, Top):
                fields.append(Field(fa.label, t))
        return RecordType(tuple(fields))


def _restore(pairs: dict[str, str], used: set[str], saved: dict[str, str]) -> None:
    pairs.clear()
    pairs.update(saved)
    used.clear()
    used.update(saved.values())


def _above(top: RecordType) -> AntiUnification:
    """One side is below the other: the upper one is the answer, under its own labels."""
    return AntiUnification(top, {label: label for label in top.labels})


def _rename_b(tb: Type, pairs: Mapping[str, str]) -> Type:
    back = {v: k for k, v in pairs.items()}
    return rename_top_labels(RecordType.of(("_", tb)), back).index["_"]


def _pair_type(ta: Type, tb: Type, ca: CTerm, cb: CTerm, pairs: Mapping[str, str]) -> Type | None:
    """What field ``ta`` (of ``a``) and field ``tb`` (of ``b``, read under the pairing)
    have in common, in ``a``'s labels; ``None`` if nothing but Top."""
    tb_in_a = _rename_b(tb, pairs)
    if ta == tb_in_a:
        return ta
    if isinstance(ta, Singleton) or isinstance(tb, Singleton):
        base_a = ta.base if isinstance(ta, Singleton) else ta
        base_b = tb_in_a.base if isinstance(tb_in_a, Singleton) else tb_in_a
        base = _pair_type(base_a, base_b, ca, cb, pairs) if base_a != base_b else base_a
        if base is None:
            return None
        if ca[0] == "c" and ca == cb and isinstance(ta, Singleton):
            return Singleton(base, ta.value if isinstance(ta.value, Const) else Const(ca[1]))  # type: ignore[arg-type]
        return base
    if isinstance(ta, RecordType) and isinstance(tb_in_a, RecordType):
        return join(ta, tb_in_a)
    j = join(ta, tb_in_a)
    return None if isinstance(j, Top) else j


def _prune(
    a: RecordType, b: RecordType, r: RecordType, pairs: Mapping[str, str]
) -> AntiUnification:
    """Drop fields reading unkept labels, then fields not above both sides."""
    fields = list(r.fields)
    while True:
        kept = {f.label for f in fields}
        bad = set()
        for f in fields:
            if path_heads(f.type) & (set(a.labels) - kept):
                bad.add(f.label)
        if not bad:
            cand = RecordType(tuple(fields))
            sigma = {label: pairs[label] for label in kept}
            failing = [
                f.label
                for f in fields
                if not _field_ok(a, cand, f.label) or not _field_ok(b, cand, f.label, sigma)
            ]
            if not failing:
                return AntiUnification(cand, sigma)
            bad = {failing[-1]}
        fields = [f for f in fields if f.label not in bad]


def _field_ok(
    side: RecordType, cand: RecordType, label: str, sigma: Mapping[str, str] | None = None
) -> bool:
    """Is field ``label`` of ``cand`` met by ``side``, reading ``cand``'s top-level labels
    through ``sigma`` (no renaming, so no nested label can capture a path)?"""
    ch = SubtypeChecker.rooted(side, cand)
    ch.sigma = sigma
    target = label if sigma is None else sigma[label]
    t1 = side.index.get(target)
    return t1 is not None and ch.field((), target, t1, (), label, cand.index[label])
