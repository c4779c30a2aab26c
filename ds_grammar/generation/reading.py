r"""What a compiled action says, read off its syntax tree (never its printed form): the
ways through its IF/THEN/ELSE, the names its formulas put, whether it can change a tree,
whether its individual is whoever speaks, and which of the labels it puts no condition of
the grammar ever reads.

Actions are :mod:`ds_grammar.engine.actions` values; formulas are ``ttr`` types.

>>> from ds_grammar.grammar.readers import read_action
>>> a = read_action(["IF ?ty(e)", "THEN put(ty(e))", "ttrput([x==red : e|p==color(x) : t])",
...                  "ELSE abort"])
>>> sorted(formula_names(a)), is_idle(a), len(ways(a))
(['color', 'red'], False, 1)
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Any

import attrs

from ds_grammar.engine import labels as EL
from ds_grammar.engine.actions import Abort, DoNothing, IfThenElse, Put, TTRPut
from ds_grammar.engine.effects import Conjoin
from ds_grammar.grammar import syntax as S
from ttr.types import Apply, BasicType, Const, PType, RecordType, Singleton, Type

__all__ = ["Test", "effects", "formula_names", "inert", "is_idle", "label_tests", "leaves",
           "mask", "names", "personal_values", "puts_speaker", "ways"]

Test = tuple[str, tuple[str | None, ...]]
"""A predicate label a condition reads: its functor and arguments (None: any value)."""


def children(x: Any) -> Iterator[Any]:
    """The values directly inside ``x``: the items of a tuple, the fields of an attrs
    value that take part in its equality (not its caches)."""
    if isinstance(x, (tuple, list)):
        yield from x
    elif attrs.has(type(x)):
        for a in attrs.fields(type(x)):
            if a.eq:
                yield getattr(x, a.name)


def _walk(x: Any) -> Iterator[Any]:
    yield x
    for c in children(x):
        yield from _walk(c)


def leaves(x: Any) -> Iterator[str]:
    """Every string inside ``x``: names, labels, feature names."""
    for v in _walk(x):
        if isinstance(v, str):
            yield v


def names(x: Any) -> frozenset[str]:
    """The lower-case identifiers inside ``x`` (not metavariables ``X``, not ``+Q``)."""
    return frozenset(s for s in leaves(x) if s[:1].islower() and s.isidentifier())


def ways(action: Any) -> list[list[Any]]:
    """Every way through an IF/THEN/ELSE that does not abort: its effects in order (an
    empty branch fails, as DyLan's)."""
    if not isinstance(action, IfThenElse):
        return [[action]]
    return _branch(action.then) + _branch(action.else_)


def _branch(effects_: Sequence[Any]) -> list[list[Any]]:
    if not effects_:
        return []
    paths: list[list[Any]] = [[]]
    for e in effects_:
        if isinstance(e, IfThenElse):
            paths = [p + q for p in paths for q in ways(e)]
        elif isinstance(e, Abort):
            return []
        else:
            paths = [p + [e] for p in paths]
    return paths


def effects(action: Any) -> Iterator[Any]:
    """Every atomic effect of an action, on every branch."""
    if isinstance(action, IfThenElse):
        for e in (*action.then, *action.else_):
            yield from effects(e)
    else:
        yield action


def is_idle(action: Any) -> bool:
    """Every effect of every branch is ``do_nothing`` or ``abort``: the tree never
    changes."""
    return all(isinstance(e, (DoNothing, Abort)) for e in effects(action))


def _formulas(x: Any) -> Iterator[Type]:
    """The formulas an effect puts (``ttrput``, ``conjoin``, ``put(fo(..))``)."""
    match x:
        case TTRPut(formula=f) | Conjoin(formula=f) | Put(label=EL.Fo(formula=f)):
            if not isinstance(f, EL.Meta):
                yield f
        case _:
            pass


def _record_types(x: Any) -> Iterator[RecordType]:
    for e in effects(x):
        for f in _formulas(e):
            for v in _walk(f):
                if isinstance(v, RecordType):
                    yield v


def formula_names(x: Any) -> frozenset[str]:
    """The names the formulas of an action (or effect) put as values: manifest
    constants (``x==red : e``), applied functors (``pred==square(x) : cn``) and predicates
    (``p==color(x) : t``); metavariables (``x==X : e``) left out."""
    out: set[str] = set()
    for rt in _record_types(x):
        for f in rt.fields:
            match f.type:
                case Singleton(value=Const(name=n)) | Singleton(value=Apply(functor=n)) \
                        | PType(pred=n):
                    if not EL.is_meta_name(n):
                        out.add(n)
                case _:
                    pass
    return frozenset(out)


def _individuals(x: Any) -> Iterator[str]:
    for rt in _record_types(x):
        for f in rt.fields:
            match f.type:
                case Singleton(base=BasicType(name="e"), value=Const(name=n)):
                    yield n
                case _:
                    pass


def puts_speaker(x: Any) -> bool:
    """Some formula has an individual whose value is a metavariable (``x==X : e``, bound
    by a ``Speaker(X)`` / ``Addressee(X)`` condition): whoever speaks or is addressed."""
    return any(EL.is_meta_name(n) for n in _individuals(x))


def personal_values(x: Any) -> frozenset[str]:
    """The literal individuals an action puts (``x==i : e``, the fallback of a speaker's
    pronoun when nobody speaks)."""
    return frozenset(n for n in _individuals(x) if not EL.is_meta_name(n))


# ------------------------------------------------------------------ labels no one reads


def _conditions(x: Any) -> Iterator[Any]:
    """Every condition of an action, nested IFs included."""
    if isinstance(x, IfThenElse):
        yield from x.conditions
        for effect in (*x.then, *x.else_):
            yield from _conditions(effect)
    elif isinstance(x, S.IfThenElse):
        yield from x.conditions
        for action in (*x.then, *x.orelse):
            yield from _conditions(action)
    elif isinstance(x, S.MacroCall):
        for action in x.body:
            yield from _conditions(action)


def label_tests(actions: Iterable[Any]) -> frozenset[Test]:
    """The predicate labels the conditions of ``actions`` (engine actions, or grammar
    syntax for speech-act rules) read, with their arguments (None where a metavariable
    stands)."""
    out: set[Test] = set()
    for a in actions:
        for c in _conditions(a):
            for v in _walk(c):
                match v:
                    case EL.Pred(functor=f, args=args):
                        out.add((f.lower(), tuple(None if isinstance(x, EL.Meta) else x
                                                   for x in args)))
                    case S.PredicateLabel(functor=f, argument=arg):
                        out.add((f.lower(), (arg if isinstance(arg, str) else None,)))
                    case _:
                        pass
    return frozenset(out)


def inert(label: Any, tests: frozenset[Test]) -> bool:
    """A predicate label (``class(of)``) that no condition in ``tests`` can read: a tree
    carrying it parses on exactly as one carrying another value there."""
    if not isinstance(label, EL.Pred):
        return False
    f = label.functor.lower()
    for g, args in tests:
        if g == f and len(args) == len(label.args) and all(
                t is None or t == a for t, a in zip(args, label.args)):
            return False
    return True


def mask(x: Any, hidden: frozenset[str], tests: frozenset[Test]) -> Any:
    """A hashable signature of ``x``: its class and fields, recursively, every name in
    ``hidden`` and every argument of an :func:`inert` label written ``_``; the arguments
    of a label some condition reads are kept even when hidden (``person(s3)`` and
    ``person(pl)`` make "is" and "are" differ)."""
    if isinstance(x, str):
        return "_" if x in hidden else x
    if isinstance(x, EL.Pred):
        if inert(x, tests):
            return ("Pred", x.functor, ("_",) * len(x.args))
        return ("Pred", x.functor, x.args)
    if isinstance(x, (tuple, list)):
        return tuple(mask(v, hidden, tests) for v in x)
    if attrs.has(type(x)):
        return (type(x).__name__, *(mask(getattr(x, a.name), hidden, tests)
                                    for a in attrs.fields(type(x)) if a.eq))
    return x
