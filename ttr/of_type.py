"""The judgement ``a : T``: does a value witness a type, relative to a model?

>>> from ttr.types import *
>>> from ttr.judgement import Model
>>> from ttr.records import Record
>>> T1 = RecordType.of(("x", E), ("p", PType("red", (Path.of("x"),))))
>>> m = Model.of(basic={"e": {"o1", "o2"}}, facts={("red", ("o1",))})
>>> of_type(Record.of(x="o1", p="prf"), T1, m), of_type(Record.of(x="o2", p="prf"), T1, m)
(True, False)
"""

from __future__ import annotations

from typing import TypeAlias, assert_never

from ttr.errors import TTRError
from ttr.judgement import Model
from ttr.records import MISSING, Record, Value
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

__all__ = ["Frame", "evaluate_term", "of_type"]

Frame: TypeAlias = tuple[RecordType, Record]
"""A record type and the record judged against it, where a path may be read."""


def evaluate_term(term: Term, frames: tuple[Frame, ...] = ()) -> Value:
    """The object a term denotes: a constant's name, the value a path reaches in the
    records being judged (``frames``, innermost last), ``(functor, (arg values...))`` for an
    applied functor; :data:`~ttr.records.MISSING` when a path's record lacks the field.

    A path's head is resolved through the *types* (the nearest enclosing record type that
    has the label), then followed through the record's values. A path bound by no
    enclosing record type raises :class:`~ttr.errors.TTRError` (the type is open).

    >>> from ttr.types import *
    >>> rt = RecordType.of(("x", E))
    >>> evaluate_term(Apply("shape", (Path.of("x"), Const("o2"))), ((rt, Record.of(x="o1")),))
    ('shape', ('o1', 'o2'))
    """
    match term:
        case Const(name):
            return name
        case Path(labels):
            head = labels[0]
            for rt, record in reversed(frames):
                if head in rt:
                    return record.at(labels)
            raise TTRError(f"the path {'.'.join(labels)!r} is not bound by the type being judged")
        case Apply(functor, args):
            values = tuple(evaluate_term(a, frames) for a in args)
            if any(v is MISSING for v in values):
                return MISSING
            return (functor, values)
        case _:
            assert_never(term)


def _judge(value: Value, t: Type, model: Model, frames: tuple[Frame, ...]) -> bool:
    match t:
        case BasicType(name):
            return model.witnesses_basic(value, name)
        case PType(pred, args):
            objs = tuple(evaluate_term(a, frames) for a in args)
            if any(o is MISSING for o in objs):
                return False
            return model.holds(pred, objs)
        case Singleton(base, term):
            expected = evaluate_term(term, frames)
            return (
                expected is not MISSING and value == expected and _judge(value, base, model, frames)
            )
        case RecordType():
            if not isinstance(value, Record):
                return False
            inner = frames + ((t, value),)
            for f in t.fields:
                if f.label not in value:
                    return False
                if not _judge(value[f.label], f.type, model, inner):
                    return False
            return True
        case ListType(element):
            return isinstance(value, tuple) and all(
                _judge(v, element, model, frames) for v in value
            )
        case MeetType(left, right):
            return _judge(value, left, model, frames) and _judge(value, right, model, frames)
        case JoinType(left, right):
            return _judge(value, left, model, frames) or _judge(value, right, model, frames)
        case Top():
            return True
        case Bottom():
            return False
        case MergeType() | Application():
            from ttr.substitute import normalise

            reduced = normalise(t)
            if isinstance(reduced, (MergeType, Application)):
                raise TTRError(f"cannot judge against {t}: it does not reduce to a type of objects")
            return _judge(value, reduced, model, frames)
        case FunctionType():
            raise TTRError(f"function types are not decided extensionally: {t}")
        case Lambda():
            raise TTRError(f"a lambda abstract is not a type of objects: {t}")
        case Var(name):
            raise TTRError(f"cannot judge against the free variable {name!r}")
        case _:
            assert_never(t)


def of_type(value: Value, t: Type, model: Model, *, context: tuple[Frame, ...] = ()) -> bool:
    """Is ``value`` of type ``t`` relative to ``model``?

    ``context`` holds the enclosing record types and the records judged against them
    (innermost last), for a ``t`` whose paths read labels outside it.

    - a basic type: ``model.witnesses_basic(value, name)``;
    - a ptype ``pred(a1..an)``: its arguments are evaluated through the records being judged
      (:func:`evaluate_term`) and ``model.holds(pred, args)`` decides (the proof object is
      not inspected);
    - a singleton ``T_a``: ``value`` equals what ``a`` denotes and is of type ``T``;
    - a record type: ``value`` is a :class:`~ttr.records.Record` with every label of the
      type (it may have more) whose values are of the field types, dependent fields judged
      against the values of the fields they read, nested record types recursively;
    - a list type: a tuple of members; meet: both; join: either; ``Top``: always;
      ``Bottom``: never; merges and applications are normalised first.

    Raises :class:`~ttr.errors.TTRError` for what is not a type of objects or cannot be
    decided here: lambda abstracts, free variables, function types, merges that do not
    reduce, paths bound by no record type being judged.

    Law ``test_soundness_against_witnesses``: if ``is_subtype(a, b)`` and ``of_type(r, a, m)``
    then ``of_type(r, b, m)``, for records ``r`` and models ``m`` generated from ``a``.

    >>> from ttr.types import *
    >>> from ttr.judgement import Model
    >>> m = Model.of(basic={"e": {"john", "o1"}}, facts={("man", ("john",))})
    >>> T2 = RecordType.of(("x", Singleton(E, Const("john"))), ("head", Singleton(E, Path.of("x"))),
    ...                    ("p", PType("man", (Path.of("x"),))))
    >>> of_type(Record.of(x="john", head="john", p="e1"), T2, m)
    True
    >>> of_type(Record.of(x="john", head="o1", p="e1"), T2, m)
    False
    >>> of_type(Record.of(x="o1"), JoinType(RecordType.of(("x", Singleton(E, Const("john")))), RecordType.of(("x", E))), m)
    True
    """
    return _judge(value, t, model, context)
