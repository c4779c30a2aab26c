"""Learning from dialogue: a training instance is a pair (object, record type).

The record type ``T`` agreed in the dialogue is decomposed into its atomic types
``T1 ... Tn`` (meet of the ``Ti`` = ``T``, paper "Integration"), and each judgement
``o : Ti`` about the object updates the classifier that grounds ``Ti``. Two notations of an
atomic judgement are understood:

- a ptype over the object: ``[x==o1 : e|p==red(x) : t]`` is ``red(o1)``;
- DyLan's attribute-learning form, where the concept is a manifest ``cn`` value:
  ``[head==o1 : e|pred==red : cn|p1==subj(pred, head) : t|p2==color(pred) : t]`` is
  ``red(o1)``, and ``color(pred)`` (a ptype over a concept, not over an object) says that
  ``red`` is a colour: a *category* fact, recorded in the classifier set's ontology.

The object a judgement is about is the field ``head`` if present, else the only field of
type ``e``; an unrestricted ``x : e`` stands for the instance's object.

**Negative evidence** (which negatives are used, exactly):

1. explicit rejection: ``learn(..., positive=False)`` for a rejected "is this red?" makes
   the object a negative example of the rejected atomic type. If the rejected record type
   holds several atomic types about the object ("is this a red square?" - "no"), the
   rejection does not say which one is false, so nothing is learned from it (the returned
   :class:`Update` list is empty);
2. exclusion within a category: when ``c(o)`` is learned positively and ``c``'s category is
   known (``red`` is a ``color``), the object is also a negative example of every other
   concept known to be of that category (trained already or only declared with
   ``set_category``) (an object has one colour and one shape). Concepts with
   no known category get no implied negatives. A concept is never a negative example on
   the same update that makes it positive.

No other negatives are assumed (no closed world over all concepts: ``[p==red(x)]`` says
nothing about shapes).

>>> import numpy as np
>>> from ttr.types import RecordType, Singleton, PType, Path, Const, E, T, CN
>>> from grounding.classifiers import ClassifierSet
>>> cs = ClassifierSet()
>>> red = RecordType.of(("head", Singleton(E, Const("o1"))), ("pred", Singleton(CN, Const("red"))),
...                     ("p1", PType("subj", (Path.of("pred"), Path.of("head")))),
...                     ("p2", PType("color", (Path.of("pred"),))))
>>> atomic_judgements(red)
(Judgement(concept='red', obj='o1'),)
>>> categories(red)
{'red': 'color'}
>>> learn(cs, np.ones(4), red)
(Update(concept='red', positive=True),)
>>> cs.category("red")
'color'
>>> cs.set_category("blue", "color")
>>> blue = RecordType.of(("x", E), ("p", PType("blue", (Path.of("x"),))))
>>> learn(cs, np.zeros(4), blue)
(Update(concept='blue', positive=True), Update(concept='red', positive=False))
>>> learn(cs, np.ones(4), blue, positive=False)
(Update(concept='blue', positive=False),)
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping

import attrs
import numpy as np

from grounding.classifiers import ClassifierSet
from grounding.errors import GroundingError
from ttr.types import (
    BasicType,
    Const,
    PType,
    RecordType,
    Singleton,
    Term,
    Type,
)

__all__ = ["Judgement", "Update", "atomic_judgements", "categories", "learn", "update"]

# Ptypes of DyLan's attribute-learning grammar that are bookkeeping, not perception.
_STRUCTURAL = frozenset({"subj", "class", "question", "obj", "attr", "WH"})
_SUBJ = "subj"
_OBJECT_TYPES = frozenset({"e", "Ind"})


@attrs.frozen
class Judgement:
    """``obj : concept``; ``obj`` is the object's name, or the label standing for it."""

    concept: str
    obj: Hashable


@attrs.frozen
class Update:
    """One classifier update made by :func:`learn`."""

    concept: str
    positive: bool


@attrs.frozen
class _Value:
    """What a term denotes inside a record type: an object, a concept, or unknown."""

    kind: str  # "object" | "concept" | "other"
    name: Hashable


def _flat_fields(rt: RecordType, prefix: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Type]]:
    out: list[tuple[tuple[str, ...], Type]] = []
    for f in rt.fields:
        path = prefix + (f.label,)
        if isinstance(f.type, RecordType):
            out.extend(_flat_fields(f.type, path))
        else:
            out.append((path, f.type))
    return out


def _resolve(term: Term, index: Mapping[tuple[str, ...], Type], depth: int = 0) -> _Value:
    from ttr.types import Apply, Path

    match term:
        case Const(name):
            return _Value("const", name)
        case Path(labels):
            ty = index.get(labels)
            if ty is None or depth > 20:
                return _Value("other", ".".join(labels))
            match ty:
                case Singleton(base, value):
                    inner = _resolve(value, index, depth + 1)
                    if inner.kind == "const":
                        return _Value(_kind_of(base), inner.name)
                    return inner
                case BasicType(name) if name in _OBJECT_TYPES:
                    return _Value("object", ".".join(labels))
                case BasicType("cn"):
                    return _Value("concept-var", ".".join(labels))
                case _:
                    return _Value("other", ".".join(labels))
        case Apply():
            return _Value("other", str(term))
    return _Value("other", str(term))  # pragma: no cover - Term is closed


def _kind_of(base: Type) -> str:
    match base:
        case BasicType(name) if name in _OBJECT_TYPES:
            return "object"
        case BasicType("cn"):
            return "concept"
        case _:
            return "other"


def _ptypes(rt: RecordType) -> tuple[list[PType], dict[tuple[str, ...], Type]]:
    flat = _flat_fields(rt)
    index = dict(flat)
    # Paths inside a nested record type may also be written relative to it.
    for path, ty in flat:
        for k in range(1, len(path)):
            index.setdefault(path[k:], ty)
    return [ty for _, ty in flat if isinstance(ty, PType)], index


def atomic_judgements(rt: RecordType) -> tuple[Judgement, ...]:
    """The perceptual atomic judgements ``concept(obj)`` in ``rt``, in field order.

    A unary ptype over an object (``red(x)``) and DyLan's ``subj(pred, x)`` with a manifest
    concept ``pred==red : cn`` both count; ptypes over concepts (``color(pred)``) and the
    grammar's bookkeeping (``question``, ``class``) do not. Duplicates are dropped.
    """
    ptypes, index = _ptypes(rt)
    out: list[Judgement] = []
    for p in ptypes:
        args = [_resolve(a, index) for a in p.args]
        j: Judgement | None = None
        if p.pred == _SUBJ and len(args) == 2:
            concept, obj = args
            if concept.kind in ("concept", "const") and obj.kind == "object":
                j = Judgement(str(concept.name), obj.name)
        elif p.pred not in _STRUCTURAL and len(args) == 1 and args[0].kind in ("object", "const"):
            j = Judgement(p.pred, args[0].name)
        if j is not None and j not in out:
            out.append(j)
    return tuple(out)


def categories(rt: RecordType) -> dict[str, str]:
    """Category facts in ``rt``: ``color(pred)`` with ``pred==red : cn`` gives ``red -> color``."""
    ptypes, index = _ptypes(rt)
    out: dict[str, str] = {}
    for p in ptypes:
        if p.pred in _STRUCTURAL or len(p.args) != 1:
            continue
        v = _resolve(p.args[0], index)
        if v.kind == "concept":
            out[str(v.name)] = p.pred
    return out


def _subject(rt: RecordType) -> Hashable | None:
    index = dict(_flat_fields(rt))
    if ("head",) in index:
        v = _resolve_label("head", index)
        if v.kind == "object":
            return v.name
    objects = [
        _resolve_label(".".join(path), index).name
        for path, ty in index.items()
        if _kind_of(ty.base if isinstance(ty, Singleton) else ty) == "object"
    ]
    distinct = list(dict.fromkeys(objects))
    return distinct[0] if len(distinct) == 1 else None


def _resolve_label(label: str, index: Mapping[tuple[str, ...], Type]) -> _Value:
    from ttr.types import Path

    return _resolve(Path.of(label), index)


def update(
    classifiers: ClassifierSet,
    x: np.ndarray,
    positives: Iterable[str] = (),
    negatives: Iterable[str] = (),
) -> tuple[Update, ...]:
    """Update with explicit positive and negative concepts for one object ``x``, adding the
    category exclusions described in the module docstring."""
    pos = list(dict.fromkeys(positives))
    neg = [c for c in dict.fromkeys(negatives) if c not in pos]
    for c in pos:
        cat = classifiers.category(c)
        if cat is not None:
            neg.extend(o for o in classifiers.in_category(cat) if o not in pos and o not in neg)
    row = np.atleast_2d(x)
    done: list[Update] = []
    for c in pos:
        classifiers.learn(c, row, [True])
        done.append(Update(c, True))
    for c in neg:
        classifiers.learn(c, row, [False])
        done.append(Update(c, False))
    return tuple(done)


def learn(
    classifiers: ClassifierSet,
    x: np.ndarray,
    rt: RecordType,
    *,
    positive: bool = True,
    obj: Hashable | None = None,
) -> tuple[Update, ...]:
    """Learn from the training instance ``(x, rt)``: ``x`` is the object's feature vector,
    ``rt`` the record type established for it (``positive=False``: it was rejected).

    The judgements used are those about ``obj`` (default: ``rt``'s ``head``, else its only
    object); category facts in ``rt`` are recorded first. Returns the updates made.
    """
    if not isinstance(rt, RecordType):
        raise GroundingError(f"a training instance needs a record type, got {type(rt).__name__}")
    for concept, cat in categories(rt).items():
        classifiers.set_category(concept, cat)
    subject = obj if obj is not None else _subject(rt)
    concepts = [j.concept for j in atomic_judgements(rt) if subject is None or j.obj == subject]
    if positive:
        return update(classifiers, x, positives=concepts)
    if len(concepts) != 1:
        return ()
    return update(classifiers, x, negatives=concepts)

