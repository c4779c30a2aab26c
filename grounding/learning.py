"""Learning from dialogue: a training instance is a pair (object, record type).

The record type ``T`` agreed in the dialogue is decomposed into its atomic types
``T1 ... Tn`` (meet of the ``Ti`` = ``T``, paper "Integration"), and each judgement
``o : Ti`` about the object updates the classifier that grounds ``Ti``. Two notations of an
atomic judgement are understood:

- a ptype over the object: ``[x==o1 : e|p==red(x) : t]`` is ``red(o1)``;
- DyLan's attribute-learning form, where the concept is a manifest ``cn`` value:
  ``[head==o1 : e|pred==red : cn|p1==subj(pred, head) : t|p2==color(pred) : t]`` is
  ``red(o1)``, and ``color(pred)`` (a ptype over a concept, not over an object) says that
  ``red`` is a colour: a *category* fact, recorded in the classifier set's ontology;
- our grammar ``lexicon/english``, read in its predicative form
  (:func:`grounding.scene.predicative`: the copula ``eq`` identifies its subject and
  object, ``this`` is the object in focus): "this is a red square",
  ``[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p4==red(x2) : t|p5==color(p4) : t|
  x1==this : e|e1==eq : es|...|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]``, with ``o1`` in
  focus is ``red(o1)`` and ``square(o1)``; ``shape(pred1)`` and ``color(p4)`` (a ptype
  over the proof of a property) say that ``square`` is a shape and ``red`` a colour.
  A negated statement ("this is not red") is learned as a rejection.

The decomposition is :func:`ttr.decompose.atomic_types`; this module only sorts its
atomic types into perceptual judgements and category facts. The object a judgement is
about is the field ``head`` if present, else the only object (field of type ``e``); an
unrestricted ``x : e`` stands for the instance's object.

**Negative evidence** (which negatives are used, exactly; the setting is
:attr:`grounding.classifiers.ClassifierSettings.negatives`):

1. what the dialogue says (``negatives="dialogue"``, the default): a rejection,
   ``learn(..., positive=False)`` for a rejected "is this red?", makes the object a
   negative example of the rejected atomic type. If the rejected record type holds several
   atomic types about the object ("is this a red square?" - "no"), the rejection does not
   say which one is false, so nothing is learned from it alone (the returned
   :class:`Update` list is empty); :func:`evidence` reads a whole dialogue, where "no, a
   blue square" after "this is a red square" leaves ``red`` as the one rejected;
2. category exclusion (``negatives="category"``, an option): when ``c(o)`` is learned
   positively and ``c``'s category is known (``red`` is a ``color``), the object is also a
   negative example of every other concept known to be of that category (trained already
   or only declared with ``set_category``): an object has one colour and one shape.
   Concepts with no known category get no implied negatives. A concept is never a negative
   example on the same update that makes it positive.

No other negatives are assumed (no closed world over all concepts: ``[p==red(x)]`` says
nothing about shapes). The default follows the paper, which learns "individual binary
classifiers for each visual attribute" and assumes no category groupings; exclusion turns
every agreed label into full supervision of its category.

>>> import numpy as np
>>> from ttr.types import RecordType, Singleton, PType, Path, Const, E, CN
>>> from grounding.classifiers import ClassifierSet, ClassifierSettings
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
(Update(concept='blue', positive=True),)
>>> learn(cs, np.ones(4), blue, positive=False)
(Update(concept='blue', positive=False),)
>>> excluding = ClassifierSet(ClassifierSettings(negatives="category"))
>>> for c in ("red", "blue"):
...     excluding.set_category(c, "color")
>>> learn(excluding, np.zeros(4), blue)
(Update(concept='blue', positive=True), Update(concept='red', positive=False))
>>> from ttr import parse
>>> this_is_a_red_square = parse("[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|"
...     "p4==red(x2) : t|p5==color(p4) : t|x1==this : e|e1==eq : es|head==e1 : es|"
...     "p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")
>>> atomic_judgements(this_is_a_red_square, focus="o1")
(Judgement(concept='square', obj='o1'), Judgement(concept='red', obj='o1'))
>>> categories(this_is_a_red_square)
{'square': 'shape', 'red': 'color'}
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping

import attrs
import numpy as np

from grounding.classifiers import ClassifierSet
from grounding.errors import GroundingError
from grounding.scene import EQ, predicative
from ttr.decompose import BASIC, PTYPE, AtomicJudgement, atomic_types
from ttr.errors import TTRError
from ttr.types import Apply, Const, Path, PType, RecordType, Singleton, Term

__all__ = [
    "Evidence",
    "Judgement",
    "Update",
    "atomic_judgements",
    "attribute_nouns",
    "categories",
    "evidence",
    "learn",
    "update",
]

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


def _obj_name(term: Term) -> Hashable:
    match term:
        case Const(name):
            return name
        case Path(labels):
            return ".".join(labels)
        case _:
            return str(term)


def _analyse(
    rt: RecordType, focus: Hashable | None = None
) -> tuple[tuple[AtomicJudgement, ...], dict[Term, str]]:
    """The atomic types (:func:`ttr.decompose.atomic_types`) of ``rt`` in predicative form
    (``this`` bound to ``focus``) and the basic sort of each term they mention
    (``o1 -> e``, ``red -> cn``)."""
    try:
        js = atomic_types(predicative(rt, focus=focus).record_type)
    except TTRError as exc:
        raise GroundingError(f"cannot learn from {rt}: {exc}") from None
    sorts = {j.args[0]: j.pred for j in js if j.sort == BASIC and j.args}
    return js, sorts


def _is_object(term: Term, sorts: Mapping[Term, str]) -> bool:
    sort = sorts.get(term)
    return sort in _OBJECT_TYPES or (sort is None and isinstance(term, Const))


def _is_concept(term: Term, sorts: Mapping[Term, str]) -> bool:
    return isinstance(term, Const) and sorts.get(term) == "cn"


def atomic_judgements(rt: RecordType, *, focus: Hashable | None = None) -> tuple[Judgement, ...]:
    """The perceptual atomic judgements ``concept(obj)`` in ``rt``, in field order.

    Built on :func:`ttr.decompose.atomic_types`. A unary ptype over an object
    (``red(x)``), DyLan's ``subj(pred, x)`` with a manifest concept ``pred==red : cn`` and
    DyLan 2017's functional ``pred==square(x) : cn`` all count; ptypes over concepts
    (``color(pred)``) and the grammar's bookkeeping (``question``, ``class``) do not.
    ``lexicon/english``'s copula is read predicatively first, with ``this`` bound to
    ``focus`` (:func:`grounding.scene.predicative`); the value side ``o`` of its
    ``eq(s, o)`` (a wh-question's colour ``x1``) is an attribute value, not an object, so
    its class ``color(x1)`` is no perceptual judgement. Duplicates are dropped.
    """
    js, sorts = _analyse(rt, focus)
    values = {j.args[1] for j in js if j.sort == PTYPE and j.pred == EQ and len(j.args) == 2}
    sorts = {t: s for t, s in sorts.items() if t not in values}
    sorts.update({v: "value" for v in values})
    out: list[Judgement] = []
    for j in js:
        found: Judgement | None = None
        if j.sort == PTYPE and j.pred == _SUBJ and len(j.args) == 2:
            concept, obj = j.args
            if _is_concept(concept, sorts) and _is_object(obj, sorts):
                found = Judgement(str(_obj_name(concept)), _obj_name(obj))
        elif j.sort == PTYPE and j.pred not in _STRUCTURAL and len(j.args) == 1:
            if _is_object(j.args[0], sorts):
                found = Judgement(j.pred, _obj_name(j.args[0]))
        elif j.sort == "cn" and len(j.args) == 1 and _is_object(j.args[0], sorts):
            found = Judgement(j.pred, _obj_name(j.args[0]))
        if found is not None and found not in out:
            out.append(found)
    return tuple(out)


def categories(rt: RecordType) -> dict[str, str]:
    """Category facts in ``rt``: ``color(pred)`` with ``pred==red : cn`` gives
    ``red -> color``, and so does ``lexicon/english``'s ``color(p)`` with ``p==red(x) : t``
    (a class over the proof of a property)."""
    js, sorts = _analyse(rt)
    props = {
        f.label: f.type.pred
        for f in predicative(rt).record_type.fields
        if isinstance(f.type, PType) and len(f.type.args) == 1 and f.type.pred not in _STRUCTURAL
    }
    out: dict[str, str] = {}
    for j in js:
        if j.sort != PTYPE or j.pred in _STRUCTURAL or len(j.args) != 1:
            continue
        arg = j.args[0]
        if _is_concept(arg, sorts):
            out[str(_obj_name(arg))] = j.pred
        elif isinstance(arg, Path) and len(arg.labels) == 1 and arg.labels[0] in props:
            out[props[arg.labels[0]]] = j.pred
    return out


def _head(rt: RecordType) -> Hashable | None:
    """What ``head`` denotes: followed through manifest fields to a constant or a label."""
    label, seen = "head", set()
    while label in rt and label not in seen:
        seen.add(label)
        t = rt.get(label)
        if not isinstance(t, Singleton):
            return label
        match t.value:
            case Const(name):
                return name
            case Path(labels) if len(labels) == 1:
                label = labels[0]
            case _:
                return None
    return label if seen else None


def _subject(rt: RecordType) -> Hashable | None:
    head = _head(rt)
    if head is not None:
        return head
    _, sorts = _analyse(rt)
    objects = list(dict.fromkeys(_obj_name(t) for t, s in sorts.items() if s in _OBJECT_TYPES))
    return objects[0] if len(objects) == 1 else None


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
    if classifiers.settings.negatives == "category":
        for c in pos:
            cat = classifiers.category(c)
            if cat is not None:
                neg.extend(o for o in classifiers.in_category(cat) if o not in pos and o not in neg)
    labels = {c: True for c in pos} | {c: False for c in neg}
    classifiers.learn_many(np.atleast_2d(x)[0], labels)
    return tuple(Update(c, y) for c, y in labels.items())


def learn(
    classifiers: ClassifierSet,
    x: np.ndarray,
    rt: RecordType,
    *,
    positive: bool = True,
    obj: Hashable | None = None,
    focus: Hashable | None = None,
) -> tuple[Update, ...]:
    """Learn from the training instance ``(x, rt)``: ``x`` is the object's feature vector,
    ``rt`` the record type established for it (``positive=False``: it was rejected).

    ``rt`` is read predicatively with ``this`` bound to ``focus``
    (:func:`grounding.scene.predicative`); a negated reading ("this is not red") counts as
    rejected. The judgements used are those about ``obj`` (default: ``focus``, else
    ``rt``'s ``head``, else its only object); category facts in ``rt`` are recorded first.
    Returns the updates made.
    """
    if not isinstance(rt, RecordType):
        raise GroundingError(f"a training instance needs a record type, got {type(rt).__name__}")
    reading = predicative(rt, focus=focus)
    if reading.negated:
        positive = not positive
    nrt = reading.record_type
    for concept, cat in categories(nrt).items():
        classifiers.set_category(concept, cat)
    subject = obj if obj is not None else focus if focus is not None else _subject(nrt)
    concepts = [j.concept for j in atomic_judgements(nrt) if subject is None or j.obj == subject]
    if positive:
        return update(classifiers, x, positives=concepts)
    if len(concepts) != 1:
        return ()
    return update(classifiers, x, negatives=concepts)



def attribute_nouns(rt: RecordType) -> frozenset[str]:
    """The attribute nouns of ``rt``: a ``cn`` predicate marked by the grammar's ``attr``
    ("what shape is this?": ``pred==shape(x) : cn|attr(pred)``) names the attribute asked
    about, not a property of the object, so it is no perceptual judgement.

    >>> from ttr import parse
    >>> sorted(attribute_nouns(parse("[x : e|pa==shape(x) : cn|pat==attr(pa) : t]")))
    ['shape']
    """
    marked = {
        label
        for f in rt.fields
        if isinstance(f.type, PType) and f.type.pred == "attr" and f.type.args
        for label in [_label_of(f.type.args[0])]
        if label is not None
    }
    return frozenset(
        f.type.value.functor
        for f in rt.fields
        if f.label in marked and isinstance(f.type, Singleton) and isinstance(f.type.value, Apply)
    )


def _label_of(term: Term) -> str | None:
    return term.labels[0] if isinstance(term, Path) and len(term.labels) == 1 else None


@attrs.frozen
class Evidence:
    """What a dialogue's established clauses say about the object in focus: the concepts
    it judged positively, those it judged negatively, and the category facts it stated."""

    positives: tuple[str, ...]
    negatives: tuple[str, ...]
    categories: tuple[tuple[str, str], ...]


def evidence(clauses: Iterable[RecordType], *, focus: Hashable) -> Evidence:
    """The evidence about ``focus`` in ``clauses`` (the record types a dialogue
    established, in order): every atomic judgement of an accepted clause is positive; a
    rejected (negated) clause ``not (c1 and ... and cn)`` is negative evidence for the one
    ``ci`` left when the others are positive in the same dialogue (``not (red and
    square)`` with ``square`` gives ``not red``; a rejected single judgement is the case
    ``n = 1``). A rejected conjunction of which two or more are not established says
    nothing about any one of them. Attribute nouns (:func:`attribute_nouns`) are no
    judgements.

    Law (``test_evidence_does_not_depend_on_the_order_of_the_clauses``): the sets of
    positives, negatives and category facts are the same in any order of ``clauses``
    (clauses that agree on each concept's category; else the first stated is kept).

    "this is a red square" rejected, "this is a blue square" established
    (``lexicon/english``'s record types):

    >>> from ttr import parse
    >>> def this_is(colour, neg=""):
    ...     return parse(f"[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|"
    ...                  f"p4=={colour}(x2) : t|p5==color(p4) : t|x1==this : e|e1==eq : es|"
    ...                  f"head==e1 : es|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t{neg}]")
    >>> evidence([this_is("red")], focus="o1").positives
    ('square', 'red')
    >>> e = evidence([this_is("red", "|p7==neg(e1) : t"), this_is("blue")], focus="o1")
    >>> e.positives, e.negatives
    (('square', 'blue'), ('red',))
    >>> evidence([this_is("red", "|p7==neg(e1) : t")], focus="o1").negatives
    ()
    """
    positives: list[str] = []
    rejected: list[list[str]] = []
    cats: dict[str, str] = {}
    for rt in clauses:
        if not isinstance(rt, RecordType):
            raise GroundingError(f"a clause is a record type, got {type(rt).__name__}")
        reading = predicative(rt, focus=focus)
        nouns = attribute_nouns(rt)
        nrt = reading.record_type
        for concept, cat in categories(nrt).items():
            cats.setdefault(concept, cat)
        concepts = [
            j.concept for j in atomic_judgements(nrt) if j.obj == focus and j.concept not in nouns
        ]
        if reading.negated:
            rejected.append(concepts)
        else:
            positives.extend(c for c in concepts if c not in positives)
    negatives: list[str] = []
    for concepts in rejected:
        left = [c for c in dict.fromkeys(concepts) if c not in positives]
        if len(left) == 1 and left[0] not in negatives:
            negatives.append(left[0])
    return Evidence(tuple(positives), tuple(negatives), tuple(cats.items()))
