"""DyLan's asymmetric merge ``s ++ t``: the right side wins on shared labels.

(The symmetric merge is the normalised meet, :func:`ttr.meet.symmetric_merge`; merge nodes
left in a type are evaluated by :func:`ttr.substitute.evaluate_merges`.)

>>> from ttr.types import *
>>> s = RecordType.of(("x", E), ("head", Singleton(E, Path.of("x"))))
>>> t = RecordType.of(("x", Singleton(E, Const("john"))), ("p", PType("man", (Path.of("x"),))))
>>> print(merge(s, t))
[head==x : e|x==john : e|p==man(x) : t]
"""

from __future__ import annotations

from ttr.canonical import Canonicaliser, CTerm, Key
from ttr.capture import capturing_labels, keep_references, shared_records
from ttr.relabel import FreshLabels, names, prefix_of, relabel_nested
from ttr.types import (
    BOTTOM,
    Bottom,
    Field,
    MergeType,
    RecordType,
    Top,
    Type,
)

__all__ = ["merge"]


def merge(s: Type, t: Type) -> Type:
    """DyLan's asymmetric merge ``s ++ t``: the right side wins on shared labels.

    For record types: ``s``'s fields whose labels ``t`` lacks, in order, then ``t``'s
    fields; a label both have gets ``t``'s type, except that two record types under one
    label are merged recursively (as DyLan does). ``Bottom`` absorbs; ``Top`` and ``[]``
    are neutral. When a side is not a record type (a variable, a lambda still to be
    applied) the merge stays unevaluated as a ``MergeType``.

    Nested record types are merged without capture. A path in ``t``'s nested record type
    that reads a label of an enclosing one would, after merging, be read by a label that
    only ``s``'s nested record type has: that label of ``s`` is renamed apart first (with
    every path to it). A field of ``s``'s nested record type that reads an enclosing label
    ``t``'s nested record type defines gets the label's value when it is ground (a
    constant, through manifest fields), and is dropped otherwise (what it said cannot be
    said inside the merged record type). At the top level, ``t``'s fields may read ``s``'s
    labels and the other way round: that is what ``++`` is for.

    Laws (tests of the same name in ``tests/ttr/test_merge.py``):

    - asymmetric merge right side wins: every field of ``t`` is, in ``merge(s, t)``,
      exactly ``t``'s (or, for two record types, their merge), so ``merge(s, t) <= t``;
      a label only ``s`` has keeps ``s``'s type;
    - merge with the empty record type is the identity on either side.

    >>> from ttr.parse import parse
    >>> from ttr.types import RecordType, Var
    >>> print(merge(parse("[x : e]"), parse("[x==john : e]")))
    [x==john : e]
    >>> merge(Var("R"), RecordType.EMPTY)
    MergeType(left=Var(name='R'), right=RecordType(fields=()))
    >>> print(merge(parse("[p : [z : e]|z : e]"), parse("[z : e|p : [x==z : e]]")))
    [z : e|p : [z1 : e|x==z : e]]
    """
    if isinstance(s, Bottom) or isinstance(t, Bottom):
        return BOTTOM
    if isinstance(s, Top):
        return t
    if isinstance(t, Top):
        return s
    if isinstance(s, RecordType) and isinstance(t, RecordType):
        return _records(_apart(s, t), t)
    return MergeType(s, t)


def _records(s: RecordType, t: RecordType) -> RecordType:
    sindex = s.index
    out = [f for f in s.fields if f.label not in t.index]
    for f in t.fields:
        old = sindex.get(f.label)
        if isinstance(old, RecordType) and isinstance(f.type, RecordType):
            out.append(Field(f.label, _records(old, f.type)))
        else:
            out.append(f)
    return RecordType(tuple(out))


def _apart(s: RecordType, t: RecordType) -> RecordType:
    """``s`` made safe to merge recursively with ``t`` (see :func:`merge`)."""
    shared = shared_records(s, t)
    if not shared:
        return s
    pool = FreshLabels.avoiding(names(s) | names(t))
    renamed: Type = s
    for pos, a, b in shared:  # outermost first; shared labels are never renamed
        mapping: dict[str, str] = {}
        for label in sorted(capturing_labels(a, b)):
            mapping[label], pool = pool.fresh(prefix_of(label))
        renamed = relabel_nested(renamed, pos, mapping)
    assert isinstance(renamed, RecordType)
    merged = Canonicaliser.of(_records(renamed, t))

    def value_of(scope: Key, head: str, _: Canonicaliser) -> CTerm:
        # the label's value in the merged record type, where the right side wins
        return merged.walk(scope, (head,))

    for pos, _, _ in shared:
        merged.records[pos] = _record_at(merged.records[()], pos)
    return keep_references(renamed, t, value_of)


def _record_at(rt: RecordType, pos: Key) -> RecordType:
    for label in pos:
        inner = rt.index[label]
        assert isinstance(inner, RecordType)
        rt = inner
    return rt
