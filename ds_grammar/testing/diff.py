"""A field-level difference between an expected record type and the one a parse gave,
up to relabelling: which expected fields are missing, which fields are extra, and which
correspond but differ.

:func:`field_diff` first lines the labels of the two up (a one-to-one map from the
expected labels to the actual ones): greedily, the fields that correspond without doubt
first (a field matching exactly one field of the other side, its label arguments mapped
along), then the others in order. Fields whose labels are lined up but whose types differ
are *different*; fields left over are paired as different when they say the same kind
of thing (two manifest values of one basic type, two ptypes of one predicate), and are
otherwise *missing* (expected only) or *extra* (actual only).

Laws (Hypothesis tests of the same names in tests/ds_grammar/testing/test_diff.py):

- ``diff_of_relabelled_is_empty``: a record type and any one-to-one relabelling of it
  have no difference;
- ``diff_of_a_widening_lists_the_extra_fields``: with fields added to the actual side
  (new labels, nothing else changed), those fields, and only those, are extra.

>>> from ttr.parse import parse
>>> d = field_diff(parse("[x==this : e|y==red : e|p==color(y) : t]"),
...                parse("[a==this : e|b==blue : e|q==color(b) : t|r==shape(b) : t]"))
>>> for line in d.lines(): print(line)
different  y==red : e  (got b==blue : e)
extra      r==shape(b) : t
>>> field_diff(parse("[x : e|p==red(x) : t]"), parse("[y : e|q==red(y) : t]")).empty
True
"""

from __future__ import annotations

from collections.abc import Mapping

import attrs

from ttr.printing import to_dylan
from ttr.types import Apply, Const, Field, Path, PType, RecordType, Singleton, Term, Type

__all__ = ["FieldDiff", "field_diff"]


@attrs.frozen
class FieldDiff:
    """The fields an expected record type has and the actual one lacks (``missing``), the
    actual one's fields with no counterpart (``extra``), and corresponding fields whose
    types differ (``different``: expected, actual); ``mapping`` lines expected labels up
    with actual ones."""

    missing: tuple[Field, ...]
    extra: tuple[Field, ...]
    different: tuple[tuple[Field, Field], ...]
    mapping: Mapping[str, str] = attrs.field(factory=dict, eq=False)

    @property
    def empty(self) -> bool:
        return not (self.missing or self.extra or self.different)

    def lines(self) -> list[str]:
        """One line per difference: ``missing``, ``extra`` or ``different``, then the field."""
        out = [f"missing    {to_dylan(f)}" for f in self.missing]
        out += [f"different  {to_dylan(a)}  (got {to_dylan(b)})" for a, b in self.different]
        out += [f"extra      {to_dylan(f)}" for f in self.extra]
        return out


def field_diff(expected: RecordType, actual: RecordType) -> FieldDiff:
    """The difference between ``expected`` and ``actual``, their labels lined up."""
    sigma = _align(expected, actual)
    theirs = {f.label: f for f in actual.fields}
    missing: list[Field] = []
    different: list[tuple[Field, Field]] = []
    used: set[str] = set()
    for f in expected.fields:
        g = theirs.get(sigma.get(f.label, ""))
        if g is None:
            missing.append(f)
            continue
        used.add(g.label)
        if not _match(f.type, g.type, dict(sigma), set(sigma.values()), expected, actual):
            different.append((f, g))
    extra = [g for g in actual.fields if g.label not in used]
    for f in list(missing):
        scored = [(_kinship(f, g, sigma, expected, actual), -i, g) for i, g in enumerate(extra)]
        best = max(scored, key=lambda s: s[:2], default=None)
        if best is not None and best[0] > 0:
            missing.remove(f)
            extra.remove(best[2])
            different.append((f, best[2]))
    return FieldDiff(tuple(missing), tuple(extra), tuple(different), sigma)


# ------------------------------------------------------------------ lining labels up


def _align(expected: RecordType, actual: RecordType) -> dict[str, str]:
    sigma: dict[str, str] = {}
    while True:
        options = []
        for f in expected.fields:
            if f.label in sigma:
                continue
            found = []
            for g in actual.fields:
                if g.label in sigma.values():
                    continue
                trial = dict(sigma)
                trial[f.label] = g.label
                if _match(f.type, g.type, trial, set(trial.values()), expected, actual):
                    found.append(trial)
            if found:
                options.append(found)
        if not options:
            return sigma
        unique = [o for o in options if len(o) == 1]
        chosen = unique or options[:1]
        sigma = min(chosen[0], key=len)


def _match(a: Type, b: Type, sigma: dict[str, str], taken: set[str],
           expected: RecordType, actual: RecordType, inner: frozenset[str] = frozenset()
           ) -> bool:
    """Do ``a`` and ``b`` agree with ``sigma`` extended (in place) by the label pairs their
    paths need? (``inner``: the labels of the nested record types around them, which
    are not renamed.)"""
    match a, b:
        case Singleton(ba, va), Singleton(bb, vb):
            return (_match(ba, bb, sigma, taken, expected, actual, inner)
                    and _term(va, vb, sigma, taken, expected, actual, inner))
        case PType(pa, aa), PType(pb, ab):
            return pa == pb and len(aa) == len(ab) and all(
                _term(x, y, sigma, taken, expected, actual, inner) for x, y in zip(aa, ab))
        case RecordType(), RecordType():
            if set(a.labels) != set(b.labels):
                return False
            scope = inner | set(a.labels)
            return all(_match(f.type, b.index[f.label], sigma, taken, expected, actual, scope)
                       for f in a.fields)
        case _:
            return a == b


def _term(x: Term, y: Term, sigma: dict[str, str], taken: set[str],
          expected: RecordType, actual: RecordType, inner: frozenset[str] = frozenset()
          ) -> bool:
    match x, y:
        case Path(lx), Path(ly):
            if lx[1:] != ly[1:]:
                return False
            head, other = lx[0], ly[0]
            if head in inner or other in inner:
                return head == other
            if head in sigma:
                return sigma[head] == other
            if head in expected and other in actual and other not in taken:
                sigma[head] = other
                taken.add(other)
                return True
            return head == other and head not in expected and other not in actual
        case Const(), Const():
            return x == y
        case Apply(fx, ax), Apply(fy, ay):
            return fx == fy and len(ax) == len(ay) and all(
                _term(s, t, sigma, taken, expected, actual, inner) for s, t in zip(ax, ay))
        case _:
            return False


def _kinship(f: Field, g: Field, sigma: dict[str, str], expected: RecordType,
             actual: RecordType) -> int:
    """How surely two left-over fields say the same kind of thing (0: not at all): a
    manifest value of one basic type or a ptype of one predicate (2, 3 with the label
    lined up), a ptype of the same arguments (1)."""
    same_label = 1 if sigma.get(f.label, f.label) == g.label else 0
    match f.type, g.type:
        case Singleton(ba, _), Singleton(bb, _):
            return 2 + same_label if ba == bb else 0
        case (Singleton(base, _), other) | (other, Singleton(base, _)) if base == other:
            return 2 + same_label
        case PType(pa, aa), PType(pb, ab):
            if pa == pb:
                return 2 + same_label
            taken = set(sigma.values())
            trial = dict(sigma)
            same_args = len(aa) == len(ab) and all(
                _term(x, y, trial, taken, expected, actual) for x, y in zip(aa, ab))
            return 1 if same_args else 0
        case a, b:
            return 2 + same_label if type(a) is type(b) else 0
