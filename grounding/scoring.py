"""How well a record type describes a scene, by the classifiers' degrees of belief.

A scene's record type (:func:`grounding.scene.describe`, or a description someone gave)
states atomic judgements about the objects in it: ``red(o1)``, ``square(o1)``. The
classifiers give each a degree of belief (:class:`grounding.judge.ClassifierJudge`), and
:func:`ttr.probability.probability` (probabilistic TTR: Cooper, Dobnik, Lappin & Larsson
2015) combines them into the probability that the scene is of the record type: distinct
judgements independent, one judgement stated twice counted once, meets and joins by the
rules of that paper. :func:`score` gives that probability with the degree of every
judgement; :func:`rank` orders candidate descriptions by it.

Judgements no classifier has an opinion on (the grammar's bookkeeping, ``eq(x, x1)``, a
category fact about a proof, an object without features) are *given*: they count as
certain (``unknown="given"``, the default) or as false (``unknown="false"``).

>>> import numpy as np
>>> from ttr import parse
>>> from grounding.classifiers import ClassifierSet
>>> from grounding.judge import ClassifierJudge
>>> from grounding.learning import update
>>> cs = ClassifierSet()
>>> for _ in range(30):
...     _ = update(cs, np.array([1.0, 0, 1, 0]), ["red", "square"])
...     _ = update(cs, np.array([0, 1.0, 0, 1]), ["blue", "circle"])
>>> judge = ClassifierJudge(cs, {"o1": np.array([1.0, 0, 1, 0])})
>>> s = score(parse("[x==o1 : e|p==red(x) : t|q==square(x) : t]"), judge)
>>> [j for j, _ in s.judgements], s.probability > 0.8
(['red(o1)', 'square(o1)'], True)
>>> [str(t) for t, _ in rank([parse("[x==o1 : e|p==blue(x) : t]"), parse("[x==o1 : e|p==red(x) : t]")], judge)]
['[x==o1 : e|p==red(x) : t]', '[x==o1 : e|p==blue(x) : t]']
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import Literal

import attrs

from grounding.errors import GroundingError
from ttr.decompose import ptype_judgements
from ttr.errors import TTRError
from ttr.judgement import Judge, Model
from ttr.of_type import evaluate_term
from ttr.probability import probability
from ttr.records import Record
from ttr.types import RecordType
from ttr.witnesses import record_of

__all__ = ["SceneScore", "rank", "score"]

Unknown = Literal["given", "false"]


@attrs.frozen
class SceneScore:
    """``probability``: that the scene is of the record type; ``judgements``: each atomic
    judgement the type makes that a classifier has an opinion on, with its degree, in field
    order; ``given``: the judgements no classifier has an opinion on."""

    probability: float
    judgements: tuple[tuple[str, float], ...]
    given: tuple[str, ...]


@attrs.frozen(eq=False)
class _Given:
    """The fallback judge: certain of what the other judges have no opinion on."""

    judge: Judge

    def degree(self, pred: str, args: tuple[Hashable, ...]) -> float | None:
        return 1.0 if self.judge.degree(pred, args) is None else None


def score(scene_type: RecordType, judge: Judge, *, unknown: Unknown = "given") -> SceneScore:
    """The probability that the scene ``scene_type`` describes is of that type, by
    ``judge``'s degrees (see the module docstring).

    Every object must be manifest (``x==o1 : e``): the record judged is the one the type
    pins down (:func:`ttr.witnesses.record_of`). Raises
    :class:`~grounding.errors.GroundingError` otherwise.

    Laws (tests in ``tests/grounding/test_scoring.py``): the probability is the product of
    the distinct judgements' degrees; a description that says more (a subtype) scores no
    higher; ``unknown="false"`` scores no higher than ``"given"``.
    """
    if unknown not in ("given", "false"):
        raise GroundingError(f"unknown must be 'given' or 'false', not {unknown!r}")
    try:
        record = record_of(scene_type)
    except TTRError as exc:
        raise GroundingError(f"not a scene's record type: {exc}") from None
    model = Model.of().with_judge(judge)
    if unknown == "given":
        model = model.with_judge(_Given(judge))
    judged: dict[str, float] = {}
    given: list[str] = []
    for text, pred, args in _atomic(scene_type, record):
        d = judge.degree(pred, args)
        if d is None:
            given.append(text)
        else:
            judged.setdefault(text, float(d))
    return SceneScore(
        probability(record, scene_type, model), tuple(judged.items()), tuple(dict.fromkeys(given))
    )


def _atomic(t: RecordType, record: Record) -> Iterable[tuple[str, str, tuple[Hashable, ...]]]:
    """The ptype judgements of ``t`` as ``(text, pred, object names)``."""
    for j in ptype_judgements(t):
        args = tuple(evaluate_term(a, ((t, record),)) for a in j.args)
        yield str(j), j.pred, args


def rank(
    scene_types: Iterable[RecordType], judge: Judge, *, unknown: Unknown = "given"
) -> list[tuple[RecordType, SceneScore]]:
    """The descriptions with their scores, the most probable first (ties in the order
    given)."""
    scored = [(t, score(t, judge, unknown=unknown)) for t in scene_types]
    return sorted(scored, key=lambda pair: -pair[1].probability)
