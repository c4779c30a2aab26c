"""Decomposing a record type into the atomic judgements it makes about its objects.

For learning, a record type the dialogue has agreed on is split into its atomic types
``T1 ... Tn`` with ``T = T1 /\\ ... /\\ Tn`` (the meet decomposition of the paper): each
ptype, with its arguments resolved through the manifest fields to the objects they denote,
is one training judgement for the classifier that grounds its predicate.

>>> from ttr.types import *
>>> rt = RecordType.of(("x", Singleton(E, Const("o1"))), ("p", PType("red", (Path.of("x"),))),
...                    ("p2", PType("square", (Path.of("x"),))))
>>> [str(j) for j in atomic_types(rt)]
['o1 : e', 'red(o1)', 'square(o1)']
>>> [str(j) for j in ptype_judgements(rt)]
['red(o1)', 'square(o1)']
>>> print(from_atomic(atomic_types(rt)))
[x1==o1 : e|p1==red(o1) : t|p2==square(o1) : t]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Final, assert_never

import attrs

from ttr.errors import TTRError
from ttr.flatten import flatten, flatten_paths
from ttr.relabel import FreshLabels
from ttr.types import (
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

__all__ = ["BASIC", "PTYPE", "AtomicJudgement", "atomic_types", "from_atomic", "ptype_judgements"]

PTYPE: Final = "ptype"
"""The sort of a ptype judgement ``pred(args)`` (DyLan's ``p==pred(args) : t``)."""
BASIC: Final = "basic"
"""The sort of a basic-type judgement: ``args[0]`` is of the basic type ``pred``."""


@attrs.frozen
class AtomicJudgement:
    """One atomic judgement: ``pred(args)`` of sort ``sort``.

    - ``sort == "ptype"`` (:data:`PTYPE`): the ptype ``pred(args)`` holds (``red(o1)``);
    - ``sort == "basic"`` (:data:`BASIC`): the object ``args[0]`` is of basic type ``pred``;
    - any other sort ``s`` (a basic type's name): the object is the functional term
      ``pred(args)`` of basic type ``s`` (DyLan's shape fields ``pred==square(x) : cn``; a
      manifest field ``Singleton(t, shape(x))`` gives sort ``"t"``, distinct from a ptype).

    Arguments are constants (``o1``) when the record type pins the object down, and paths
    (variables, ``x``) for objects it leaves open.
    """

    pred: str
    args: tuple[Term, ...]
    sort: str = PTYPE

    def __str__(self) -> str:
        from ttr.printing import to_dylan

        args = ", ".join(to_dylan(a) for a in self.args)
        if self.sort == BASIC:
            return f"{args} : {self.pred}"
        if self.sort == PTYPE:
            return f"{self.pred}({args})"
        return f"{self.pred}({args}) : {self.sort}"


def _resolve(term: Term, fields: Mapping[str, Type], seen: frozenset[str] = frozenset()) -> Term:
    """A term with paths followed through manifest fields to the objects they denote."""
    match term:
        case Const():
            return term
        case Path(labels):
            head = labels[0]
            t = fields.get(head)
            if len(labels) == 1 and isinstance(t, Singleton) and head not in seen:
                return _resolve(t.value, fields, seen | {head})
            return term
        case Apply(functor, args):
            return Apply(functor, tuple(_resolve(a, fields, seen) for a in args))
        case _:
            assert_never(term)


def _prefix(term: Term, label: str, own: Mapping[str, tuple[str, ...]]) -> Term:
    """A path of a nested record's flattened form, as a path from the enclosing record."""
    match term:
        case Const():
            return term
        case Path(labels):
            key = own.get(labels[0])
            return term if key is None else Path((label,) + key + labels[1:])
        case Apply(functor, args):
            return Apply(functor, tuple(_prefix(a, label, own) for a in args))
        case _:
            assert_never(term)


def _field(label: str, t: Type, fields: Mapping[str, Type], out: list[AtomicJudgement]) -> None:
    match t:
        case BasicType(name):
            out.append(AtomicJudgement(name, (Path((label,)),), BASIC))
        case PType(pred, args):
            out.append(AtomicJudgement(pred, tuple(_resolve(a, fields) for a in args)))
        case Singleton(BasicType(name), value):
            obj = _resolve(value, fields, frozenset({label}))
            if isinstance(obj, Apply):
                out.append(AtomicJudgement(obj.functor, obj.args, name))
            else:
                out.append(AtomicJudgement(name, (obj,), BASIC))
        case MeetType(left, right):
            _field(label, left, fields, out)
            _field(label, right, fields, out)
        case RecordType():
            # a nested record kept by flattening (a path reads it whole): its judgements,
            # with its own labels reached through this field (``x.y``)
            inner: list[AtomicJudgement] = []
            _collect(t, inner)
            own = {flat: key for key, flat in flatten_paths(t).items()}
            out.extend(
                AtomicJudgement(j.pred, tuple(_prefix(a, label, own) for a in j.args), j.sort)
                for j in inner
            )
        case Top():
            pass
        case (
            Singleton()
            | FunctionType()
            | Lambda()
            | Var()
            | MergeType()
            | Application()
            | ListType()
            | JoinType()
            | Bottom()
        ):
            raise TTRError(f"the field {label!r} : {t} is not a conjunction of atomic types")
        case _:
            assert_never(t)


def _collect(t: Type, out: list[AtomicJudgement]) -> None:
    match t:
        case RecordType():
            flat = flatten(t)
            for f in flat.fields:
                _field(f.label, f.type, flat.index, out)
        case MeetType(left, right):
            _collect(left, out)
            _collect(right, out)
        case Top():
            pass
        case (
            BasicType()
            | PType()
            | Singleton()
            | FunctionType()
            | Lambda()
            | Var()
            | MergeType()
            | Application()
            | ListType()
            | JoinType()
            | Bottom()
        ):
            raise TTRError(f"{t} is not a record type or a meet of record types")
        case _:
            assert_never(t)


def atomic_types(t: Type) -> tuple[AtomicJudgement, ...]:
    """The atomic judgements ``t`` makes about its objects, without repeats, in field order.

    ``t`` is a record type (nested ones are flattened first, :func:`ttr.flatten.flatten`)
    or a meet of record types; a nested record that flattening keeps (one a path reads as
    a whole) contributes its own judgements, its variables reached through it (``r.y``).
    Each field gives: a basic type, a judgement that the field's
    object (the constant it is equal to, or else the field itself as a variable) is of that
    type; a ptype, the ptype with its arguments resolved through manifest fields; a manifest
    functional term ``pred==square(x) : cn``, that functional judgement; a meet, both.
    A field whose type is not atomic (a join, a list, a lambda...) raises
    :class:`~ttr.errors.TTRError`: there is no conjunctive decomposition of it.

    Laws:

    - ``from_atomic_round_trip``: for judgements about constants only (what learning
      produces), ``set(atomic_types(from_atomic(js))) == set(js)``;
    - ``type_below_its_atomic_rebuild``: for a flat record type ``t`` whose paths read only
      object fields (fields of a basic type, or manifest ones),
      ``is_subtype(t, from_atomic(atomic_types(t)), relabel=True)``: ``from_atomic`` forgets
      which label held what, and (for fields such as ``head==x : e``) that two labels
      denote one object, so the rebuilt type is above ``t`` up to relabelling. A path to a
      ptype field (a proof used as an argument) is outside this fragment.

    >>> from ttr.types import *
    >>> rt = RecordType.of(("x", E), ("head", Singleton(E, Path.of("x"))), ("pred", Singleton(CN, Apply("square", (Path.of("x"),)))))
    >>> [str(j) for j in atomic_types(rt)]
    ['x : e', 'square(x) : cn']
    """
    out: list[AtomicJudgement] = []
    _collect(t, out)
    return tuple(dict.fromkeys(out))


def ptype_judgements(t: Type) -> tuple[AtomicJudgement, ...]:
    """Only the ptype judgements of :func:`atomic_types` (what classifiers are trained on).

    >>> from ttr.types import *
    >>> rt = RecordType.of(("x", Singleton(E, Const("o2"))), ("p", PType("circle", (Path.of("x"),))))
    >>> ptype_judgements(rt)
    (AtomicJudgement(pred='circle', args=(Const(name='o2'),), sort='ptype'),)
    """
    return tuple(j for j in atomic_types(t) if j.sort == PTYPE)


def from_atomic(judgements: Iterable[AtomicJudgement]) -> RecordType:
    """A record type making exactly the given atomic judgements (their meet).

    Each basic-type judgement about an object becomes a field with a fresh ``x`` label
    (manifest, ``x1==o1 : e``, for a constant; for a variable, the first one is ``x1 : e``
    and later ones about it are ``x2==x1 : cn``); each ptype becomes a ``p`` field and each
    functional judgement a ``pred`` field, whose variable arguments read the object fields.
    A variable argument with no basic-type judgement about it raises
    :class:`~ttr.errors.TTRError` (its field's type would have to be invented).

    >>> from ttr.types import *
    >>> js = [AtomicJudgement("e", (Path.of("x"),), BASIC), AtomicJudgement("near", (Path.of("x"), Const("o2")))]
    >>> print(from_atomic(js))
    [x1 : e|p1==near(x1, o2) : t]
    """
    js = list(dict.fromkeys(judgements))
    pool = FreshLabels()
    fields: list[Field] = []
    var_field: dict[Path, str] = {}

    def arg(term: Term) -> Term:
        match term:
            case Const():
                return term
            case Path():
                if term not in var_field:
                    raise TTRError(f"the variable {term} has no basic-type judgement")
                return Path((var_field[term],))
            case Apply(functor, args):
                return Apply(functor, tuple(arg(a) for a in args))
            case _:
                assert_never(term)

    for j in js:
        if j.sort != BASIC:
            continue
        if len(j.args) != 1:
            raise TTRError(f"a basic-type judgement is about one object: {j}")
        obj = j.args[0]
        label, pool = pool.fresh("x")
        base = BasicType(j.pred)
        match obj:
            case Const() | Apply():
                fields.append(Field(label, Singleton(base, arg(obj))))
            case Path():
                if obj in var_field:
                    fields.append(Field(label, Singleton(base, Path((var_field[obj],)))))
                else:
                    var_field[obj] = label
                    fields.append(Field(label, base))
            case _:
                assert_never(obj)
    for j in js:
        if j.sort == BASIC:
            continue
        if j.sort == PTYPE:
            label, pool = pool.fresh("p")
            fields.append(Field(label, PType(j.pred, tuple(arg(a) for a in j.args))))
        else:
            label, pool = pool.fresh("pred")
            fields.append(
                Field(
                    label,
                    Singleton(BasicType(j.sort), Apply(j.pred, tuple(arg(a) for a in j.args))),
                )
            )
    return RecordType(tuple(fields))
