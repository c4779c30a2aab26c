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
- :func:`normalise` - reduce every reducible application and evaluate every merge of two
  record types (to a normal form, when there is one).
"""

from __future__ import annotations

from ttr._rewrite import Rewrite
from ttr.errors import TTRError
from ttr.relabel import FreshLabels, names, prefix_of
from ttr.types import (
    Application,
    Lambda,
    Path,
    RecordType,
    Singleton,
    Term,
    Type,
    Var,
)

__all__ = ["beta_reduce", "normalise", "path_value", "substitute"]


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
            fresh, _ = FreshLabels.avoiding(self.value_names | names(body)).fresh(
                prefix_of(var)
            )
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
    argument is still an unevaluated merge, say), ``app`` is returned unchanged. A lambda
    with a declared domain checks its argument: a record-type argument that is not a subtype
    of the domain raises :class:`~ttr.errors.TTRError` (ill-typed application).

    Law ``beta_reduce_of_identity``: ``beta_reduce(Application(R^R, a)) == a``.

    >>> from ttr.types import *
    >>> f = Lambda("R", RecordType.of(("x", E)), RecordType.of(("p", PType("red", (Path.of("R.x"),)))))
    >>> print(beta_reduce(Application(f, RecordType.of(("x", Singleton(E, Const("o1")))))))
    [p==red(o1) : t]
    >>> beta_reduce(Application(f, RecordType.of(("y", E))))
    Traceback (most recent call last):
    ...
    ttr.errors.TTRError: argument [y : e] is not of the lambda's domain [x : e]
    """
    functor = app.functor
    if not isinstance(functor, Lambda):
        return app
    argument = app.argument
    domain = functor.domain
    if domain is not None and isinstance(argument, RecordType):
        from ttr.subtype import is_subtype

        if not is_subtype(argument, domain):
            raise TTRError(f"argument {argument} is not of the lambda's domain {domain}")
    try:
        return substitute(functor.body, functor.var, argument)
    except _Stuck:
        return app


def normalise(t: Type) -> Type:
    """Reduce every application of a lambda (innermost first) and evaluate every merge whose
    sides are record types (:func:`ttr.merge.merge`), everywhere in ``t``.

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
    from ttr.merge import evaluate_merges

    return evaluate_merges(t)
