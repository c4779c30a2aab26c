"""From a scene of individuated objects to the record type that characterises it, and
question answering against it by unification (paper, "Integration" and Fig. 4).

:func:`describe` turns a scene - the individuated objects, a record ``label -> object`` -
into the record type that maximally characterises it with the atomic types judged (by the
``ttr`` judge protocol, see :mod:`grounding.judge`) at or above a threshold. Two notations:

- ``style="dylan"`` (default), the attribute-learning grammar's own form, which a DS parse
  of a question unifies with: ``[x==o1 : e|pred==red : cn|p==subj(pred, x) : t|
  p1==color(pred) : t|...]``, the category field present when the concept's category is
  known;
- ``style="ptype"``: ``[x==o1 : e|p==red(x) : t|...]``.

:func:`answer` answers a question's record type against a scene's: the deictic ``this`` is
bound to the object in focus, the grammar's bookkeeping fields (``question(...)``,
``class(...)``) and alias fields (``head==x5 : e``) are set aside, and the rest is unified with the scene, i.e. a relabelling
``sigma`` of the question's labels is searched for such that ``scene <= sigma(question)``
(``ttr.subtype.find_relabelling``, the TTR subtype check modulo relabelling). The answer to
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
>>> scene = describe({"x": "o1"}, judge, cs.concepts, categories=cs.category, threshold=0.9)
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
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from typing import Literal

import attrs

from grounding.errors import GroundingError
from ttr.judgement import Judge
from ttr.subtype import find_relabelling
from ttr.types import (
    CN,
    Apply,
    Const,
    E,
    Field,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Type,
)

__all__ = ["BOOKKEEPING", "DEIXIS", "QUESTION", "Answer", "answer", "describe"]

Style = Literal["dylan", "ptype"]

DEIXIS = ("this", "that")
"""Constants that denote the object in focus (bound by :func:`answer`'s ``focus``)."""
QUESTION = "question"
"""DyLan's marker of a wh-question's variable: ``question(pred1)``."""
BOOKKEEPING = frozenset({QUESTION, "class"})
"""The question's fields that are about the utterance, not the scene: set aside."""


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
    style: Style = "dylan",
) -> RecordType:
    """The record type that maximally characterises ``scene`` (label -> object): one
    manifest ``e`` field per object and, for each of ``concepts`` that ``judge`` judges at
    or above ``threshold`` of it, its atomic type (and its category, if known).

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
    objects = _objects(scene)
    names = list(dict.fromkeys(concepts))
    fresh = _Labels(label for label, _ in objects)
    fields: list[Field] = []
    for label, obj in objects:
        fields.append(Field(label, Singleton(E, Const(str(obj)))))
        for c in names:
            d = judge.degree(c, (obj,))
            if d is None or d < threshold:
                continue
            if style == "ptype":
                fields.append(Field(fresh("p"), PType(c, (Path.of(label),))))
                continue
            pred = fresh("pred")
            fields.append(Field(pred, Singleton(CN, Const(c))))
            fields.append(Field(fresh("p"), PType("subj", (Path.of(pred), Path.of(label)))))
            cat = cat_of(c)
            if cat:
                fields.append(Field(fresh("p"), PType(cat, (Path.of(pred),))))
    return RecordType(tuple(fields))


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


def _subst_term(t: Term, consts: Mapping[str, str]) -> Term:
    match t:
        case Const(name) if name in consts:
            return Const(consts[name])
        case Apply(functor, args):
            return Apply(functor, tuple(_subst_term(a, consts) for a in args))
        case _:
            return t


def _subst(ty: Type, consts: Mapping[str, str]) -> Type:
    match ty:
        case Singleton(base, value):
            return Singleton(_subst(base, consts), _subst_term(value, consts))
        case PType(pred, args):
            return PType(pred, tuple(_subst_term(a, consts) for a in args))
        case RecordType():
            return RecordType(tuple(Field(f.label, _subst(f.type, consts)) for f in ty.fields))
        case _:
            return ty


def _rename_term(t: Term, alias: Mapping[str, str]) -> Term:
    match t:
        case Path(labels) if labels[0] in alias:
            return Path((alias[labels[0]],) + labels[1:])
        case Apply(functor, args):
            return Apply(functor, tuple(_rename_term(a, alias) for a in args))
        case _:
            return t


def _drop_aliases(rt: RecordType) -> RecordType:
    """Remove alias fields ``head==x5 : e`` (a manifest path to another top-level label),
    pointing their readers at the aliased label: the scene need not repeat them."""
    alias: dict[str, str] = {}
    for f in rt.fields:
        if isinstance(f.type, Singleton) and isinstance(f.type.value, Path):
            target = f.type.value.labels
            if len(target) == 1 and target[0] in rt and target[0] != f.label:
                alias[f.label] = target[0]
    for k in list(alias):  # follow chains
        seen = {k}
        while alias[k] in alias and alias[alias[k]] not in seen:
            seen.add(alias[k])
            alias[k] = alias[alias[k]]

    def fix(ty: Type) -> Type:
        match ty:
            case Singleton(base, value):
                return Singleton(base, _rename_term(value, alias))
            case PType(pred, args):
                return PType(pred, tuple(_rename_term(a, alias) for a in args))
            case _:
                return ty

    return RecordType(tuple(Field(f.label, fix(f.type)) for f in rt.fields if f.label not in alias))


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
    by unification modulo relabelling; see the module docstring."""
    if not isinstance(question, RecordType) or not isinstance(scene, RecordType):
        raise GroundingError("question answering needs two record types")
    q = question
    if focus is not None:
        q = _subst(q, {d: str(focus) for d in DEIXIS})  # type: ignore[assignment]
        assert isinstance(q, RecordType)
    asked = [
        a.labels[0]
        for f in q.fields
        if isinstance(f.type, PType) and f.type.pred == QUESTION
        for a in f.type.args
        if isinstance(a, Path)
    ]
    core = _drop_aliases(RecordType(
        tuple(f for f in q.fields if not (isinstance(f.type, PType) and f.type.pred in BOOKKEEPING))
    ))
    sigma = find_relabelling(scene, core, on_budget="none")
    if sigma is None:
        return Answer(False, {}, None, {})
    values: dict[str, str] = {}
    for label in asked:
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
