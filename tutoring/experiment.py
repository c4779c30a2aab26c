"""The study: folds of tutoring dialogues per arm, journaled, on any executor.

A **study** (:func:`run_study`) runs ``folds`` folds of every arm (a condition with its
threshold policy: the eight constant-threshold conditions, optionally the adaptive one,
or one arm per positive threshold for the threshold experiment); fold ``k`` uses the same
seeded random ``n_train``/rest split (:func:`grounding.dataset.split`) in every arm, and
its seed depends only on the study seed and ``k``, so the result is the same whatever the
executor (this process, local processes, a Dask cluster) and however many folds were
asked for. Each finished fold is appended to a journal at once (:mod:`tutoring.journal`),
keyed by every setting and component identity (:class:`StudySettings`), and a rerun with
the same settings resumes from it (law ``test_resume_equals_uninterrupted``).

The steps: :func:`plan_study` reads the journal and lists the folds still to run;
:func:`run_plans` runs the folds of one or more plans (a sweep's grid points) and
assembles each plan's :class:`StudyResult`.

>>> [a.name for a in arms_for(["L+UC+CD"], positives=(0.8, 0.9))]
['L+UC(0.8)+CD', 'L+UC(0.9)+CD']
>>> conditions_from("all, L+UC(adaptive)+CD", adaptive=None)
Traceback (most recent call last):
  ...
tutoring.results.ExperimentError: the arm L+UC(adaptive)+CD needs a trained threshold policy
"""

from __future__ import annotations

import copy
import hashlib
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, Self

import attrs
import numpy as np

from ds_grammar import DEFAULT_GRAMMAR
from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from grounding.dataset import split
from tutoring.conditions import CONDITIONS, Condition, ConstantThreshold, Thresholds
from tutoring.costs import DEFAULT_COSTS
from tutoring.fold import Agents, fold_outcome, real_agents, run_fold
from tutoring.journal import JournalWriter, read_journal
from tutoring.parallel import Executor, executor, workers_for
from tutoring.provenance import code_digest, folder_digest, qualified_name
from tutoring.results import (
    ArmInfo,
    Curve,
    ExperimentError,
    FoldResult,
    StudyResult,
    StudySettings,
    summary_table,
    versions,
)
from tutoring.settings import classifier_settings, classifier_text
from tutoring.studydata import StudyData, load_study_data
from tutoring.training import (
    episode_seed,
    policy_classifiers,
    policy_mismatch,
    save_policy,
    train_adaptive,
)

__all__ = [
    "ADAPTIVE",
    "Agents",
    "Arm",
    "ArmInfo",
    "Curve",
    "ExperimentError",
    "FoldResult",
    "FoldTask",
    "StudyData",
    "StudyPlan",
    "StudyResult",
    "StudySettings",
    "arms_for",
    "classifier_settings",
    "conditions_from",
    "episode_seed",
    "fold_seed",
    "load_study_data",
    "plan_study",
    "policy_classifiers",
    "policy_mismatch",
    "real_agents",
    "run_fold",
    "run_plans",
    "run_study",
    "save_policy",
    "study_settings",
    "summary_table",
    "train_adaptive",
]

ADAPTIVE = "L+UC(adaptive)+CD"
"""The adaptive arm's name."""
SAMPLE = 5
"""Dialogues of fold 0 of every arm kept as transcripts: the first three, the middle
one and the last."""


# ------------------------------------------------------------------------------ arms
@attrs.frozen
class Arm:
    """A condition with the threshold policy its learner follows (one curve of Fig. 6).

    ``tagged``: name a constant threshold (``L+UC(0.8)+CD``; set when a study compares
    thresholds); an adaptive policy is always named (``L+UC(adaptive)+CD``).
    """

    condition: Condition
    policy: Any = attrs.field(factory=ConstantThreshold)  # a ThresholdPolicy
    tagged: bool = False

    @property
    def adaptive(self) -> bool:
        return not isinstance(self.policy, ConstantThreshold)

    @property
    def name(self) -> str:
        c = self.condition.name
        if self.adaptive:
            tag = "(adaptive)"
        elif self.tagged:
            tag = f"({self.policy.positive:g})"
        else:
            return c
        return c[:4] + tag + c[4:]

    @property
    def threshold(self) -> str:
        """The constant positive threshold, or ``"adaptive"``."""
        return "adaptive" if self.adaptive else f"{self.policy.positive:g}"

    def policy_key(self) -> str:
        """A digest of the policy's class, code and state (part of the journal key)."""
        p = self.policy
        state = p.to_json() if callable(getattr(p, "to_json", None)) else repr(p)
        cls = type(p)
        text = f"{qualified_name(cls)}\0{code_digest([cls.__module__])}\0{state}"
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def info(self) -> ArmInfo:
        return ArmInfo(self.name, self.condition.name, repr(self.policy)[:200],
                       self.policy_key(), self.threshold)


def arms_for(conditions: Iterable[Condition | str], adaptive: Any = None,
             positives: Sequence[float] = (0.9,)) -> tuple[Arm, ...]:
    """Constant-threshold arms for ``conditions`` (names or values), one per positive
    threshold of ``positives`` for the +UC conditions (named by the threshold when there
    are several; -UC ignores it: one arm), plus the adaptive arm ``L+UC(adaptive)+CD``
    when an ``adaptive`` policy is given."""
    if not positives:
        raise ExperimentError("no positive threshold given", setting="positive")
    many = len(set(positives)) > 1
    arms: list[Arm] = []
    for c in conditions:
        cond = c if isinstance(c, Condition) else Condition.parse(c)
        for p in positives if cond.uncertainty else positives[:1]:
            if not (0.0 <= p <= 1.0):
                raise ExperimentError(f"a positive threshold must be in [0, 1], got {p}",
                                      setting="positive")
            arms.append(Arm(cond, ConstantThreshold(float(p)), many and cond.uncertainty))
    if adaptive is not None:
        arms.append(Arm(Condition.parse("L+UC+CD"), adaptive))
    names = [a.name for a in arms]
    if len(set(names)) != len(names):
        raise ExperimentError(f"an arm is listed twice: {', '.join(names)}",
                              setting="conditions")
    return tuple(arms)


def conditions_from(text: str, adaptive: Any) -> tuple[list[str], bool]:
    """The condition names of a comma-separated list (``all`` for the eight, which may be
    mixed with ``L+UC(adaptive)+CD``), and whether the adaptive arm is asked for (then
    ``adaptive``, the trained policy, must be given). An empty list means all eight."""
    names: list[str] = []
    want_adaptive = False
    for item in (x.strip() for x in text.split(",")):
        if not item:
            continue
        if item.lower() == "all":
            names.extend(c.name for c in CONDITIONS if c.name not in names)
        elif item.lower() == ADAPTIVE.lower():
            want_adaptive = True
        else:
            name = Condition.parse(item).name
            if name in names:
                raise ExperimentError(f"condition {name} is listed twice", setting="conditions")
            names.append(name)
    if want_adaptive and adaptive is None:
        raise ExperimentError(f"the arm {ADAPTIVE} needs a trained threshold policy",
                              setting="policy")
    if not names and not want_adaptive:
        names = [c.name for c in CONDITIONS]
    return names, want_adaptive or adaptive is not None


def fold_seed(seed: int, fold: int) -> int:
    """Fold ``fold``'s split seed: a function of the study seed and the fold only.

    >>> fold_seed(0, 3) == fold_seed(0, 3) != fold_seed(0, 4)
    True
    """
    return int(np.random.SeedSequence([seed, fold, 6]).generate_state(1)[0])


# ------------------------------------------------------------------------------ plans
@attrs.frozen
class FoldTask:
    """Everything one fold needs but the data (which the executor sends once)."""

    arm: Arm
    fold: int
    seed: int
    n_train: int
    step: int
    costs: Any
    agents: Agents
    classifiers: ClassifierSettings
    thresholds: Thresholds
    sample: tuple[int, ...] = ()


def run_task(data: StudyData, task: FoldTask) -> FoldResult:
    """Run one fold task on ``data`` (in a worker process or here)."""
    train, test = split(len(data), task.n_train, task.seed)
    out = fold_outcome(task.arm.condition, data, train, test, copy.deepcopy(task.arm.policy),
                       task.step, task.seed, task.costs, task.agents, task.classifiers,
                       task.thresholds, task.sample)
    return FoldResult(task.arm.name, task.fold, task.seed, out.curve, out.dialogue_seconds,
                      out.test_seconds, out.transcripts)


@attrs.frozen
class StudyPlan:
    """A study ready to run: its settings, arms and data, the folds the journal already
    holds, the folds still to run, and how many journal lines were cut short or damaged."""

    settings: StudySettings
    arms: tuple[Arm, ...]
    data: StudyData = attrs.field(eq=False, repr=False)
    done: tuple[FoldResult, ...]
    todo: tuple[FoldTask, ...]
    damaged: int = 0

    def result(self, new: Iterable[FoldResult] = ()) -> StudyResult:
        folds = sorted([*self.done, *new], key=lambda f: (f.arm, f.fold))
        return StudyResult(self.settings, tuple(a.info() for a in self.arms), tuple(folds),
                           versions())


def study_settings(data: StudyData, n_train: int, step: int, seed: int, costs: Any,
                   agents: Agents, classifiers: ClassifierSettings,
                   thresholds: Thresholds) -> StudySettings:
    """The settings that fix a study's folds, with the identity of every component."""
    ident = agents.identity()
    grammar = getattr(agents.dialogue, "grammar", None) or DEFAULT_GRAMMAR
    return StudySettings(
        len(data), n_train, step, seed, data.fingerprint(), repr(costs),
        classifier_text(classifiers), thresholds.base, data.source,
        f"{Path(grammar).name} {folder_digest(grammar)}",
        ident["learner"], ident["tutor"], ident["dialogue"],
        code_digest(["tutoring.fold", "grounding.dataset"]),
    )


def _arms(conditions: Iterable[Condition | str | Arm]) -> tuple[Arm, ...]:
    arms = tuple(
        c if isinstance(c, Arm) else Arm(c if isinstance(c, Condition) else Condition.parse(c))
        for c in conditions
    )
    if not arms:
        raise ExperimentError("no conditions to run", setting="conditions")
    if len({a.name for a in arms}) != len(arms):
        raise ExperimentError(f"an arm is listed twice: {', '.join(a.name for a in arms)}",
                              setting="conditions")
    return arms


def plan_study(
    conditions: Iterable[Condition | str | Arm],
    data: StudyData,
    *,
    folds: int = 20,
    n_train: int = 500,
    step: int = 10,
    seed: int = 0,
    costs: Any = None,
    agents: Agents | None = None,
    classifiers: ClassifierSettings | None = None,
    thresholds: Thresholds | None = None,
    journal: Path | str | None = None,
) -> StudyPlan:
    """The study of :func:`run_study`, planned: settings checked, the journal read."""
    if folds < 1:
        raise ExperimentError(f"folds must be at least 1, got {folds}", setting="folds")
    if step < 1:
        raise ExperimentError(f"step must be at least 1, got {step}", setting="step")
    if not 0 < n_train < len(data):
        raise ExperimentError(f"train {n_train} must be between 1 and {len(data) - 1} for "
                              f"{len(data)} images", setting="train")
    arms = _arms(conditions)
    costs = DEFAULT_COSTS if costs is None else costs
    agents = real_agents() if agents is None else agents
    classifiers = DEFAULT_SETTINGS if classifiers is None else classifiers
    thresholds = Thresholds() if thresholds is None else thresholds
    settings = study_settings(data, n_train, step, seed, costs, agents, classifiers, thresholds)
    state = read_journal(journal, settings.key())
    sample = tuple(sorted({0, 1, 2, n_train // 2, n_train - 1} & set(range(n_train))))
    done: list[FoldResult] = []
    todo: list[FoldTask] = []
    for k in range(folds):
        for arm in arms:
            hit = state.done.get((arm.policy_key(), arm.name, k))
            if hit is not None:
                done.append(hit)
            else:
                todo.append(FoldTask(arm, k, fold_seed(seed, k), n_train, step, costs, agents,
                                     classifiers, thresholds, sample if k == 0 else ()))
    return StudyPlan(settings, arms, data, tuple(done), tuple(todo), state.damaged)


Progress = Callable[[FoldResult, int, int], None]


def _task_key(plan: StudyPlan, task: FoldTask) -> tuple[str, str, str, int]:
    return plan.settings.key(), task.arm.policy_key(), task.arm.name, task.fold


def run_plans(plans: Sequence[StudyPlan], *, runner: Executor | None = None,
              journal: Path | str | None = None, progress: Progress | None = None
              ) -> list[StudyResult]:
    """Run every plan's remaining folds on ``runner`` (default: this process), plans on
    the same data together and a fold two plans share once, journaling each fold as it
    finishes; each plan's result."""
    runner = executor(1) if runner is None else runner
    owners: dict[tuple[str, str, str, int], list[int]] = {}
    tasks: dict[tuple[str, str, str, int], FoldTask] = {}
    for i, p in enumerate(plans):
        for t in p.todo:
            k = _task_key(p, t)
            owners.setdefault(k, []).append(i)
            tasks.setdefault(k, t)
    total = sum(len(p.done) for p in plans) + len(tasks)
    finished = total - len(tasks)
    new: list[list[FoldResult]] = [[] for _ in plans]
    groups: dict[str, list[tuple[str, str, str, int]]] = {}
    for k in tasks:
        groups.setdefault(plans[owners[k][0]].settings.data, []).append(k)
    with JournalWriter(journal) if journal is not None else _NoJournal() as out:
        for keys in groups.values():
            data = plans[owners[keys[0]][0]].data
            for n, f in runner.map(_run_numbered, list(enumerate(tasks[k] for k in keys)),
                                   shared=data):
                k = keys[n]
                for i in owners[k]:
                    new[i].append(f)
                out.append(k[0], k[1], f)
                finished += 1
                if progress is not None:
                    progress(f, finished, total)
    return [p.result(n) for p, n in zip(plans, new, strict=True)]


def _run_numbered(data: StudyData, numbered: tuple[int, FoldTask]) -> tuple[int, FoldResult]:
    n, task = numbered
    return n, run_task(data, task)


class _NoJournal:
    def append(self, key: str, policy: str, result: FoldResult) -> None:
        pass

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        pass


def run_study(
    conditions: Iterable[Condition | str | Arm] = CONDITIONS,
    data: StudyData | None = None,
    *,
    folds: int = 20,
    n_train: int = 500,
    step: int = 10,
    seed: int = 0,
    n_jobs: int = -1,
    costs: Any = None,
    journal: Path | str | None = None,
    agents: Agents | None = None,
    progress: Progress | None = None,
    classifiers: ClassifierSettings | None = None,
    thresholds: Thresholds | None = None,
    runner: Executor | None = None,
    notice: Callable[[str], None] | None = None,
) -> StudyResult:
    """Run ``folds`` folds of every arm (conditions, or :class:`Arm` values with their
    policies) on ``data`` (default :func:`load_study_data`), on ``runner`` (default:
    ``n_jobs`` local processes, -1 every core).

    ``classifiers``: the learners' classifier settings (default
    :data:`grounding.classifiers.DEFAULT_SETTINGS`; each fold's seed replaces theirs);
    ``thresholds``: the base threshold (the positive one is each arm's policy's).
    ``journal``: a JSON-lines file each finished fold is appended to (flushed at once);
    folds already in it with the same settings, components and policy are not run again;
    ``notice(text)`` hears about journal lines cut short or damaged (their folds run
    again). ``progress(fold, done, total)`` is called in this process as each fold
    finishes.
    """
    plan = plan_study(conditions, load_study_data() if data is None else data, folds=folds,
                      n_train=n_train, step=step, seed=seed, costs=costs, agents=agents,
                      classifiers=classifiers, thresholds=thresholds, journal=journal)
    if plan.damaged and notice is not None:
        notice(f"{journal}: {plan.damaged} line{'s' if plan.damaged != 1 else ''} cut short "
               "or damaged; their folds run again")
    runner = executor(workers_for(n_jobs)) if runner is None else runner
    return run_plans([plan], runner=runner, journal=journal, progress=progress)[0]
