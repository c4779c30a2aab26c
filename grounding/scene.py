"""From a scene of individuated objects to the record type that characterises it, and
question answering against it by unification (paper, "Integration" and Fig. 4).

Questions and statements are first read in predicative form (:func:`predicative`, in
:mod:`grounding.reading`, re-exported here).

:func:`describe` turns a scene - the individuated objects, a record ``label -> object`` -
into the record type that maximally characterises it with the atomic types judged (by the
``ttr`` judge protocol, see :mod:`grounding.judge`) at or above a threshold. Three notations:

- ``style="dylan"``, DyLan 2016's attribute-learning grammar's own form, which its parse
  of a question unifies with: ``[x==o1 : e|pred==red : cn|p==subj(pred, x) : t|
  p1==color(pred) : t|...]``, the category field present when the concept's category is
  known;
- ``style="ptype"``: ``[x==o1 : e|p==red(x) : t|...]``;
- ``style="english"`` (default), the conventions of our grammar ``lexicon/english`` (the
  default grammar of ``dsttr parse``) in its *predicative form* (see :func:`predicative`):
  for each concept judged of an object, the property with its class, as "a red square"
  states it, and the object's value of that class, as "it is red" states it:
  ``[x==o1 : e|p==red(x) : t|p1==color(p) : t|x1==red : e|p2==color(x1) : t|
  p3==eq(x, x1) : t|...]``. Categories are written in the grammar's vocabulary,
  :data:`ENGLISH_CATEGORIES` (a data set's ``colour`` column is the grammar's class
  ``color``: the grammar maps both words to ``color``).

:func:`answer` answers a question's record type against a scene's: the deictic ``this`` is
bound to the object in focus, the question is read predicatively, the grammar's
bookkeeping fields (``question(...)``, ``class(...)``, ...) and alias fields
(``head==x5 : e``) are set aside, and the rest is unified with the scene, i.e. a relabelling
``sigma`` of the question's labels is searched for such that ``scene <= sigma(question)``
(``ttr.relabelling.find_relabelling``, the TTR subtype check modulo relabelling). The answer to
a wh-question is what the scene's record type says at the questioned label; a polar
question holds iff the unification succeeds. There is no lookup table: a colour question
finds ``red`` because ``color(pred1)`` in the question can only unify with a field
``color(pred)`` of the scene, whose ``pred`` is manifestly ``red``.

>>> import numpy as np
>>> from ttr.types import RecordType, Field, Singleton, PType, Path, Const, E, CN
>>> from grounding.classifiers import ClassifierSet
>>> from grounding.judge import ClassifierJudge
>>> from grounding.learning import update
>>> cs = ClassifierSet()
>>> for c, g in (("red", "color"), ("blue", "color"), ("square", "shape"), ("circle", "shape")):
...     cs.set_category(c, g)
>>> red_square, blue_circle = np.array([1.0, 0, 1, 0]), np.array([0, 1.0, 0, 1])
>>> for _ in range(30):
...     _ = update(cs, red_square, ["red", "square"]); _ = update(cs, blue_circle, ["blue", "circle"])
>>> judge = ClassifierJudge(cs, {"o1": red_square})
>>> scene = describe({"x": "o1"}, judge, cs.concepts, categories=cs.category, threshold=0.9,
...                  style="dylan")
>>> print(scene)
[x==o1 : e|pred==red : cn|p==subj(pred, x) : t|p1==color(pred) : t|pred1==square : cn|p2==subj(pred1, x) : t|p3==shape(pred1) : t]
>>> print(describe({"x": "o1"}, judge, cs.concepts, threshold=0.9, style="ptype"))
[x==o1 : e|p==red(x) : t|p1==square(x) : t]

"What color is this?" as DyLan parses it (2016 attribute-learning grammar):
``[x5==this : e|pred1 : cn|head==x5 : e|p6==color(pred1) : t|p5==class(pred1) : t|
p15==question(pred1) : t|p9==subj(pred1, x5) : t]``

>>> q = RecordType.of(("x5", Singleton(E, Const("this"))), ("pred1", CN),
...     ("head", Singleton(E, Path.of("x5"))), ("p6", PType("color", (Path.of("pred1"),))),
...     ("p5", PType("class", (Path.of("pred1"),))), ("p15", PType("question", (Path.of("pred1"),))),
...     ("p9", PType("subj", (Path.of("pred1"), Path.of("x5")))))
>>> a = answer(q, scene, focus="o1")
>>> a.holds, a.values
(True, {'pred1': 'red'})
>>> print(a.record_type)
[x5==o1 : e|pred1==red : cn|p6==color(pred1) : t|p9==subj(pred1, x5) : t]

>>> shape_q = RecordType(tuple(f if f.label != "p6" else Field("p6", PType("shape", (Path.of("pred1"),)))
...                            for f in q.fields))
>>> answer(shape_q, scene, focus="o1").values
{'pred1': 'square'}
>>> is_it_blue = RecordType.of(("x", Singleton(E, Const("o1"))), ("pred", Singleton(CN, Const("blue"))),
...                            ("p", PType("subj", (Path.of("pred"), Path.of("x")))))
>>> answer(is_it_blue, scene).holds
False

Our grammar's "what color is this?" against a scene in its conventions:

>>> from ttr import parse
>>> english = describe({"x": "o1"}, judge, cs.concepts, categories=cs.category, threshold=0.9)
>>> print(english)
[x==o1 : e|p==red(x) : t|p1==color(p) : t|x1==red : e|p2==color(x1) : t|p3==eq(x, x1) : t|p4==square(x) : t|p5==shape(p4) : t|x2==square : e|p6==shape(x2) : t|p7==eq(x, x2) : t]
>>> what_color = parse("[p5==question(x1) : t|x1 : e|pred1==color(x1) : cn|p1==attr(pred1) : t|"
...     "x2==this : e|e1==eq : es|head==e1 : es|p2==pres(e1) : t|p3==subj(e1, x2) : t|p4==obj(e1, x1) : t]")
>>> answer(what_color, english, focus="o1").values
{'x1': 'red'}
>>> is_it_blue_en = parse("[p5==question(e1) : t|x2==blue : e|p4==color(x2) : t|x1==this : e|"
...     "e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")
>>> r = predicative(is_it_blue_en, focus="o1")
>>> print(r.record_type)
[x2==blue(x1) : t|p4==color(x2) : t|x1==o1 : e]
>>> r.polar, r.asked
(True, ())
>>> answer(is_it_blue_en, english, focus="o1").holds
False
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from typing import Literal

import attrs

from grounding.errors import GroundingError
from grounding.reading import (
    BOOKKEEPING,
    DEIXIS,
    EQ,
    LOCATIVE,
    QUESTION,
    Reading,
    follow_aliases,
    predicative,
    rename_paths,
)
from ttr.judgement import Judge
from ttr.relabelling import find_relabelling
from ttr.types import (
    CN,
    Const,
    E,
    Field,
    Path,
    PType,
    RecordType,
    Singleton,
)

__all__ = [
    "BOOKKEEPING",
    "DEIXIS",
    "ENGLISH_CATEGORIES",
    "EQ",
    "LOCATIVE",
    "QUESTION",
    "Answer",
    "Reading",
    "answer",
    "describe",
    "predicative",
]

Style = Literal["dylan", "ptype", "english"]

ENGLISH_CATEGORIES: Mapping[str, str] = {"colour": "color"}
"""Category names as ``lexicon/english`` writes them (``colour`` and ``color`` are both the
class ``color`` there); other names are written as they are."""



ENGLISH_CATEGORIES: Mapping[str, str] = {"colour": "color"}
"""Category names as ``lexicon/english`` writes them (``colour`` and ``color`` are both the
class ``color`` there); other names are written as they are."""
class _Labels:
    """Fresh labels ``base``, ``base1``, ``base2``... avoiding ``taken``."""

    def __init__(self, taken: Iterable[str]) -> None:
        self.taken = set(taken)
        self.next: dict[str, int] = {}

    def __call__(self, base: str) -> str:
        i = self.next.get(base, 0)
        while True:
            label = base if i == 0 else f"{base}{i}"
            i += 1
            if label not in self.taken:
                self.taken.add(label)
                self.next[base] = i
                return label


def _objects(scene: object) -> list[tuple[str, Hashable]]:
    items = getattr(scene, "items", None)
    if items is None:
        raise GroundingError(f"a scene maps labels to objects, got {type(scene).__name__}")
    out = [(str(label), obj) for label, obj in items()]
    if not out:
        raise GroundingError("the scene has no objects")
    return out


def describe(
    scene: Mapping[str, Hashable],
    judge: Judge,
    concepts: Iterable[str],
    *,
    threshold: float = 0.5,
    categories: Callable[[str], str | None] | Mapping[str, str] | None = None,
    style: Style = "english",
    exclusive: bool = False,
) -> RecordType:
    """The record type that maximally characterises ``scene`` (label -> object): one
    manifest ``e`` field per object and, for each of ``concepts`` that ``judge`` judges at
    or above ``threshold`` of it, its atomic type (and its category, if known).

    ``style="english"`` states each judged concept ``c`` of category ``g`` as the property
    ``p==c(x) : t|p1==g(p) : t`` and the value clause ``v==c : e|p2==g(v) : t|
    p3==eq(x, v) : t`` ("it is c" before step 4 of :func:`predicative`, which a
    wh-question about ``g`` unifies with); a concept of unknown category gets the property
    only.

    ``exclusive=True``: an object has one value per category (one colour, one shape, the
    assumption :mod:`grounding.learning` draws its negatives from), so of the concepts of a
    known category judged at or above ``threshold`` only the most probable is stated; a
    question about the colour is then answered with the learner's best guess.

    Law (``test_scene_type_holds_exactly_the_atomic_types_above_threshold``): the atomic
    judgements of the result are exactly the concepts judged at or above ``threshold``
    (sound and maximal), so lowering the threshold gives a subtype; objects the judge has
    no opinion about get their manifest field only.
    """
    cat_of: Callable[[str], str | None]
    if categories is None:
        cat_of = lambda c: None
    elif isinstance(categories, Mapping):
        cat_of = categories.get
    else:
        cat_of = categories
    if style not in ("dylan", "ptype", "english"):
        raise GroundingError(f"unknown scene style {style!r}")
    objects = _objects(scene)
    names = list(dict.fromkeys(concepts))
    fresh = _Labels(label for label, _ in objects)
    fields: list[Field] = []
    for label, obj in objects:
        fields.append(Field(label, Singleton(E, Const(str(obj)))))
        degrees = {c: judge.degree(c, (obj,)) for c in names}
        above = {c: d for c, d in degrees.items() if d is not None and d >= threshold}
        if exclusive:
            best: dict[str, str] = {}
            for c, d in above.items():
                cat = cat_of(c)
                if cat and (cat not in best or d > above[best[cat]]):
                    best[cat] = c
            keep = set(best.values())
            above = {c: d for c, d in above.items() if not cat_of(c) or c in keep}
        for c in names:
            if c not in above:
                continue
            if style == "ptype":
                fields.append(Field(fresh("p"), PType(c, (Path.of(label),))))
                continue
            if style == "english":
                cat = cat_of(c)
                cat = ENGLISH_CATEGORIES.get(cat, cat) if cat else None
                fields.extend(_english_fields(label, c, cat, fresh))
                continue
            pred = fresh("pred")
            fields.append(Field(pred, Singleton(CN, Const(c))))
            fields.append(Field(fresh("p"), PType("subj", (Path.of(pred), Path.of(label)))))
            cat = cat_of(c)
            if cat:
                fields.append(Field(fresh("p"), PType(cat, (Path.of(pred),))))
    return RecordType(tuple(fields))


def _english_fields(
    label: str, concept: str, category: str | None, fresh: Callable[[str], str]
) -> list[Field]:
    prop = fresh("p")
    out = [Field(prop, PType(concept, (Path.of(label),)))]
    if not category:
        return out
    out.append(Field(fresh("p"), PType(category, (Path.of(prop),))))
    value = fresh("x")
    out.extend([
        Field(value, Singleton(E, Const(concept))),
        Field(fresh("p"), PType(category, (Path.of(value),))),
        Field(fresh("p"), PType(EQ, (Path.of(label), Path.of(value)))),
    ])
    return out


@attrs.frozen
class Answer:
    """The outcome of :func:`answer`.

    ``holds``: the question unifies with the scene. ``values``: for each questioned label
    (``question(l)``), the scene's value there. ``record_type``: the question as answered
    (questioned labels made manifest, bookkeeping set aside), or ``None``.
    ``relabelling``: the question's labels -> the scene's.
    """

    holds: bool
    values: Mapping[str, str]
    record_type: RecordType | None
    relabelling: Mapping[str, str]


def _drop_aliases(rt: RecordType) -> RecordType:
    """Remove alias fields ``head==x5 : e`` (a manifest path to another top-level label),
    pointing their readers at the aliased label: the scene need not repeat them."""
    alias: dict[str, str] = {}
    for f in rt.fields:
        if isinstance(f.type, Singleton) and isinstance(f.type.value, Path):
            target = f.type.value.labels
            if len(target) == 1 and target[0] in rt and target[0] != f.label:
                alias[f.label] = target[0]
    alias = follow_aliases(alias)
    return RecordType(tuple(Field(f.label, rename_paths(f.type, alias))
                            for f in rt.fields if f.label not in alias))


def _scene_value(scene: RecordType, label: str) -> str | None:
    ty = scene.get(label)
    seen = 0
    while isinstance(ty, Singleton) and seen < 50:
        seen += 1
        match ty.value:
            case Const(name):
                return name
            case Path(labels) if len(labels) == 1:
                ty = scene.get(labels[0])
            case _:
                return str(ty.value)
    return None


def answer(
    question: RecordType, scene: RecordType, *, focus: Hashable | None = None
) -> Answer:
    """Answer ``question`` (a record type, e.g. a DS parse) against a ``scene`` record type
    by unification modulo relabelling; see the module docstring.

    The question is first read predicatively (:func:`predicative`, ``this`` bound to
    ``focus``), alias fields are set aside, and a relabelling ``sigma`` with
    ``scene <= sigma(question)`` is searched. A negated clause ("is this not red?") holds
    iff its content does not unify (and then there is no answered record type).
    """
    if not isinstance(question, RecordType) or not isinstance(scene, RecordType):
        raise GroundingError("question answering needs two record types")
    reading = predicative(question, focus=focus)
    core = _drop_aliases(RecordType(tuple(
        f for f in reading.record_type.fields
        if not (isinstance(f.type, PType) and f.type.pred == QUESTION))))
    sigma = find_relabelling(scene, core, on_budget="none")
    if reading.negated:
        return Answer(sigma is None, {}, None, {})
    if sigma is None:
        return Answer(False, {}, None, {})
    values: dict[str, str] = {}
    for label in reading.asked:
        v = _scene_value(scene, sigma.get(label, label))
        if v is not None:
            values[label] = v
    answered = RecordType(
        tuple(
            Field(f.label, Singleton(f.type, Const(values[f.label])))
            if f.label in values and not isinstance(f.type, Singleton)
            else f
            for f in core.fields
        )
    )
    return Answer(True, values, answered, dict(sigma))
