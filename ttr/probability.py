"""Probabilistic judgements: the probability that a value is of a type (probabilistic TTR).

Cooper, Dobnik, Lappin & Larsson (2015), *Probabilistic type theory and natural language
semantics*: a judgement ``a : T`` has a probability ``p(a : T)``. Here the ptypes get their
degrees from the model (its facts, 1, and its judges: a trained classifier, say), basic
types and singletons are decided by the model outright (0 or 1), and the complex types
follow the rules of that paper:

- meet: ``p(a : T1 ∧ T2) = p(a : T1) · p(a : T2 | a : T1)``;
- join: ``p(a : T1 ∨ T2) = p(a : T1) + p(a : T2) - p(a : T1 ∧ T2)``;
- record types: ``p(r : [l1 : T1, ..., ln : Tn]) = Π_i p(r.li : Ti | r.l1 : T1, ...,
  r.l(i-1) : T(i-1))``, a dependent field's type read with the values of the fields before
  it (``p : red(x)`` is ``red(r.x)``);
- ``p(a : ⊤) = 1``, ``p(a : ⊥) = 0``, and ``T1 ⊑ T2`` implies ``p(a : T1) <= p(a : T2)``.

The conditional probabilities need a joint distribution over the atomic judgements; the
one used here is the one classifiers give: distinct atomic ptype judgements are
independent events, and one judgement made twice is one event (so ``p(a : T ∧ T) =
p(a : T)``, and ``red(o1)`` does not count twice when two fields state it). A judgement is
compiled to a Boolean formula over those events and its probability computed exactly
(independent parts multiply; shared events are conditioned on, one at a time).

>>> from ttr.parse import parse
>>> from ttr.judgement import DegreeTable, Model
>>> from ttr.records import Record
>>> m = Model.of(basic={"e": {"o1"}}).with_judge(DegreeTable.of({("red", ("o1",)): 0.8, ("square", ("o1",)): 0.5}))
>>> r = Record.of(x="o1", p="e1", q="e2")
>>> probability(r, parse("[x : e|p==red(x) : t]"), m)
0.8
>>> probability(r, parse("[x : e|p==red(x) : t|q==square(x) : t]"), m)
0.4
>>> probability(r, parse("([x : e|p==red(x) : t] || [x : e|q==square(x) : t])"), m)
0.9
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import TypeAlias

import attrs

from ttr.errors import TTRError
from ttr.judgement import Model
from ttr.of_type import Frame, evaluate_term, of_type
from ttr.records import MISSING, Record, Value
from ttr.substitute import normalise
from ttr.types import (
    Application,
    BasicType,
    Bottom,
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

__all__ = ["conditional_probability", "probability"]

Event: TypeAlias = tuple[str, tuple[Hashable, ...]]
"""An atomic ptype judgement ``pred(args)``, as an event."""


@attrs.frozen
class _Op:
    """A conjunction (``kind == "and"``) or disjunction of formulas."""

    kind: str
    parts: frozenset[Formula]


Formula: TypeAlias = "bool | Event | _Op"


def probability(value: Value, t: Type, model: Model) -> float:
    """``p(value : t)``: the probability that ``value`` is of type ``t`` (see the module
    docstring for the rules). With a model whose degrees are all 0 or 1 (facts, no
    judges) it is ``1.0`` exactly when :func:`ttr.of_type.of_type` holds.

    Raises :class:`~ttr.errors.TTRError` for what :func:`~ttr.of_type.of_type` cannot
    judge either (lambdas, free variables, function types).

    Laws (tests of the same name in ``tests/ttr/test_probability.py``): the meet rule and
    the join rule above; meet is idempotent; independent meets multiply; subtypes are no
    more probable than their supertypes; records follow the chain rule; with 0/1 degrees
    the probability is the boolean judgement.

    >>> from ttr.parse import parse
    >>> probability(Record.of(x="o1"), parse("[x==o2 : e]"), Model.of())
    0.0
    """
    return _Probability(model).of(_Compiler(model).formula(value, t, ()))


def conditional_probability(value: Value, t: Type, given: Type, model: Model) -> float:
    """``p(value : t | value : given)``: ``p(value : t ∧ given) / p(value : given)``
    (0 when ``given`` has probability 0).

    >>> from ttr.parse import parse
    >>> from ttr.judgement import DegreeTable
    >>> m = Model.of().with_judge(DegreeTable.of({("red", ("o1",)): 0.8}))
    >>> red = parse("[x : e|p==red(x) : t]")
    >>> conditional_probability(Record.of(x="o1", p="e"), red, red, m)
    1.0
    """
    compiler = _Compiler(model)
    g = compiler.formula(value, given, ())
    p_given = _Probability(model).of(g)
    if p_given == 0.0:
        return 0.0
    both = _and([compiler.formula(value, t, ()), g])
    return _Probability(model).of(both) / p_given


# ---------------------------------------------------------------------------- formulas


def _and(parts: list[Formula]) -> Formula:
    out: set[Formula] = set()
    for p in parts:
        if p is False:
            return False
        if p is True:
            continue
        if isinstance(p, _Op) and p.kind == "and":
            out |= p.parts
        else:
            out.add(p)
    if not out:
        return True
    return next(iter(out)) if len(out) == 1 else _Op("and", frozenset(out))


def _or(parts: list[Formula]) -> Formula:
    out: set[Formula] = set()
    for p in parts:
        if p is True:
            return True
        if p is False:
            continue
        if isinstance(p, _Op) and p.kind == "or":
            out |= p.parts
        else:
            out.add(p)
    if not out:
        return False
    return next(iter(out)) if len(out) == 1 else _Op("or", frozenset(out))


class _Compiler:
    """``value : t`` as a formula over atomic ptype judgements (events)."""

    def __init__(self, model: Model) -> None:
        self.model = model

    def formula(self, value: Value, t: Type, frames: tuple[Frame, ...]) -> Formula:
        match t:
            case BasicType() | Singleton() | Bottom() | Top():
                return of_type(value, t, self.model, context=frames)
            case PType(pred, args):
                objs = tuple(evaluate_term(a, frames) for a in args)
                if any(o is MISSING for o in objs):
                    return False
                return (pred, objs)
            case RecordType():
                if not isinstance(value, Record):
                    return False
                inner = frames + ((t, value),)
                parts: list[Formula] = []
                for f in t.fields:
                    if f.label not in value:
                        return False
                    parts.append(self.formula(value[f.label], f.type, inner))
                return _and(parts)
            case ListType(element):
                if not isinstance(value, tuple):
                    return False
                return _and([self.formula(v, element, frames) for v in value])
            case MeetType(left, right):
                return _and([self.formula(value, left, frames), self.formula(value, right, frames)])
            case JoinType(left, right):
                return _or([self.formula(value, left, frames), self.formula(value, right, frames)])
            case MergeType() | Application():
                reduced = normalise(t)
                if isinstance(reduced, (MergeType, Application)):
                    raise TTRError(
                        f"cannot judge against {t}: it does not reduce to a type of objects"
                    )
                return self.formula(value, reduced, frames)
            case FunctionType() | Lambda() | Var():
                return of_type(value, t, self.model, context=frames)  # (raises TTRError)


class _Probability:
    """The exact probability of a formula whose events are independent."""

    def __init__(self, model: Model) -> None:
        self.model = model
        self.memo: dict[Formula, float] = {}
        self.degrees: dict[Event, float] = {}

    def degree(self, e: Event) -> float:
        d = self.degrees.get(e)
        if d is None:
            d = min(1.0, max(0.0, self.model.degree(*e)))
            self.degrees[e] = d
        return d

    def of(self, f: Formula) -> float:
        if isinstance(f, bool):
            return 1.0 if f else 0.0
        if not isinstance(f, _Op):
            return self.degree(f)
        hit = self.memo.get(f)
        if hit is None:
            hit = self._compound(f)
            self.memo[f] = hit
        return hit

    def _compound(self, f: _Op) -> float:
        kind, parts = f.kind, f.parts
        groups = _independent(parts)
        if len(groups) > 1:
            ps = [self.of(_and(g) if kind == "and" else _or(g)) for g in groups]
            if kind == "and":
                return _product(ps)
            return 1.0 - _product([1.0 - p for p in ps])
        e = _most_shared(parts)
        d = self.degree(e)
        high = self.of(_assign(f, e, True)) if d > 0.0 else 0.0
        low = self.of(_assign(f, e, False)) if d < 1.0 else 0.0
        return d * high + (1.0 - d) * low


def _product(ps: list[float]) -> float:
    out = 1.0
    for p in ps:
        out *= p
    return out


def _events(f: Formula, out: dict[Event, int]) -> None:
    if isinstance(f, bool):
        return
    if not isinstance(f, _Op):
        out[f] = out.get(f, 0) + 1
        return
    for p in f.parts:
        _events(p, out)


def _independent(parts: frozenset[Formula]) -> list[list[Formula]]:
    """The parts grouped so that no two groups share an event."""
    groups: list[tuple[set[Event], list[Formula]]] = []
    for p in sorted(parts, key=repr):
        evs: dict[Event, int] = {}
        _events(p, evs)
        mine = set(evs)
        merged = [g for g in groups if g[0] & mine]
        for g in merged:
            groups.remove(g)
            mine |= g[0]
        members = [p] + [x for g in merged for x in g[1]]
        groups.append((mine, members))
    return [g[1] for g in groups]


def _most_shared(parts: frozenset[Formula]) -> Event:
    counts: dict[Event, int] = {}
    for p in parts:
        _events(p, counts)
    return max(sorted(counts, key=repr), key=counts.__getitem__)


def _assign(f: Formula, e: Event, truth: bool) -> Formula:
    if isinstance(f, bool):
        return f
    if not isinstance(f, _Op):
        return truth if f == e else f
    sub = [_assign(p, e, truth) for p in f.parts]
    return _and(sub) if f.kind == "and" else _or(sub)
