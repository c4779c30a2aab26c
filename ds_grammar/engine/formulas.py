"""DyLan's operations on TTR formulas, as thin layers over :mod:`ttr`.

Parsing (:func:`ttr.parse.parse`), relabelling (:func:`ttr.relabel.relabel`), substitution
(:func:`ttr.substitute.substitute`), merging (:func:`ttr.merge.merge`), field removal
(:func:`ttr.restrict.remove`) and alpha-equivalence (:func:`ttr.relabel.alpha_equivalent`)
are the ``ttr`` package's. What is left here is what DyLan does and general TTR does not:

- :func:`freshen` - DyLan's ``freshenVars``: every label but ``head`` renamed from the
  tree's counters, in the order the labels occur (so words never reuse each other's labels);
- :func:`apply` - DyLan's beta-reduction: a disjunction distributes (``f(A || B)`` is
  ``f(A) || f(B)``), ``R.l`` becomes the *label* of the argument's field
  (``substitute(..., to_label=True)``; DyLan never copies the constant), then merges are
  evaluated with :func:`merge`;
- :func:`merge` - DyLan's ``++`` on record types: before TTR's asymmetric merge, a right
  label clashing with a different left field is renamed apart (DyLan keeps both), a right
  proposition equal to a left one is identified with it; afterwards a repeated
  proposition is kept once (after references to ``head`` are dereferenced to what ``head``
  is: DyLan's head-aware merge, as a later merge may rebind ``head``);
- :func:`evaluate` - every merge whose sides are record types, with :func:`merge`,
  distributing over disjunctions;
- :func:`conjoin` - DyLan's conjunction of two contents, identifying their heads (LINK
  evaluation, unfixed nodes, ``+Q``);
- :func:`remove_head` - a content without its ``head`` (references dereferenced).

>>> from ttr.parse import parse
>>> print(apply(parse("R^(R ++ [x==john:e|p==love(x, R.head):t|head==x:e])"),
...             parse("[y==mary:e|head==y:e]")))
[y==mary : e|x==john : e|p==love(x, y) : t|head==x : e]
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from ttr.errors import TTRError
from ttr.memo import IdentityMemo
from ttr.merge import merge as ttr_merge
from ttr.relabel import FreshLabels, prefix_of, relabel
from ttr.restrict import remove
from ttr.substitute import substitute
from ttr.types import (
    Apply,
    E,
    Field,
    JoinType,
    Lambda,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Type,
)

__all__ = ["HEAD", "apply", "conjoin", "evaluate", "freshen", "merge", "remove_head"]

HEAD = "head"


# ------------------------------------------------------------------ freshening


def _labels_in_order(t: Type, out: list[str]) -> None:
    match t:
        case RecordType():
            for f in t.fields:
                out.append(f.label)
                _labels_in_order(f.type, out)
        case Lambda(_, _, body):
            _labels_in_order(body, out)
        case MergeType(left, right) | JoinType(left, right) | MeetType(left, right):
            _labels_in_order(left, out)
            _labels_in_order(right, out)
        case _:
            pass


_MEMO_SIZE = 4096
# freshen is called again and again on the same grammar formulas with the same new labels
# (one lexical entry or underspecified formula, the same tree counters): memoised by the
# formula's identity.
_ORDER: IdentityMemo[tuple[str, ...]] = IdentityMemo(_MEMO_SIZE)
_FRESHENED: IdentityMemo[Type] = IdentityMemo(_MEMO_SIZE)


def freshen(t: Type, fresh: Callable[[str], str]) -> Type:
    """Rename every field label except ``head`` to ``fresh(prefix)`` (DyLan freshenVars).

    Labels are numbered in the order they occur; one label name gets one new name at
    every depth. The result is alpha-equivalent to ``t``. ``fresh`` is called once per
    distinct label, in that order.

    >>> from ttr.parse import parse
    >>> n = iter(range(5, 99))
    >>> print(freshen(parse("[x:e|head==x:e|p==red(x):t]"), lambda r: f"{r}{next(n)}"))
    [x5 : e|head==x5 : e|p6==red(x5) : t]
    """
    order = _ORDER.get((t,))
    if order is None:
        found: list[str] = []
        _labels_in_order(t, found)
        order = _ORDER.put((t,), tuple(dict.fromkeys(label for label in found if label != HEAD)))
    mapping = {label: fresh(prefix_of(label)) for label in order}
    new = tuple(mapping.values())
    hit = _FRESHENED.get((t,), new)
    if hit is not None:
        return hit
    return _FRESHENED.put((t,), relabel(t, mapping, deep=True), new)


# Memo of the pure operations below (apply, conjoin, remove_head), keyed by the
# *identity* of their arguments. Identity, not equality: record types are equal up to field
# order, and a memo keyed by value could hand back a result in another order. The same
# formula objects recur (a node's formula stays the same object from word to word, and
# freshen and these memos return the same object for the same input), so a tree's
# semantics mostly re-applies what it applied one word before.
_CALLS: IdentityMemo[Type] = IdentityMemo(_MEMO_SIZE)


# ------------------------------------------------------------------ identifying fields


def _identify(rt: RecordType, same: Mapping[str, Term]) -> RecordType:
    """``rt`` without the fields ``same`` names, every reference to one replaced by its term
    (:func:`ttr.restrict.remove` inlining them as if they were manifest). A field to be
    identified with itself (``head`` with ``head``) is dropped, references left as they are."""
    itself = {label for label, term in same.items() if term == Path((label,))}
    if itself:
        rt = RecordType(tuple(f for f in rt.fields if f.label not in itself))
        same = {label: term for label, term in same.items() if label not in itself}
        if not same:
            return rt
    marked = RecordType(
        tuple(Field(f.label, Singleton(f.type, same[f.label])) if f.label in same else f
              for f in rt.fields)
    )
    return remove(marked, same.keys(), on_dependents="inline")


def _inline_head(rt: RecordType, target: Term, keep_head: bool) -> RecordType:
    """``rt`` with its references to ``head`` replaced by ``target`` (its ``head`` field
    kept or dropped; ``rt`` need not have one). Only the fields reading ``head`` go
    through :func:`_identify`."""
    readers = tuple(f for f in rt.fields if f.label != HEAD and _mentions_head(f.type))
    new: Mapping[str, Type] = {}
    if readers and target != Path((HEAD,)):
        new = _identify(RecordType((Field(HEAD, Singleton(E, target)),) + readers),
                        {HEAD: target}).index
    if not new and keep_head:
        return rt
    return RecordType(tuple(Field(f.label, new[f.label]) if f.label in new else f
                            for f in rt.fields if keep_head or f.label != HEAD))


def _deref_head(rt: RecordType) -> RecordType:
    """References to ``head`` replaced by the path ``head`` is equal to (``head`` kept)."""
    h = rt.get(HEAD)
    if type(h) is not Singleton or type(h.value) is not Path:
        return rt
    return _inline_head(rt, h.value, keep_head=True)


def _term_mentions_head(term: Term) -> bool:
    cls = type(term)
    if cls is Path:
        return term.labels == (HEAD,)  # type: ignore[union-attr]
    if cls is Apply:
        return any(_term_mentions_head(a) for a in term.args)  # type: ignore[union-attr]
    return False


def _mentions_head(t: Type) -> bool:
    """Does the field type ``t`` read the enclosing ``head`` (a quick, shallow test)?"""
    cls = type(t)
    if cls is Singleton:
        return _term_mentions_head(t.value)  # type: ignore[union-attr]
    if cls is PType:
        return any(_term_mentions_head(a) for a in t.args)  # type: ignore[union-attr]
    if cls is RecordType:
        return HEAD not in t and any(_mentions_head(f.type) for f in t.fields)  # type: ignore[union-attr, operator]
    return False


def _dedup_props(rt: RecordType) -> RecordType:
    """Keep one of several fields holding the same proposition (references follow it)."""
    first: dict[Type, str] = {}
    same: dict[str, Term] = {}
    for f in rt.fields:
        if isinstance(f.type, PType) and f.label != HEAD:
            if f.type in first:
                same[f.label] = Path((first[f.type],))
            else:
                first[f.type] = f.label
    return _identify(rt, same) if same else rt


# ------------------------------------------------------------------ merge


def merge(left: RecordType, right: RecordType) -> RecordType:
    """DyLan's asymmetric merge ``left ++ right`` of two record types (see the module doc).

    >>> from ttr.parse import parse
    >>> print(merge(parse("[x:e|head==x:e|p==red(x):t]"), parse("[x==o1:e|p1==red(x):t]")))
    [x : e|head==x : e|p==red(x) : t|x1==o1 : e|p1==red(x1) : t]
    """
    lidx = left.index
    clashing = [f.label for f in right.fields
                if f.label in lidx and f.label != HEAD and lidx[f.label] != f.type]
    if clashing:
        pool = FreshLabels.avoiding(set(lidx) | set(right.index))
        mapping: dict[str, str] = {}
        for label in clashing:
            mapping[label], pool = pool.fresh(prefix_of(label))
        renamed = relabel(right, mapping)
        assert isinstance(renamed, RecordType)
        right = renamed
    lprops = {f.type: f.label for f in left.fields if isinstance(f.type, PType)}
    same: dict[str, Term] = {
        f.label: Path((lprops[f.type],)) for f in right.fields
        if isinstance(f.type, PType) and f.type in lprops and f.label != lprops[f.type]
        and f.label not in lidx
    }
    if same:
        right = _identify(right, same)
    merged = ttr_merge(left, right)
    assert isinstance(merged, RecordType)
    return _dedup_props(_deref_head(merged))


def evaluate(t: Type) -> Type:
    """Evaluate every merge whose two sides are (now) record types, bottom-up, with
    :func:`merge`; a merge with a disjunctive side distributes over it.

    >>> from ttr.parse import parse
    >>> print(evaluate(parse("R^([x:e|head==x:e] ++ ([y:e] || [z:e]))")))
    R^([x : e|head==x : e|y : e] || [x : e|head==x : e|z : e])
    """
    match t:
        case MergeType(left, right):
            el, er = evaluate(left), evaluate(right)
            if isinstance(el, RecordType) and isinstance(er, RecordType):
                return merge(el, er)
            if isinstance(el, JoinType):
                return JoinType(evaluate(MergeType(el.left, er)), evaluate(MergeType(el.right, er)))
            if isinstance(er, JoinType):
                return JoinType(evaluate(MergeType(el, er.left)), evaluate(MergeType(el, er.right)))
            return MergeType(el, er)
        case RecordType():
            types = [evaluate(f.type) for f in t.fields]
            if any(n is not f.type for n, f in zip(types, t.fields)):
                t = RecordType(tuple(Field(f.label, n) for n, f in zip(types, t.fields)))
            return _deref_head(t)
        case Lambda(var, domain, body):
            return Lambda(var, domain, evaluate(body))
        case JoinType(left, right):
            return JoinType(evaluate(left), evaluate(right))
        case _:
            return t


# ------------------------------------------------------------------ application


def apply(functor: Type, arg: Type) -> Type:
    """DyLan's beta-reduction: ``functor`` applied to ``arg``, merges evaluated.

    A disjunctive argument (or functor) distributes: ``f(A || B) = f(A) || f(B)``. Raises
    :class:`TypeError` when ``functor`` is not a lambda abstract or a path ``R.l`` of its
    body names no field of ``arg``.

    >>> from ttr.parse import parse
    >>> print(apply(parse("R^(R ++ [p==red(R.head):t])"), parse("([x:e|head==x:e] || [])")))
    Traceback (most recent call last):
    ...
    TypeError: cannot apply R^(R ++ [p==red(R.head) : t]) to []: path 'head' does not resolve in []
    """
    hit = _CALLS.get((functor, arg), 0)
    if hit is not None:
        return hit
    return _CALLS.put((functor, arg), _apply(functor, arg), 0)


def _apply(functor: Type, arg: Type) -> Type:
    if isinstance(arg, JoinType):
        return JoinType(apply(functor, arg.left), apply(functor, arg.right))
    if isinstance(functor, JoinType):
        return JoinType(apply(functor.left, arg), apply(functor.right, arg))
    if not isinstance(functor, Lambda):
        raise TypeError(f"cannot apply non-function {functor}")
    try:
        body = substitute(functor.body, functor.var, arg, to_label=True)
    except TTRError as e:
        raise TypeError(f"cannot apply {functor} to {arg}: {e}") from e
    return evaluate(body)


# ------------------------------------------------------------------ conjunction


def conjoin(left: Type, right: Type) -> Type:
    """DyLan's conjunction of two semantic contents, identifying their heads.

    The right side's ``head`` is dropped and what it referred to becomes the left side's
    head; when the left has no head, the right's head stays. A disjunction distributes; a
    lambda abstract is conjoined inside its body (DyLan's lambda conjunction).

    >>> from ttr.parse import parse
    >>> print(conjoin(parse("[pred1:cn|head==pred1:cn]"), parse("[head:cn|p==shape(head):t]")))
    [pred1 : cn|head==pred1 : cn|p==shape(pred1) : t]
    """
    hit = _CALLS.get((left, right), 1)
    if hit is not None:
        return hit
    return _CALLS.put((left, right), _conjoin(left, right), 1)


def _conjoin(left: Type, right: Type) -> Type:
    if isinstance(left, JoinType):
        return JoinType(conjoin(left.left, right), conjoin(left.right, right))
    if isinstance(left, Lambda):
        return Lambda(left.var, left.domain, conjoin(left.body, right))
    if isinstance(left, MergeType):
        return MergeType(right, left)
    if isinstance(right, JoinType):
        return JoinType(conjoin(left, right.left), conjoin(left, right.right))
    if not isinstance(left, RecordType) or not isinstance(right, RecordType):
        if isinstance(left, RecordType) and not left.fields:
            return right
        return left
    lh, rh = left.get(HEAD), right.get(HEAD)
    if lh is not None and rh is not None:
        target: Term = lh.value if isinstance(lh, Singleton) and isinstance(lh.value, Path) \
            else Path((HEAD,))
        return merge(left, _inline_head(right, target, keep_head=False))
    if (lh is None and isinstance(rh, Singleton) and isinstance(rh.value, Path)
            and rh.value.labels != (HEAD,)):
        # left's (free) references to head denote what the right's head is
        left = _inline_head(left, rh.value, keep_head=False)
    return merge(left, right)


def remove_head(t: Type) -> Type:
    """The record type without its ``head`` field (references to it dereferenced).

    >>> from ttr.parse import parse
    >>> print(remove_head(parse("[x:e|head==x:e|p==red(head):t]")))
    [x : e|p==red(x) : t]
    """
    hit = _CALLS.get((t,), 2)
    if hit is not None:
        return hit
    return _CALLS.put((t,), _remove_head(t), 2)


def _remove_head(t: Type) -> Type:
    if isinstance(t, JoinType):
        return JoinType(remove_head(t.left), remove_head(t.right))
    if not isinstance(t, RecordType) or HEAD not in t:
        return t
    h = t.index[HEAD]
    target = h.value if type(h) is Singleton and type(h.value) is Path else Path((HEAD,))
    return _inline_head(t, target, keep_head=False)
