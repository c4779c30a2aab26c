"""The grounded side of a turn: what a scene answers to the grammar's parse of it (by
unification), and what it teaches the classifiers (a training instance, or the
:class:`Lesson` of a clause the dialogue established).

The layers meet here. ``ds_grammar`` parses a turn with our grammar ``lexicon/english``;
its record type is read predicatively by :func:`grounding.scene.predicative` (the
copula's subject and object identified, ``this`` bound to the object in focus); a question
is answered against the scene's record type (:func:`grounding.scene.describe`, style
``"english"``) by :func:`grounding.scene.answer`, i.e. by ``ttr.relabelling.find_relabelling``;
a statement is decomposed by :func:`grounding.learning.atomic_judgements`
(``ttr.decompose.atomic_types``) into the judgements ``red(o1)``, ``square(o1)`` a learner
trains on. No table maps words to answers: "what colour" finds ``red`` because only the
scene's colour clause of ``o1`` unifies with the question.

>>> import numpy as np
>>> from grounding.classifiers import ClassifierSet
>>> from grounding.learning import update
>>> cs = ClassifierSet()
>>> for c, g in (("red", "color"), ("blue", "color"), ("square", "shape"), ("circle", "shape")):
...     cs.set_category(c, g)
>>> objects = {"o1": np.array([1.0, 0, 1, 0]), "o2": np.array([0, 1.0, 0, 1])}
>>> for _ in range(30):
...     _ = update(cs, objects["o1"], ["red", "square"]); _ = update(cs, objects["o2"], ["blue", "circle"])
>>> here = scene(cs, objects, threshold=0.9)
>>> from ds_grammar import DEFAULT_GRAMMAR, Parser
>>> parser = Parser(DEFAULT_GRAMMAR)
>>> answer_question(parse_turn(parser, "what colour is this ?"), here, focus="o2")
Reply(kind='wh', holds=True, values=('blue',))
>>> answer_question(parse_turn(parser, "is this a square ?"), here, focus="o1").holds
True
>>> answer_question(parse_turn(parser, "is this red ?"), here, focus="o2").holds
False
>>> i = learning_instance(parse_turn(parser, "this is a red square"), focus="o3")
>>> i.judgements, i.positive
((Judgement(concept='square', obj='o3'), Judgement(concept='red', obj='o3')), True)
>>> print(i.record_type)
[pred1==square(x1) : t|p6==shape(pred1) : t|p4==red(x1) : t|p5==color(p4) : t|x1==o3 : e]
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from typing import Literal

import attrs
import numpy as np

from ds_grammar.engine.parser import Parser
from grounding.classifiers import ClassifierSet
from grounding.errors import GroundingError
from grounding.judge import ClassifierJudge
from grounding.learning import Judgement, Update, atomic_judgements, categories, learn
from grounding.scene import answer, describe, predicative
from ttr.types import Apply, Path, PType, RecordType, Singleton, Type

__all__ = [
    "FOCUS",
    "Instance",
    "Lesson",
    "Reply",
    "answer_question",
    "learning_instance",
    "lesson",
    "parse_turn",
    "scene",
    "teach",
]

FOCUS = "obj"
"""The name ``this`` is bound to when an agreed record type is decomposed."""


def parse_turn(parser: Parser, text: str | Sequence[str], speaker: str = "usr") -> RecordType:
    """The record type the grammar gives a whole turn (the first reading)."""
    result = parser.parse(text, speaker=speaker)
    final = result.final
    if not isinstance(final, RecordType):
        raise GroundingError(f"no record type for {text!r}: the grammar does not parse it")
    return final


def scene(
    classifiers: ClassifierSet, objects: Mapping[str, np.ndarray], *,
    threshold: float = 0.5, exclusive: bool = True,
) -> RecordType:
    """The record type of a scene of ``objects`` (name -> feature vector) as the
    classifiers judge them, in the grammar's conventions (labels ``x0``, ``x1``...); by
    default each object gets its most probable value per category at or above
    ``threshold`` (:func:`grounding.scene.describe`, ``exclusive``)."""
    features: dict[Hashable, np.ndarray] = {name: x for name, x in objects.items()}
    judge = ClassifierJudge(classifiers, features)
    return describe({f"x{i}": name for i, name in enumerate(objects)}, judge,
                    classifiers.concepts, categories=classifiers.category,
                    threshold=threshold, style="english", exclusive=exclusive)


@attrs.frozen
class Reply:
    """What the scene says to a turn.

    ``kind``: ``"wh"`` (a questioned value: "what colour is this?"), ``"polar"`` ("is this
    red?") or ``"statement"`` (checked against the scene all the same); ``holds``: the
    turn's content unifies with the scene (for a negated one: does not); ``values``: a
    wh-question's answers, in the order the question's variables come; ``record_type``: the
    answered question (predicative form), ``None`` when it does not hold.
    """

    kind: Literal["wh", "polar", "statement"]
    holds: bool
    values: tuple[str, ...]
    record_type: RecordType | None = attrs.field(default=None, repr=False)


def answer_question(semantics: Type, scene_type: RecordType, focus: str) -> Reply:
    """Answer a parsed turn against ``scene_type`` with ``this`` the object ``focus``."""
    if not isinstance(semantics, RecordType):
        raise GroundingError(f"a turn's semantics is a record type, got {type(semantics).__name__}")
    reading = predicative(semantics, focus=focus)
    a = answer(semantics, scene_type, focus=focus)
    kind: Literal["wh", "polar", "statement"] = (
        "wh" if reading.asked else "polar" if reading.polar else "statement")
    values = tuple(a.values[label] for label in reading.asked if label in a.values)
    return Reply(kind, a.holds, values, a.record_type)


@attrs.frozen
class Instance:
    """A training instance from a statement about the object in focus.

    ``record_type``: the statement in predicative form; ``judgements``: its atomic
    judgements about ``obj``; ``categories``: the category facts it states (``red`` is a
    ``color``); ``positive``: ``False`` for a negated statement ("this is not red").
    """

    obj: str
    record_type: RecordType
    judgements: tuple[Judgement, ...]
    categories: tuple[tuple[str, str], ...]
    positive: bool


def learning_instance(semantics: Type, focus: str) -> Instance:
    """The training instance a statement ("this is a red square") gives for ``focus``.

    Raises :class:`grounding.GroundingError` for a question: it states nothing to learn.
    """
    if not isinstance(semantics, RecordType):
        raise GroundingError(f"a turn's semantics is a record type, got {type(semantics).__name__}")
    reading = predicative(semantics, focus=focus)
    if reading.asked or reading.polar:
        raise GroundingError(f"a question is no training instance: {semantics}")
    rt = reading.record_type
    judgements = tuple(j for j in atomic_judgements(rt) if j.obj == focus)
    return Instance(focus, rt, judgements, tuple(categories(rt).items()), not reading.negated)


def teach(
    classifiers: ClassifierSet, x: np.ndarray, semantics: Type, focus: str, *,
    accepted: bool = True,
) -> tuple[Update, ...]:
    """Train ``classifiers`` on the statement ``semantics`` about ``focus`` (features
    ``x``); ``accepted=False`` when the statement was rejected. Returns the updates made
    (:func:`grounding.learning.learn`, with its category exclusions)."""
    learning_instance(semantics, focus)  # a question teaches nothing
    assert isinstance(semantics, RecordType)
    return learn(classifiers, x, semantics, focus=focus, positive=accepted)


@attrs.frozen
class Lesson:
    """What one established clause teaches about the object in focus: the concepts it
    judges positively or (rejected, a single one) negatively, and the category facts it
    states (``red`` is a ``color``), as :func:`grounding.learning.learn` reads it."""

    positives: tuple[str, ...]
    negatives: tuple[str, ...]
    categories: tuple[tuple[str, str], ...]


def lesson(rt: RecordType, focus: str = FOCUS) -> Lesson:
    """The decomposition :func:`grounding.learning.learn` does, without updating."""
    reading = predicative(rt, focus=focus)
    nrt = reading.record_type
    cats = tuple(categories(nrt).items())
    nouns = _attribute_nouns(rt)
    concepts = tuple(j.concept for j in atomic_judgements(nrt)
                     if j.obj == focus and j.concept not in nouns)
    if not reading.negated:
        return Lesson(concepts, (), cats)
    return Lesson((), concepts if len(concepts) == 1 else (), cats)


def _attribute_nouns(rt: RecordType) -> frozenset[str]:
    """The attribute nouns of ``rt`` ("what shape is this?": ``pred==shape(x) : cn`` with
    ``attr(pred)``): they name the attribute asked about, not a property of the object."""
    marked = {f.type.args[0].labels[0] for f in rt.fields
              if isinstance(f.type, PType) and f.type.pred == "attr" and f.type.args
              and isinstance(f.type.args[0], Path)}
    out = set()
    for f in rt.fields:
        if f.label in marked and isinstance(f.type, Singleton) and isinstance(f.type.value, Apply):
            out.add(f.type.value.functor)
    return frozenset(out)
