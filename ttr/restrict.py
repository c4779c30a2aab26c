"""Removing fields from a record type, or restricting it to some labels.

A field may depend on the one removed (``p==red(x) : t`` reads ``x``); ``on_dependents``
says what happens to such a field:

- ``"drop"`` (default): it is removed too, transitively; the result is a supertype of the
  original (``rt <= restrict(rt, labels)``) with no dangling paths;
- ``"keep"``: it stays and its paths to the removed field dangle: they become free
  references, read from an enclosing record type (the result is an *open* type);
- ``"error"``: :class:`~ttr.errors.TTRError` names the dependents;
- ``"inline"``: a path to a removed *manifest* field is replaced by the field's value
  (``[x==o1 : e|p==red(x) : t]`` without ``x`` is ``[p==red(o1) : t]``); dependents of
  removed non-manifest fields are dropped as with ``"drop"``.

Only top-level labels are addressed; paths are resolved with their scoping (a nested record
type or a lambda with the same label or variable shadows the top-level field).

>>> from ttr.types import *
>>> rt = RecordType.of(("x", Singleton(E, Const("o1"))), ("head", Singleton(E, Path.of("x"))),
...                    ("p", PType("red", (Path.of("x"),))), ("y", E))
>>> print(remove(rt, {"x"}))
[y : e]
>>> print(remove(rt, {"x"}, on_dependents="inline"))
[head==o1 : e|p==red(o1) : t|y : e]
>>> print(restrict(rt, {"p", "y"}, on_dependents="keep"))
[p==red(x) : t|y : e]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Literal

from ttr._rewrite import Rewrite
from ttr.canonical import path_heads
from ttr.errors import TTRError
from ttr.types import (
    Field,
    Path,
    RecordType,
    Singleton,
    Term,
    Type,
)

__all__ = ["OnDependents", "dependencies", "inline_paths", "remove", "restrict"]

OnDependents = Literal["drop", "keep", "error", "inline"]


def dependencies(rt: RecordType) -> dict[str, frozenset[str]]:
    """Each top-level label -> the top-level labels its field's type reads.

    >>> from ttr.types import *
    >>> rt = RecordType.of(("x", E), ("r", RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),))))),
    ...                    ("q", PType("near", (Path.of("x"), Path.of("r.x")))))
    >>> {k: sorted(v) for k, v in dependencies(rt).items()}
    {'x': [], 'r': [], 'q': ['r', 'x']}
    """
    own = frozenset(rt.labels)
    out: dict[str, frozenset[str]] = {}
    for f in rt.fields:
        out[f.label] = path_heads(f.type) & own
    return out


class _Inliner(Rewrite[frozenset[str]]):
    """Replace paths (with no tail) to removed manifest fields by their values; the
    context is the set of labels bound by the record types in between."""

    def __init__(self, values: Mapping[str, Term]) -> None:
        self.values = values

    def rewrite_path(self, term: Path, bound: frozenset[str]) -> Term:
        labels = term.labels
        if len(labels) == 1 and labels[0] in self.values and labels[0] not in bound:
            return self.values[labels[0]]
        return term

    def inside_record(self, t: RecordType, bound: frozenset[str]) -> frozenset[str]:
        return bound | frozenset(t.labels)

    def inside_lambda(self, var: str, bound: frozenset[str]) -> frozenset[str]:
        return bound | {var}


def inline_paths(t: Type, values: Mapping[str, Term]) -> Type:
    """``t`` with every path that is just a label of ``values`` (and that no record type or
    lambda inside ``t`` binds) replaced by its value.

    >>> from ttr.parse import parse
    >>> from ttr.types import Const
    >>> print(inline_paths(parse("[y : e|p==near(x, y) : t]"), {"x": Const("o1"), "y": Const("o2")}))
    [y : e|p==near(o1, y) : t]
    """
    if not values:
        return t
    return _Inliner(values).type(t, frozenset())


def _manifest_values(rt: RecordType, removed: set[str]) -> dict[str, Term]:
    """Removed manifest fields -> a value that no longer reads removed fields (if any)."""
    raw = {label: t.value for label in removed if isinstance(t := rt.index[label], Singleton)}
    out: dict[str, Term] = {}
    for label, value in raw.items():
        seen = {label}
        while isinstance(value, Path) and len(value.labels) == 1 and value.labels[0] in raw:
            nxt = value.labels[0]
            if nxt in seen:
                break
            seen.add(nxt)
            value = raw[nxt]
        if not path_heads(value) & removed:
            out[label] = value
    return out


def remove(
    rt: RecordType, labels: Iterable[str], *, on_dependents: OnDependents = "drop"
) -> RecordType:
    """``rt`` without the fields ``labels`` (labels it lacks are ignored); see the module
    docstring for ``on_dependents``.

    Laws:

    - ``remove_drop_is_supertype``: ``is_subtype(rt, remove(rt, labels))``;
    - ``remove_drop_leaves_no_dangling_paths``: every path head of the result that was a
      label of ``rt`` is still a label of the result;
    - ``remove_inline_keeps_witnesses``: ``of_type(r, rt, m)`` implies
      ``of_type(r, remove(rt, labels, on_dependents="inline"), m)``;
    - ``remove_error_iff_dependents``: ``"error"`` raises exactly when ``"drop"`` would
      remove more than ``labels``.

    >>> from ttr.types import *
    >>> remove(RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),)))), ["x"], on_dependents="error")
    Traceback (most recent call last):
    ...
    ttr.errors.TTRError: removing ['x'] leaves dependent fields ['p'] reading them
    """
    if on_dependents not in ("drop", "keep", "error", "inline"):
        raise TTRError(f"unknown on_dependents {on_dependents!r}")
    removed = {label for label in labels if label in rt}
    if not removed:
        return rt
    deps = dependencies(rt)
    if on_dependents == "keep":
        return RecordType(tuple(f for f in rt.fields if f.label not in removed))
    values: dict[str, Term] = {}
    gone = set(removed)
    changed = True
    while changed:
        # A dependent that goes may be the value an inlined path was to take, so the
        # values are recomputed over everything gone until nothing more goes.
        if on_dependents == "inline":
            values = _manifest_values(rt, gone)
        changed = False
        for f in rt.fields:
            if f.label not in gone and (deps[f.label] & gone) - values.keys():
                gone.add(f.label)
                changed = True
    if on_dependents == "error" and gone != removed:
        raise TTRError(
            f"removing {sorted(removed)} leaves dependent fields {sorted(gone - removed)} reading them"
        )
    kept = [f for f in rt.fields if f.label not in gone]
    if values:
        inliner = _Inliner(values)
        kept = [Field(f.label, inliner.type(f.type, frozenset())) for f in kept]
    return RecordType(tuple(kept))


def restrict(
    rt: RecordType, labels: Iterable[str], *, on_dependents: OnDependents = "drop"
) -> RecordType:
    """``rt`` restricted to the fields ``labels``: ``remove(rt, rt.labels - labels)``.

    Law ``restrict_to_all_labels_is_identity``: ``restrict(rt, rt.labels) == rt``.

    >>> from ttr.types import *
    >>> print(restrict(RecordType.of(("x", E), ("y", E), ("p", PType("red", (Path.of("x"),)))), {"x", "p"}))
    [x : e|p==red(x) : t]
    """
    keep = set(labels)
    return remove(
        rt, [label for label in rt.labels if label not in keep], on_dependents=on_dependents
    )
