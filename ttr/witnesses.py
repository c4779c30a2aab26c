"""Witnesses: the records of a type in a finite model.

:func:`witnesses` enumerates them (what pyttr's ``create`` and NLTK's ``satisfiers`` give):
each field takes, in dependency order, every value that makes it hold given the values
before it. A ptype field's value is its canonical :class:`~ttr.records.Proof`.
:func:`record_of` is the one record a type with every object manifest pins down.

>>> from ttr.parse import parse
>>> from ttr.judgement import Model
>>> m = Model.of(basic={"e": {"o1", "o2", "o3"}}, facts={("red", ("o1",)), ("red", ("o3",))})
>>> [str(r) for r in witnesses(parse("[x : e|p==red(x) : t]"), m)]
['[x=o1|p=red(o1)]', '[x=o3|p=red(o3)]']
>>> str(record_of(parse("[x==o2 : e|head==x : e|p==square(x) : t]")))
'[x=o2|head=o2|p=square(o2)]'
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Iterator

from ttr.canonical import path_heads
from ttr.errors import TTRError
from ttr.judgement import Model
from ttr.of_type import Frame, evaluate_term, of_type
from ttr.records import MISSING, Proof, Record, Value
from ttr.substitute import normalise
from ttr.types import (
    Application,
    BasicType,
    Bottom,
    Field,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    PType,
    RecordType,
    Singleton,
    Top,
    Type,
    Var,
)

__all__ = ["record_of", "witnesses"]


def witnesses(
    t: Type, model: Model, *, objects: Iterable[Hashable] | None = None
) -> Iterator[Value]:
    """Every value of type ``t`` in ``model``, lazily, in a fixed order (for a record
    type: records with exactly ``t``'s labels).

    A basic type ranges over its listed witnesses, or, when the model leaves it open, over
    ``objects`` (by default :meth:`~ttr.judgement.Model.objects`, the objects the model
    mentions); a singleton over its one value; a ptype over its proof when the model
    judges it to hold; a meet over the witnesses of one side that are of the other; a
    join over both sides'. Fields are filled in dependency order (a field after the fields
    its type reads). Raises :class:`~ttr.errors.TTRError` when the witnesses are not a
    finite set of records (``Top``, a list type, a function type, a lambda, a free variable,
    fields that read one another in a circle).

    Laws (tests of the same name in ``tests/ttr/test_witnesses.py``): every witness is of
    the type (soundness); every record of the type over the model's objects, with
    canonical proofs, is enumerated (completeness); a witness of ``a`` is of every
    supertype ``b``.

    >>> from ttr.parse import parse
    >>> m = Model.of(basic={"e": {"o1", "o2"}}, facts={("near", ("o1", "o2"))})
    >>> [str(r) for r in witnesses(parse("[x : e|y : e|p==near(x, y) : t]"), m)]
    ['[x=o1|y=o2|p=near(o1, o2)]']
    >>> list(witnesses(parse("([x==o1 : e] || [x==o2 : e])"), m)) == [Record.of(x="o1"), Record.of(x="o2")]
    True
    """
    universe = tuple(sorted(model.objects() if objects is None else set(objects), key=repr))
    return _Enumerator(model, universe).values(t, ())


class _Enumerator:
    def __init__(self, model: Model, universe: tuple[Hashable, ...]) -> None:
        self.model = model
        self.universe = universe

    def values(self, t: Type, frames: tuple[Frame, ...]) -> Iterator[Value]:
        match t:
            case BasicType(name):
                members = self.model.basic.get(name)
                pool = self.universe if members is None else sorted(members, key=repr)
                yield from pool
            case Singleton(base, term):
                v = evaluate_term(term, frames)
                if v is not MISSING and of_type(v, base, self.model, context=frames):
                    yield v
            case PType(pred, args):
                objs = tuple(evaluate_term(a, frames) for a in args)
                if all(o is not MISSING for o in objs) and self.model.holds(pred, objs):
                    yield Proof(pred, objs)
            case RecordType():
                yield from self.records(t, frames)
            case MeetType(left, right):
                for v in self.values(left, frames):
                    if of_type(v, right, self.model, context=frames):
                        yield v
            case JoinType(left, right):
                seen: list[Value] = []
                for v in (*self.values(left, frames), *self.values(right, frames)):
                    if v not in seen:
                        seen.append(v)
                        yield v
            case Bottom():
                pass
            case MergeType() | Application():
                reduced = normalise(t)
                if isinstance(reduced, (MergeType, Application)):
                    raise TTRError(f"{t} does not reduce to a type of objects")
                yield from self.values(reduced, frames)
            case Top() | ListType() | FunctionType() | Lambda() | Var():
                raise TTRError(f"the witnesses of {t} are not a finite set of records")

    def records(self, t: RecordType, frames: tuple[Frame, ...]) -> Iterator[Record]:
        order = _dependency_order(t)

        def fill(k: int, done: tuple[tuple[str, Value], ...]) -> Iterator[Record]:
            if k == len(order):
                yield Record(done)
                return
            f = order[k]
            here = frames + ((t, Record(done)),)
            for v in self.values(f.type, here):
                yield from fill(k + 1, done + ((f.label, v),))

        for r in fill(0, ()):
            yield Record(tuple((label, r[label]) for label in t.labels))


def _dependency_order(t: RecordType) -> list[Field]:
    """``t``'s fields, each after the fields its type reads (stable otherwise)."""
    reads = {f.label: path_heads(f.type) & t.index.keys() - {f.label} for f in t.fields}
    out: list[Field] = []
    placed: set[str] = set()
    pending = list(t.fields)
    while pending:
        ready = [f for f in pending if reads[f.label] <= placed]
        if not ready:
            names = ", ".join(f.label for f in pending)
            raise TTRError(f"the fields {names} of {t} read one another in a circle")
        for f in ready:
            out.append(f)
            placed.add(f.label)
        pending = [f for f in pending if f.label not in placed]
    return out


def record_of(t: RecordType) -> Record:
    """The record ``t`` pins down when every field is manifest or a ptype: manifest values
    (read through the fields they name), canonical proofs for ptypes, nested record types
    recursively. Raises :class:`~ttr.errors.TTRError` for a field whose value ``t`` leaves
    open.

    >>> from ttr.parse import parse
    >>> record_of(parse("[x : e]"))
    Traceback (most recent call last):
    ...
    ttr.errors.TTRError: the field x : e leaves its value open
    """
    return _pinned(t, ())


def _pinned(t: RecordType, frames: tuple[Frame, ...]) -> Record:
    done: tuple[tuple[str, Value], ...] = ()
    for f in _dependency_order(t):
        here = frames + ((t, Record(done)),)
        ft = f.type
        value: Value
        if isinstance(ft, Singleton):
            value = evaluate_term(ft.value, here)
        elif isinstance(ft, PType):
            value = Proof(ft.pred, tuple(evaluate_term(a, here) for a in ft.args))
        elif isinstance(ft, RecordType):
            value = _pinned(ft, here)
        else:
            raise TTRError(f"the field {f} leaves its value open")
        if value is MISSING or (isinstance(value, Proof) and MISSING in value.args):
            raise TTRError(f"the field {f} reads a value that is not there")
        done += ((f.label, value),)
    by_label = dict(done)
    return Record(tuple((label, by_label[label]) for label in t.labels))
