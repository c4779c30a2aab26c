"""Flattening nested record types into one level, rewriting the dependent paths.

The field ``y`` of a nested field ``r : [y : e|...]`` becomes the top-level field ``r_y``
(labels joined by ``sep``, ``"_"`` by default; DyLan has no flattening of its own, and a
dot would read as a path), and every path that reaches it (``r.y`` outside, ``y`` inside
``r``) becomes ``r_y``. A generated label that is already taken gets the least numeric
suffix that makes it free (``r_y1``). Empty nested record types (``r : []``) are kept as
they are, so that a record still needs a record under ``r``.

>>> from ttr.types import *
>>> rt = RecordType.of(("x", E), ("r", RecordType.of(("y", E), ("p", PType("near", (Path.of("x"), Path.of("y")))))),
...                    ("q", PType("red", (Path.of("r.y"),))))
>>> print(flatten(rt))
[x : e|r_y : e|r_p==near(x, r_y) : t|q==red(r_y) : t]
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeAlias

import attrs

from ttr._rewrite import Rewrite
from ttr.records import MISSING, Record
from ttr.types import (
    Field,
    Path,
    RecordType,
    Term,
    Type,
)

__all__ = ["flatten", "flatten_paths", "flatten_record"]

_Key: TypeAlias = tuple[str, ...]


class _Whole(Exception):
    """A path reads the nested record at ``key`` as a whole: that record must stay."""

    def __init__(self, key: _Key) -> None:
        self.key = key


def _flattens(t: Type, key: _Key, keep: frozenset[_Key]) -> bool:
    return isinstance(t, RecordType) and len(t) > 0 and key not in keep


def _leaves(rt: RecordType, prefix: _Key, keep: frozenset[_Key], out: list[_Key]) -> None:
    for f in rt.fields:
        key = prefix + (f.label,)
        if _flattens(f.type, key, keep):
            assert isinstance(f.type, RecordType)
            _leaves(f.type, key, keep, out)
        else:
            out.append(key)


def flatten_paths(rt: RecordType, sep: str = "_") -> dict[_Key, str]:
    """Where each leaf field of ``rt`` goes: its label path -> its label in :func:`flatten`.

    Top-level leaves keep their labels; nested ones get ``sep``-joined labels, made unique.
    A nested record that some path reads as a whole is a leaf (it is kept as it is).

    >>> from ttr.types import *
    >>> flatten_paths(RecordType.of(("r_y", E), ("r", RecordType.of(("y", E)))))
    {('r_y',): 'r_y', ('r', 'y'): 'r_y1'}
    """
    return _plan(rt, sep)[0]


def _plan(rt: RecordType, sep: str) -> tuple[dict[_Key, str], list[Field]]:
    keep: frozenset[_Key] = frozenset()
    while True:
        paths = _paths(rt, sep, keep)
        out: list[Field] = []
        try:
            _Flattener(paths, keep).fields(rt, (), (), out)
        except _Whole as whole:
            keep |= {whole.key}
            continue
        return paths, out


def _paths(rt: RecordType, sep: str, keep: frozenset[_Key]) -> dict[_Key, str]:
    keys: list[_Key] = []
    _leaves(rt, (), keep, keys)
    out: dict[_Key, str] = {}
    taken = {k[0] for k in keys if len(k) == 1}
    for k in keys:
        if len(k) == 1:
            out[k] = k[0]
            continue
        candidate = sep.join(k)
        label, i = candidate, 0
        while label in taken:
            i += 1
            label = f"{candidate}{i}"
        taken.add(label)
        out[k] = label
    return out


@attrs.frozen
class _Scope:
    """A record type in scope: its labels, and (if it is being flattened) its path."""

    rt: RecordType
    prefix: _Key | None


@attrs.frozen
class _Lam:
    var: str


class _Flattener(Rewrite["tuple[_Scope | _Lam, ...]"]):
    """Rewrites the paths of the flattened fields (the rest of the traversal is
    :class:`~ttr._rewrite.Rewrite`'s)."""

    def __init__(self, paths: Mapping[_Key, str], keep: frozenset[_Key]) -> None:
        self.paths = paths
        self.keep = keep

    def path(self, labels: _Key, scopes: tuple[_Scope | _Lam, ...]) -> _Key:
        head = labels[0]
        for s in reversed(scopes):
            if isinstance(s, _Lam):
                if s.var == head:
                    return labels
                continue
            if head in s.rt:
                if s.prefix is None:
                    return labels
                full = s.prefix + labels
                for n in range(len(s.prefix) + 1, len(full) + 1):
                    label = self.paths.get(full[:n])
                    if label is not None:
                        return (label,) + full[n:]
                if any(k[: len(full)] == full for k in self.paths):
                    raise _Whole(full)
                return labels  # a label path that leads nowhere stays as written
        return labels

    def rewrite_path(self, term: Path, scopes: tuple[_Scope | _Lam, ...]) -> Term:
        new = self.path(term.labels, scopes)
        return term if new == term.labels else Path(new)

    def inside_record(
        self, t: RecordType, scopes: tuple[_Scope | _Lam, ...]
    ) -> tuple[_Scope | _Lam, ...]:
        return scopes + (_Scope(t, None),)

    def inside_lambda(
        self, var: str, scopes: tuple[_Scope | _Lam, ...]
    ) -> tuple[_Scope | _Lam, ...]:
        return scopes + (_Lam(var),)

    def fields(
        self, rt: RecordType, prefix: _Key, scopes: tuple[_Scope | _Lam, ...], out: list[Field]
    ) -> None:
        inner = scopes + (_Scope(rt, prefix),)
        for f in rt.fields:
            key = prefix + (f.label,)
            if _flattens(f.type, key, self.keep):
                assert isinstance(f.type, RecordType)
                self.fields(f.type, key, inner, out)
            else:
                out.append(Field(self.paths[key], self.type(f.type, inner)))


def flatten(rt: RecordType, sep: str = "_") -> RecordType:
    """``rt`` with its nested record-type fields spliced in at the top level.

    Only fields whose type *is* a (non-empty) record type are flattened, recursively;
    record types inside other types (a meet, a lambda, a singleton) stay, with their paths
    rewritten. Lambda-bound paths are untouched. A nested record that a path reads as a
    whole (``head==r : e`` for ``r : [x : e]``) is kept as a record-type field, since
    flattening would leave that path nothing to point to; paths into it stay paths into it.

    Laws:

    - ``flatten_preserves_witnesses``: ``of_type(r, rt, m) == of_type(flatten_record(r, rt),
      flatten(rt), m)``;
    - ``flatten_is_flat``: a field of ``flatten(rt)`` has a non-empty record type only if a
      path of the result reads it as a whole;
    - ``flatten_is_idempotent``: ``flatten(flatten(rt)) == flatten(rt)``.

    >>> from ttr.types import *
    >>> print(flatten(RecordType.of(("r", RecordType.of(("s", RecordType.of(("z", E), ("h", Singleton(E, Path.of("z"))))),)))))
    [r_s_z : e|r_s_h==r_s_z : e]
    """
    return RecordType(tuple(_plan(rt, sep)[1]))


def flatten_record(record: Record, rt: RecordType, sep: str = "_") -> Record:
    """The record :func:`flatten` ``(rt)`` expects for ``record``: the value at each leaf
    path of ``rt`` under its flattened label (fields ``rt`` does not mention are dropped,
    missing ones stay missing).

    >>> from ttr.types import *
    >>> str(flatten_record(Record.of(x="o1", r=Record.of(y="o2"), z="o3"), RecordType.of(("x", E), ("r", RecordType.of(("y", E))))))
    '[x=o1|r_y=o2]'
    """
    pairs = []
    for key, label in _plan(rt, sep)[0].items():
        value = record.at(key)
        if value is not MISSING:
            pairs.append((label, value))
    return Record(tuple(pairs))
