"""One fold of the study: a fresh learner tutored on the training images, one dialogue
each, and tested on the held-out images after every learning step.

A **learning step** is ``step`` (10) dialogues, after which the classifiers are tested on
the held-out images (mean over the groups of :func:`grounding.evaluate.group_accuracy`)
and the threshold policy sees a :class:`~tutoring.conditions.StepObservation` and chooses
the positive threshold for the next step. The fold's :class:`~tutoring.results.Curve` has
one point per step plus the starting point.

The parts of a dialogue are :class:`Agents`: a learner class (or factory), a tutor
factory, the dialogue function. :func:`real_agents` makes the study's from any learner
and tutor classes keeping the protocols of :mod:`tutoring.components`.
"""

from __future__ import annotations

import atexit
import os
import time
from collections.abc import Callable, Collection, Sequence
from typing import Any

import attrs
import numpy as np
from threadpoolctl import threadpool_limits

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from grounding.evaluate import group_accuracy
from tutoring.components import identify, make_tutor
from tutoring.conditions import (
    Condition,
    ConstantThreshold,
    StepObservation,
    ThresholdPolicy,
    Thresholds,
)
from tutoring.costs import DEFAULT_COSTS
from tutoring.dialogue import tutoring_dialogue
from tutoring.learner import Learner
from tutoring.realiser import Language, default_language
from tutoring.results import Curve, ExperimentError, Transcript
from tutoring.studydata import StudyData
from tutoring.tutor import Tutor

__all__ = ["Agents", "DialogueRunner", "FoldOutcome", "TutorFactory", "real_agents", "run_fold"]


@attrs.frozen
class Agents:
    """The parts of one tutoring dialogue a fold needs.

    ``learner(condition, thresholds, settings)`` makes a fresh learner (it has mutable
    ``thresholds`` and ``classifiers``); ``tutor(seed)`` a fresh tutor for a fold with
    that seed; ``dialogue(learner, tutor, x, truth, costs=..., rng=...)`` runs one
    dialogue and returns a record with ``cost`` and ``updates`` (and, to be sampled,
    ``turns``); ``rng`` is the fold's generator (the tutor's question order under tutor
    initiative). ``finish()`` is called after every fold.
    """

    learner: Callable[[Condition, Thresholds, ClassifierSettings], Any]
    tutor: Callable[[int], Any]
    dialogue: Callable[..., Any]
    finish: Callable[[], None] | None = None

    def identity(self) -> dict[str, str]:
        """``learner``, ``tutor`` and ``dialogue``: each component's name, version and
        code digest (:func:`tutoring.components.identify`)."""
        return {name: str(identify(getattr(part, "component", part)))
                for name, part in (("learner", self.learner), ("tutor", self.tutor),
                                   ("dialogue", self.dialogue))}


@attrs.frozen
class TutorFactory:
    """Makes a fresh tutor of ``component`` for a fold (:func:`tutoring.components.make_tutor`)."""

    component: type

    def __call__(self, seed: int) -> Any:
        return make_tutor(self.component, seed)


_LANGUAGES: dict[str | None, Language] = {}


def _language(grammar: str | None) -> Language:
    """This process's realiser for ``grammar`` (None: the default grammar), with its disk
    memo unless ``$DSTTR_LANGUAGE_DISK`` is ``0``."""
    lang = _LANGUAGES.get(grammar)
    if lang is None:
        if grammar is None:
            lang = default_language()
        elif os.environ.get("DSTTR_LANGUAGE_DISK", "1") == "0":
            lang = Language(grammar)
        else:
            lang = Language.on_disk(grammar)
            atexit.register(lang.save)
        _LANGUAGES[grammar] = lang
    return lang


@attrs.frozen
class DialogueRunner:
    """The study's dialogue (:func:`tutoring.dialogue.tutoring_dialogue`) in the grammar
    folder ``grammar`` (None: the default one)."""

    grammar: str | None = None

    @property
    def component(self) -> Any:
        return tutoring_dialogue

    def __call__(self, learner: Any, tutor: Any, x: np.ndarray, truth: Any, *, costs: Any,
                 rng: np.random.Generator) -> Any:
        return tutoring_dialogue(learner, tutor, x, truth, costs=costs, rng=rng,
                              language=_language(self.grammar))

    def finish(self) -> None:
        """Save the realisations made so far to the disk memo (so other worker processes
        and later runs find them)."""
        lang = _LANGUAGES.get(self.grammar)
        if lang is not None:
            lang.save()


def real_agents(learner: type | None = None, tutor: type | None = None,
                grammar: str | None = None) -> Agents:
    """The study's agents: ``learner`` (default :class:`tutoring.learner.Learner`) and
    ``tutor`` (default :class:`tutoring.tutor.Tutor`) classes, talking through
    :func:`tutoring.dialogue.tutoring_dialogue` in the grammar folder ``grammar``."""
    runner = DialogueRunner(grammar)
    return Agents(Learner if learner is None else learner,
                  TutorFactory(Tutor if tutor is None else tutor), runner, runner.finish)


@attrs.frozen
class FoldOutcome:
    """A fold's curve, the dialogues sampled from it, and where its time went."""

    curve: Curve
    transcripts: tuple[Transcript, ...] = ()
    dialogue_seconds: float = 0.0
    test_seconds: float = 0.0


def _transcript(index: int, record: Any) -> Transcript:
    turns = [(t.speaker, t.text, t.acts, t.cost) for t in getattr(record, "turns", ())]
    return Transcript(index, turns, float(record.cost))


class _Fold:
    """The state of one running fold."""

    def __init__(self, condition: Condition, data: StudyData, test: Sequence[int],
                 policy: ThresholdPolicy, seed: int, costs: Any, agents: Agents,
                 classifiers: ClassifierSettings, thresholds: Thresholds) -> None:
        self.data, self.policy, self.costs, self.agents = data, policy, costs, agents
        self.learner = agents.learner(condition, thresholds.with_positive(policy.start()),
                                      attrs.evolve(classifiers, seed=seed))
        self.tutor = agents.tutor(seed)
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 5]))
        # The classifiers compute in float64: convert once, not at every judgement.
        self.X = np.asarray(data.X, dtype=np.float64)
        self.X_test = np.ascontiguousarray(self.X[list(test)])
        self.labels_test = [data.labels[i] for i in test]
        self.transcripts: list[Transcript] = []
        self.t_dialogue = self.t_test = 0.0

    def accuracy(self) -> float:
        t0 = time.perf_counter()
        acc = group_accuracy(self.learner.classifiers, self.X_test, self.labels_test,
                             self.data.groups, range(len(self.labels_test)))
        self.t_test += time.perf_counter() - t0
        return float(np.mean([acc[g] for g in self.data.groups]))

    def dialogues(self, images: Sequence[int], first: int, sample: Collection[int]
                  ) -> tuple[float, int]:
        """Tutor the learner on ``images`` (positions ``first``...): cost and updates."""
        cost, updates = 0.0, 0
        t0 = time.perf_counter()
        for pos, i in enumerate(images, start=first):
            record = self.agents.dialogue(self.learner, self.tutor, self.X[i],
                                          self.data.truth(i), costs=self.costs, rng=self.rng)
            cost += float(record.cost)
            updates += int(record.updates)
            if pos in sample:
                self.transcripts.append(_transcript(pos, record))
        self.t_dialogue += time.perf_counter() - t0
        return cost, updates

    def run(self, train: Sequence[int], step: int, sample: Collection[int]) -> FoldOutcome:
        seen, accs, costs = [0], [self.accuracy()], [0.0]
        ths, ups = [self.learner.thresholds.positive], [0]
        for start in range(0, len(train), step):
            used = self.learner.thresholds.positive
            cost, updates = self.dialogues(train[start:start + step], start, sample)
            acc = self.accuracy()
            seen.append(min(start + step, len(train)))
            accs.append(acc)
            costs.append(costs[-1] + cost)
            ths.append(used)
            ups.append(ups[-1] + updates)
            obs = StepObservation(seen[-1], used, acc, acc - accs[-2], cost)
            self.learner.thresholds = self.learner.thresholds.with_positive(self.policy.next(obs))
        if self.agents.finish is not None:
            self.agents.finish()
        return FoldOutcome(Curve(seen, accs, costs, ths, ups), tuple(self.transcripts),
                           self.t_dialogue, self.t_test)


def fold_outcome(condition: Condition, data: StudyData, train: Sequence[int],
                 test: Sequence[int], policy: ThresholdPolicy, step: int, seed: int,
                 costs: Any, agents: Agents, classifiers: ClassifierSettings = DEFAULT_SETTINGS,
                 thresholds: Thresholds | None = None, sample: Collection[int] = ()
                 ) -> FoldOutcome:
    """:func:`run_fold` with every argument explicit, keeping the dialogues at the
    positions ``sample`` (their transcripts) and the time spent."""
    if step < 1:
        raise ExperimentError(f"a learning step needs at least one dialogue, got {step}")
    if not isinstance(classifiers, ClassifierSettings):
        raise ExperimentError(
            f"classifiers must be ClassifierSettings, got {type(classifiers).__name__}")
    # One BLAS thread: the products are small, and parallel folds already use every core.
    with threadpool_limits(1):
        fold = _Fold(condition, data, test, policy, seed, costs, agents, classifiers,
                     Thresholds() if thresholds is None else thresholds)
        return fold.run(train, step, frozenset(sample))


def run_fold(
    condition: Condition,
    data: StudyData,
    train: Sequence[int],
    test: Sequence[int],
    *,
    policy: ThresholdPolicy | None = None,
    step: int = 10,
    seed: int = 0,
    costs: Any = None,
    agents: Agents | None = None,
    classifiers: ClassifierSettings | None = None,
    thresholds: Thresholds | None = None,
) -> Curve:
    """One fold: a fresh learner of ``condition`` is tutored on ``train`` (in that order),
    tested on ``test`` after every ``step`` dialogues; ``policy`` (default
    ``ConstantThreshold(0.9)``) sets the positive threshold step by step; ``seed`` seeds the
    learner's classifiers, the tutor and the tutor's question order (the fold's only
    randomness). ``policy`` is used as given (a learning policy learns); a study hands
    each fold its own copy. ``classifiers``: the learner's classifier settings (default
    :data:`grounding.classifiers.DEFAULT_SETTINGS`; their ``seed`` is replaced by
    ``seed``); ``thresholds``: the base threshold (default 0.5; the positive one is the
    policy's)."""
    return fold_outcome(
        condition, data, train, test,
        ConstantThreshold() if policy is None else policy,
        step, seed, DEFAULT_COSTS if costs is None else costs,
        real_agents() if agents is None else agents,
        DEFAULT_SETTINGS if classifiers is None else classifiers,
        thresholds,
    ).curve
