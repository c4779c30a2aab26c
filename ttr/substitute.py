"""Substitution for lambda-bound record-type variables, beta-reduction and normalisation.

DyLan's lexical semantics are lambda abstracts over record types, e.g.
``R^(R ++ [p==red(R.head) : t])``; applying one to a record type substitutes the argument
for the variable and evaluates the merges:

>>> from ttr.types import *
>>> red = Lambda("R", None, MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),))))))
>>> x = RecordType.of(("x", Singleton(E, Const("o1"))), ("head", Singleton(E, Path.of("x"))))
>>> print(normalise(Application(red, x)))
[x==o1 : e|head==x : e|p==red(o1) : t]

- :func:`substitute` - replace the free occurrences of a variable;
- :func:`beta_reduce` - one beta step at the root of an :class:`~ttr.types.Application`;
- :func:`evaluate_merges` - evaluate every merge of two record types, beta-reducing on the
  way, and :func:`normalise`, its name as a normal form;
- :func:`apply_to_record` - a lambda applied to a record (a value): the paths into the
  bound record become the record's values.

These are syntactic operations: whether an argument is of a lambda's domain is a typing
question, which :func:`ttr.wellformed.check` answers.
"""

from __future__ import annotations

from typing import assert_never

from ttr._rewrite import Rewrite
from ttr.errors import TTRError
from ttr.merge import merge
from ttr.records import Record
from ttr.relabel import FreshLabels, names, prefix_of
from ttr.types import (
    TOP,
    Application,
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
    "apply_to_record",
    "beta_reduce",
    "evaluate_merges",
    "manifest_type",
    "normalise",
    "path_value",
    "substitute",
]


class _Stuck(TTRError):
    """A path ``R.l`` cannot be evaluated against the value substituted for ``R``."""


def path_value(tail: tuple[str, ...], value: RecordType, *, to_label: bool = False) -> Term:
    """The term ``R.l1...lk`` denotes once the record type ``value`` is bound to ``R``.

    The labels are followed through ``value`` (and its nested record types). If the field
    reached is manifest, its value is the answer, following manifest *paths* of the same
    record type on to their ends (DyLan evaluates ``R.head`` to what ``head`` is equal to);
    otherwise the answer is the path ``l1...lk`` itself, which refers to the argument's
    field once the argument's fields are in scope (as in ``R ++ [...]``).

    >>> from ttr.types import *
    >>> v = RecordType.of(("x", E), ("head", Singleton(E, Path.of("x"))), ("y", Singleton(E, Const("o2"))))
    >>> path_value(("head",), v), path_value(("y",), v)
    (Path(labels=('x',)), Const(name='o2'))

    With ``to_label=True`` the answer is always a path: the label the chain of manifest
    paths ends at, even when that field is manifest (``R.y`` is ``y``, not ``o2``). This is
    what DyLan's grammars need: the result stays linked to the argument's field, so a
    later asymmetric merge that updates that field (``++``, right side wins) updates the
    reference too, where a copied constant would go stale.

    >>> path_value(("y",), v, to_label=True)
    Path(labels=('y',))
    """
    if not tail:
        raise _Stuck("a record-type variable used as a term needs a label path")
    record = value
    for label in tail[:-1]:
        inner = record.get(label)
        if not isinstance(inner, RecordType):
            raise _Stuck(f"path {'.'.join(tail)!r} does not resolve in {value}")
        record = inner
    label = tail[-1]
    seen = {label}
    prefix = tail[:-1]
    while True:
        t = record.get(label)
        if t is None:
            raise _Stuck(f"path {'.'.join(tail)!r} does not resolve in {value}")
        if not isinstance(t, Singleton):
            return Path(prefix + (label,))
        v = t.value
        if isinstance(v, Path) and len(v.labels) == 1 and v.labels[0] in record:
            if v.labels[0] in seen:
                return Path(prefix + (label,))
            label = v.labels[0]
            seen.add(label)
            continue
        if isinstance(v, Path) or to_label:
            return Path(prefix + (label,))
        return v


class _Substitution(Rewrite[bool]):
    """``var`` replaced by ``value``; the context says whether a record type in between
    binds ``var`` as a label (shadowing it for paths)."""

    def __init__(self, var: str, value: Type, to_label: bool = False) -> None:
        self.var = var
        self.value = value
        self.to_label = to_label
        self._value_names: frozenset[str] | None = None  # computed when a lambda needs it

    @property
    def value_names(self) -> frozenset[str]:
        if self._value_names is None:
            self._value_names = names(self.value) | {self.var}
        return self._value_names

    def rewrite_path(self, term: Path, shadowed: bool) -> Term:
        labels = term.labels
        if shadowed or labels[0] != self.var:
            return term
        value = self.value
        if isinstance(value, Var):
            return Path((value.name,) + labels[1:])
        if isinstance(value, RecordType):
            return path_value(labels[1:], value, to_label=self.to_label)
        raise _Stuck(f"cannot evaluate the path {'.'.join(labels)!r} against {value}")

    def rewrite_var(self, t: Var, shadowed: bool) -> Type:
        return self.value if t.name == self.var else t

    def inside_record(self, t: RecordType, shadowed: bool) -> bool:
        return shadowed or self.var in t

    def rewrite_lambda(self, t: Lambda, shadowed: bool) -> Type:
        var, domain, body = t.var, t.domain, t.body
        new_domain = None if domain is None else self.type(domain, shadowed)
        if var == self.var:
            return Lambda(var, new_domain, body)
        if var in self.value_names:
            fresh, _ = FreshLabels.avoiding(self.value_names | names(body)).fresh(prefix_of(var))
            body = substitute(body, var, Var(fresh))
            var = fresh
        return Lambda(var, new_domain, self.type(body, shadowed))


def substitute(t: Type, var: str, value: Type, *, to_label: bool = False) -> Type:
    """``t`` with the free occurrences of the variable ``var`` replaced by ``value``.

    ``Var(var)`` becomes ``value``; a path ``var.l1...lk`` becomes, for a record type
    ``value``, the term it denotes there (:func:`path_value`, with ``to_label`` passed on:
    ``True`` keeps such a term a path to the argument's field), and for a variable ``S`` the
    path ``S.l1...lk``. Occurrences under a lambda binding ``var`` again are not free; a path
    whose head is a label of an enclosing record type refers to that field, not to ``var``.
    An inner lambda whose variable ``value`` uses is renamed first (no capture). Free paths
    *inside* a record-type ``value`` are not protected from the labels of ``t``'s record
    types around the variable; rename apart first (:func:`ttr.relabel.relabel_apart`).

    Raises :class:`~ttr.errors.TTRError` when a path ``var.l`` cannot be evaluated against
    ``value`` (no such label, or ``value`` is neither a record type nor a variable).

    Laws: ``substitute_fresh_is_identity`` (substituting for a variable that does not occur
    changes nothing) and ``substitute_var_round_trip`` (renaming a variable to a fresh one
    and back is the identity).

    >>> from ttr.types import *
    >>> body = MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.x"),)))))
    >>> print(Lambda("S", None, substitute(body, "R", Var("S"))))
    S^(S ++ [p==red(S.x) : t])
    >>> print(Lambda("S", None, substitute(Lambda("S", None, MergeType(Var("R"), Var("S"))), "R", Var("S"))))
    S^S1^(S ++ S1)
    """
    return _Substitution(var, value, to_label).type(t, False)


def beta_reduce(app: Application) -> Type:
    """One beta step: ``(var^body)(argument)`` is ``body`` with ``argument`` for ``var``.

    The result is not normalised further (see :func:`normalise`). When ``app``'s functor is
    not a lambda, or the body reads paths of ``var`` that cannot yet be evaluated (the
    argument is still an unevaluated merge, say, or lacks the label read), ``app`` is
    returned unchanged. The argument is not judged against a declared domain here
    (:func:`ttr.wellformed.check` reports an ill-typed application).

    Law ``beta_reduce_of_identity``: ``beta_reduce(Application(R^R, a)) == a``.

    >>> from ttr.types import *
    >>> f = Lambda("R", RecordType.of(("x", E)), RecordType.of(("p", PType("red", (Path.of("R.x"),)))))
    >>> print(beta_reduce(Application(f, RecordType.of(("x", Singleton(E, Const("o1")))))))
    [p==red(o1) : t]
    >>> print(beta_reduce(Application(f, RecordType.of(("y", E)))))
    ((R:[x : e]^[p==red(R.x) : t]) @ [y : e])
    """
    functor = app.functor
    if not isinstance(functor, Lambda):
        return app
    try:
        return substitute(functor.body, functor.var, app.argument)
    except _Stuck:
        return app


def apply_to_record(functor: Lambda, record: Record) -> Type:
    """``functor`` applied to a record: every path ``var.l1...lk`` in the body becomes the
    value the record holds at ``l1...lk`` (a constant), and the variable itself, where the
    body uses it as a type, the record's own type (:func:`manifest_type` of the lambda's
    record-type domain, or of ``[]`` widened to the record's labels with base type ``Top``
    when there is no domain). This is how a dependent type, a function from records to
    types, is applied.

    Raises :class:`~ttr.errors.TTRError` when the record lacks a label the body or the
    domain reads, or holds there something other than an object's name.

    Law ``apply_to_record_is_beta_with_manifest_argument``: ``apply_to_record(f, r) ==
    normalise(Application(f, manifest_type(D, r)))`` for a lambda with record-type domain
    ``D``.

    >>> from ttr.parse import parse
    >>> f = parse("r:[x : e]^[c==man(r.x) : t]")
    >>> print(apply_to_record(f, Record.of(x="john")))
    [c==man(john) : t]
    >>> print(apply_to_record(parse("r^(r ++ [c==man(r.x) : t])"), Record.of(x="john")))
    [x==john : Top|c==man(john) : t]
    """
    domain = functor.domain
    argument = manifest_type(domain if isinstance(domain, RecordType) else None, record)
    try:
        body = substitute(functor.body, functor.var, argument)
    except _Stuck as exc:
        raise TTRError(f"cannot apply {functor} to the record {record}: {exc}") from None
    return evaluate_merges(body)


def manifest_type(domain: RecordType | None, record: Record) -> RecordType:
    """The record's own type: ``domain`` with each field made manifest to ``record``'s
    value there (nested records nest); with no domain, every field of the record as a
    singleton of ``Top``.

    >>> from ttr.parse import parse
    >>> print(manifest_type(parse("[x : e|r : [y : e]]"), Record.of(x="john", r=Record.of(y="o2"))))
    [x==john : e|r : [y==o2 : e]]
    """
    pairs: list[tuple[str, Type | None]]
    if domain is None:
        pairs = [(label, None) for label in record.labels]
    else:
        pairs = [(f.label, f.type) for f in domain.fields]
    fields = []
    for label, t in pairs:
        if label not in record:
            raise TTRError(f"the record {record} has no field {label!r} of the domain {domain}")
        value = record[label]
        base = t.base if isinstance(t, Singleton) else t
        if isinstance(value, Record) and (base is None or isinstance(base, RecordType)):
            fields.append(Field(label, manifest_type(base, value)))
        else:
            fields.append(Field(label, Singleton(base or TOP, _const(label, value))))
    return RecordType(tuple(fields))


def _const(label: str, value: object) -> Const:
    if not isinstance(value, str):
        raise TTRError(f"the value of {label!r} is not an object's name: {value!r}")
    return Const(value)


def normalise(t: Type) -> Type:
    """Reduce every application of a lambda (innermost first) and evaluate every merge whose
    sides are record types (:func:`ttr.merge.merge`), everywhere in ``t``: the same as
    :func:`evaluate_merges`.

    Applications whose functor is not (or not yet) a lambda and merges with a variable side
    stay as they are, so a lambda's body is normalised as far as it can be before it is
    applied. Termination: TTR terms here are simply typed in practice; a self-application
    ``(R^(R @ R)) @ (R^(R @ R))`` would not terminate and is not guarded against.

    Laws: ``normalise_is_idempotent`` (``normalise(normalise(t)) == normalise(t)``) and
    ``normalise_leaves_no_record_merges`` (no ``MergeType`` with two record-type sides and no
    ``Application`` of a lambda to a record type remains).

    >>> from ttr.types import *
    >>> f = Lambda("R1", None, Lambda("R2", None, MergeType(Var("R1"), MergeType(Var("R2"),
    ...     RecordType.of(("p", PType("near", (Path.of("R1.head"), Path.of("R2.head")))))))))
    >>> a = RecordType.of(("x", Singleton(E, Const("o1"))), ("head", Singleton(E, Path.of("x"))))
    >>> b = RecordType.of(("y", Singleton(E, Const("o2"))), ("head", Singleton(E, Path.of("y"))))
    >>> print(normalise(Application(Application(f, a), b)))
    [x==o1 : e|y==o2 : e|head==y : e|p==near(o1, o2) : t]
    """
    return evaluate_merges(t)


def _beta(app: Application) -> Type | None:
    if not isinstance(app.functor, Lambda):
        return None
    out = beta_reduce(app)
    return None if out == app else out


def evaluate_merges(t: Type) -> Type:
    """Reduce every ``MergeType`` node whose sides (once reduced) are record types, and
    beta-reduce every application of a lambda on the way (:func:`beta_reduce`).

    Law: the result has no ``MergeType`` node with two record-type sides; a type without
    ``MergeType`` or ``Application`` nodes is returned unchanged.

    >>> from ttr.types import *
    >>> m = MergeType(RecordType.of(("x", E)), MergeType(RecordType.EMPTY, RecordType.of(("y", E))))
    >>> print(evaluate_merges(m))
    [x : e|y : e]
    >>> evaluate_merges(MergeType(Var("R"), RecordType.EMPTY))
    MergeType(left=Var(name='R'), right=RecordType(fields=()))
    """
    match t:
        case MergeType(left, right):
            a, b = evaluate_merges(left), evaluate_merges(right)
            if isinstance(a, (RecordType, Top, Bottom)) and isinstance(
                b, (RecordType, Top, Bottom)
            ):
                return merge(a, b)
            return t if (a is left and b is right) else MergeType(a, b)
        case RecordType():
            fields = tuple(Field(f.label, evaluate_merges(f.type)) for f in t.fields)
            if all(f.type is g.type for f, g in zip(fields, t.fields)):
                return t
            return RecordType(fields)
        case Application(functor, argument):
            f2, a4 = evaluate_merges(functor), evaluate_merges(argument)
            reduced = _beta(Application(f2, a4))
            if reduced is not None:
                return evaluate_merges(reduced)
            return t if (f2 is functor and a4 is argument) else Application(f2, a4)
        case BasicType() | PType() | Var() | Top() | Bottom():
            return t
        case Singleton() | FunctionType() | Lambda() | ListType() | MeetType() | JoinType():
            return _evaluate_parts(t)
        case _:
            assert_never(t)


def _evaluate_parts(t: Singleton | FunctionType | Lambda | ListType | MeetType | JoinType) -> Type:
    """:func:`evaluate_merges` of the parts of a node that is not itself reducible."""
    match t:
        case Singleton(base, value):
            b2 = evaluate_merges(base)
            return t if b2 is base else Singleton(b2, value)
        case FunctionType(domain, codomain):
            d, c = evaluate_merges(domain), evaluate_merges(codomain)
            return t if (d is domain and c is codomain) else FunctionType(d, c)
        case Lambda(var, domain, body):
            d2 = None if domain is None else evaluate_merges(domain)
            b3 = evaluate_merges(body)
            return t if (d2 is domain and b3 is body) else Lambda(var, d2, b3)
        case ListType(element):
            e2 = evaluate_merges(element)
            return t if e2 is element else ListType(e2)
        case MeetType(left, right):
            a2, b4 = evaluate_merges(left), evaluate_merges(right)
            return t if (a2 is left and b4 is right) else MeetType(a2, b4)
        case JoinType(left, right):
            a3, b5 = evaluate_merges(left), evaluate_merges(right)
            return t if (a3 is left and b5 is right) else JoinType(a3, b5)
        case _:
            assert_never(t)
