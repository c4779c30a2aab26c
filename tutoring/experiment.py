"""The study: folds of tutoring dialogues per condition, learning curves, the result file.

A **fold** (:func:`run_fold`) gives a fresh learner of one condition the training images one
dialogue each (:func:`tutoring.dialogue.tutoring_dialogue` with the simulated
:class:`tutoring.tutor.Tutor`), in the split's order; a **learning step** is ``step`` (10)
dialogues, after which the classifiers are tested on the held-out images (mean over colour
and shape of :func:`grounding.evaluate.group_accuracy`) and the threshold policy sees a
:class:`~tutoring.conditions.StepObservation` and chooses the positive threshold for the next
step. The fold's :class:`Curve` has one point per step plus the starting point (nothing
seen, nothing learned: accuracy 0, cost 0), so its **overall performance** (the paper's
``tan(beta)`` on Fig. 6c, the gradient of the line from the first to the last point of
accuracy against cumulative cost) is ``final accuracy / total cost``.

A **study** (:func:`run_study`) runs ``folds`` folds of every arm (a condition with its
threshold policy: the eight constant-threshold conditions, optionally the adaptive one);
fold ``k`` uses the same seeded random ``n_train``/rest split (:func:`grounding.dataset.split`)
in every arm, and its seed depends only on the study seed and ``k``, so the result is the
same whatever ``n_jobs`` is and however many folds were asked for. Folds run in parallel
in joblib's loky processes; each finished fold is appended to a journal at once, and a
rerun with the same settings resumes from it (law ``test_resume_equals_uninterrupted``).

>>> import numpy as np
>>> c = Curve(seen=(0, 10, 20), accuracy=(0.0, 0.3, 0.5), cost=(0.0, 20.0, 25.0),
...           threshold=(0.9, 0.9, 0.9), updates=(0, 40, 60))
>>> c.performance, c.final_accuracy, c.total_cost
(0.02, 0.5, 25.0)
"""

from __future__ import annotations

import copy
import hashlib
import importlib.metadata
import json
import math
import os
import platform
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import attrs
import numpy as np

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from grounding.dataset import split
from grounding.evaluate import group_accuracy
from tutoring.conditions import (
    CONDITIONS,
    Condition,
    ConstantThreshold,
    StepObservation,
    ThresholdPolicy,
    Thresholds,
)
from tutoring.errors import TutoringError

__all__ = [
    "GROUPS",
    "Agents",
    "Arm",
    "ArmInfo",
    "Curve",
    "ExperimentError",
    "FoldResult",
    "StudyData",
    "StudyResult",
    "StudySettings",
    "arms_for",
    "classifier_settings",
    "episode_seed",
    "fold_seed",
    "load_study_data",
    "policy_classifiers",
    "policy_mismatch",
    "real_agents",
    "run_fold",
    "run_study",
    "save_policy",
    "summary_table",
    "train_adaptive",
]

FORMAT = "dsttr-study/1"
GROUPS = ("color", "shape")
"""The attribute groups, named as the grammar's categories (``color(p)``, ``shape(p)``)."""
_GROUP_OF_COLUMN = {"colour": "color", "color": "color", "shape": "shape"}


class ExperimentError(TutoringError, ValueError):
    """The study cannot run as asked: bad settings, a missing or foreign result file."""


# ------------------------------------------------------------------------------- data
def _array_eq(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a, b))


@attrs.frozen
class StudyData:
    """Feature rows ``X`` and each row's ``(colour, shape)`` label, in :data:`GROUPS` order."""

    X: np.ndarray = attrs.field(eq=attrs.cmp_using(eq=_array_eq), repr=False)
    labels: tuple[tuple[str, ...], ...] = attrs.field(repr=False)
    groups: tuple[str, ...] = GROUPS

    def __attrs_post_init__(self) -> None:
        if len(self.X) != len(self.labels):
            raise ExperimentError(f"{len(self.X)} feature rows but {len(self.labels)} labels")
        if any(len(row) != len(self.groups) for row in self.labels):
            raise ExperimentError(f"every label row needs one value per group {self.groups}")

    def __len__(self) -> int:
        return len(self.labels)

    def truth(self, i: int) -> dict[str, str]:
        """What the omniscient tutor knows about image ``i``: ``{"color": "red", ...}``."""
        return dict(zip(self.groups, self.labels[i], strict=True))

    def fingerprint(self) -> str:
        """A short hash of the features and labels (a result file records it)."""
        h = hashlib.sha1(np.ascontiguousarray(self.X, dtype=np.float32).tobytes())
        h.update(json.dumps([self.groups, self.labels]).encode())
        return h.hexdigest()[:16]


def load_study_data(
    n: int = 600, seed: int = 0, cache_dir: Path | str | None = None, n_jobs: int = -1
) -> StudyData:
    """The built-in rendered set (:func:`grounding.dataset.builtin_dataset`) with its
    features (:class:`grounding.features.FeatureExtractor`, cached: only the first call
    computes them); labels colour and shape, groups named :data:`GROUPS`."""
    from grounding.dataset import builtin_dataset
    from grounding.features import FeatureExtractor

    ds = builtin_dataset(n=n, seed=seed, cache_dir=cache_dir)
    try:
        cols = [ds.groups.index(c) for c in ("colour", "shape")]
    except ValueError:
        raise ExperimentError(
            f"the built-in set has groups {ds.groups}, expected colour, shape"
        ) from None
    X = FeatureExtractor(cache_dir=cache_dir, n_jobs=n_jobs).features(ds.paths)
    labels = tuple(tuple(row[c] for c in cols) for row in ds.labels)
    return StudyData(X, labels, tuple(_GROUP_OF_COLUMN[ds.groups[c]] for c in cols))


# ------------------------------------------------------------------------------ a fold
def _floats(xs: Iterable[float]) -> tuple[float, ...]:
    return tuple(float(x) for x in xs)


def _ints(xs: Iterable[int]) -> tuple[int, ...]:
    return tuple(int(x) for x in xs)


@attrs.frozen
class Curve:
    """One fold's learning curve: one point before any dialogue, then one per step.

    ``seen``: training instances seen; ``accuracy``: mean test accuracy over the groups;
    ``cost``: cumulative tutoring cost; ``threshold``: the positive threshold used in the
    step that ended at the point (at the first point: the one chosen for the first step);
    ``updates``: cumulative classifier updates.
    """

    seen: tuple[int, ...] = attrs.field(converter=_ints)
    accuracy: tuple[float, ...] = attrs.field(converter=_floats)
    cost: tuple[float, ...] = attrs.field(converter=_floats)
    threshold: tuple[float, ...] = attrs.field(converter=_floats)
    updates: tuple[int, ...] = attrs.field(converter=_ints)

    def __attrs_post_init__(self) -> None:
        n = len(self.seen)
        if n == 0 or any(
            len(t) != n for t in (self.accuracy, self.cost, self.threshold, self.updates)
        ):
            raise ExperimentError(
                "a curve needs the same, non-zero number of values in every series"
            )

    @property
    def performance(self) -> float:
        """Overall performance: the gradient of accuracy against cost from the first point
        to the last (``tan(beta)``; 0 when the fold cost the tutor nothing)."""
        dc = self.cost[-1] - self.cost[0]
        return (self.accuracy[-1] - self.accuracy[0]) / dc if dc > 0 else 0.0

    @property
    def final_accuracy(self) -> float:
        return self.accuracy[-1]

    @property
    def total_cost(self) -> float:
        return self.cost[-1]

    def to_json(self) -> dict[str, list[Any]]:
        return {k: list(v) for k, v in attrs.asdict(self).items()}

    @classmethod
    def from_json(cls, d: Mapping[str, Sequence[Any]]) -> Curve:
        return cls(**{f.name: d[f.name] for f in attrs.fields(cls)})


@attrs.frozen
class Agents:
    """The parts of one tutoring dialogue a fold needs (Part A's, or test doubles).

    ``learner(condition, thresholds, settings)`` makes a fresh learner (it has mutable
    ``thresholds`` and ``classifiers``); ``tutor()`` the simulated tutor; ``dialogue(learner,
    tutor, x, truth, costs=..., rng=...)`` runs one dialogue and returns a record with
    ``cost`` and ``updates`` (``rng``: the fold's generator, for the tutor's question order
    under tutor initiative).
    """

    learner: Callable[[Condition, Thresholds, ClassifierSettings], Any]
    tutor: Callable[[], Any]
    dialogue: Callable[..., Any]
    finish: Callable[[], None] | None = None
    """Called after every fold (the real one saves the language cache to disk, so other
    worker processes and later runs find the realisations already made)."""


def _real_learner(
    condition: Condition, thresholds: Thresholds, settings: ClassifierSettings
) -> Any:
    from tutoring.learner import Learner

    return Learner(condition, thresholds, settings)


def _real_tutor() -> Any:
    from tutoring.tutor import Tutor

    return Tutor()


def _real_dialogue(
    learner: Any,
    tutor: Any,
    x: np.ndarray,
    truth: Mapping[str, str],
    *,
    costs: Any,
    rng: np.random.Generator,
) -> Any:
    from tutoring.dialogue import tutoring_dialogue

    return tutoring_dialogue(learner, tutor, x, truth, costs=costs, rng=rng)


def _real_finish() -> None:
    from tutoring.language import default_language

    default_language().save()


def real_agents() -> Agents:
    """Part A's :class:`~tutoring.learner.Learner`, :class:`~tutoring.tutor.Tutor` and
    :func:`~tutoring.dialogue.tutoring_dialogue` (imported when first used)."""
    return Agents(_real_learner, _real_tutor, _real_dialogue, _real_finish)


def _default_costs() -> Any:
    from tutoring.costs import DEFAULT_COSTS

    return DEFAULT_COSTS


@attrs.frozen
class _Timing:
    dialogue: float = 0.0
    test: float = 0.0
    dialogues: int = 0


def _run_fold(
    condition: Condition,
    data: StudyData,
    train: Sequence[int],
    test: Sequence[int],
    policy: ThresholdPolicy,
    step: int,
    seed: int,
    costs: Any,
    agents: Agents,
    classifiers: ClassifierSettings = DEFAULT_SETTINGS,
) -> tuple[Curve, _Timing]:
    from threadpoolctl import threadpool_limits

    if step < 1:
        raise ExperimentError(f"a learning step needs at least one dialogue, got {step}")
    _check_classifiers(classifiers)
    # One BLAS thread: the products are small, and parallel folds already use every core.
    with threadpool_limits(1):
        return _steps(condition, data, train, test, policy, step, seed, costs, agents, classifiers)


def _steps(
    condition: Condition,
    data: StudyData,
    train: Sequence[int],
    test: Sequence[int],
    policy: ThresholdPolicy,
    step: int,
    seed: int,
    costs: Any,
    agents: Agents,
    classifiers: ClassifierSettings,
) -> tuple[Curve, _Timing]:
    thresholds = Thresholds().with_positive(policy.start())
    learner = agents.learner(condition, thresholds, attrs.evolve(classifiers, seed=seed))
    tutor = agents.tutor()
    rng = np.random.default_rng(np.random.SeedSequence([seed, 5]))
    # The classifiers compute in float64: convert once, not at every judgement (the same
    # numbers either way).
    X = np.asarray(data.X, dtype=np.float64)
    X_test = np.ascontiguousarray(X[list(test)])
    labels_test = [data.labels[i] for i in test]
    everyone = range(len(labels_test))

    def accuracy() -> float:
        acc = group_accuracy(learner.classifiers, X_test, labels_test, data.groups, everyone)
        return float(np.mean([acc[g] for g in data.groups]))

    seen, accs, costs_, ths, ups = [0], [accuracy()], [0.0], [learner.thresholds.positive], [0]
    t_dialogue = t_test = 0.0
    for start in range(0, len(train), step):
        used = learner.thresholds.positive
        step_cost, step_updates = 0.0, 0
        t0 = time.perf_counter()
        for i in train[start : start + step]:
            record = agents.dialogue(learner, tutor, X[i], data.truth(i), costs=costs, rng=rng)
            step_cost += float(record.cost)
            step_updates += int(record.updates)
        t1 = time.perf_counter()
        acc = accuracy()
        t_test += time.perf_counter() - t1
        t_dialogue += t1 - t0
        seen.append(min(start + step, len(train)))
        accs.append(acc)
        costs_.append(costs_[-1] + step_cost)
        ths.append(used)
        ups.append(ups[-1] + step_updates)
        obs = StepObservation(seen[-1], used, acc, acc - accs[-2], step_cost)
        learner.thresholds = learner.thresholds.with_positive(policy.next(obs))
    if agents.finish is not None:
        agents.finish()
    return Curve(seen, accs, costs_, ths, ups), _Timing(t_dialogue, t_test, len(train))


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
) -> Curve:
    """One fold: a fresh learner of ``condition`` is tutored on ``train`` (in that order),
    tested on ``test`` after every ``step`` dialogues; ``policy`` (default
    ``ConstantThreshold(0.9)``) sets the positive threshold step by step; ``seed`` seeds the
    learner's classifiers and the tutor's question order (the fold's only randomness).
    ``policy`` is used as given (a learning policy learns); :func:`run_study` hands each
    fold its own copy. ``classifiers``: the learner's classifier settings (default
    :data:`grounding.classifiers.DEFAULT_SETTINGS`); their ``seed`` is replaced by
    ``seed``."""
    return _run_fold(
        condition,
        data,
        train,
        test,
        ConstantThreshold() if policy is None else policy,
        step,
        seed,
        _default_costs() if costs is None else costs,
        real_agents() if agents is None else agents,
        DEFAULT_SETTINGS if classifiers is None else classifiers,
    )[0]


# ------------------------------------------------------------------- classifier settings
def classifier_settings(eta0: float | None = None) -> ClassifierSettings:
    """The study's classifier settings: :data:`grounding.classifiers.DEFAULT_SETTINGS` with
    the learning rate ``eta0`` (a finite number > 0; default the grounding default).

    >>> classifier_settings(1.0).eta0, classifier_settings() == DEFAULT_SETTINGS
    (1.0, True)
    """
    if eta0 is None:
        return DEFAULT_SETTINGS
    if not (math.isfinite(eta0) and eta0 > 0):
        raise ExperimentError(f"--eta0 must be a finite number > 0, got {eta0}")
    return attrs.evolve(DEFAULT_SETTINGS, eta0=float(eta0))


def _check_classifiers(s: ClassifierSettings) -> None:
    if not isinstance(s, ClassifierSettings):
        raise ExperimentError(f"classifiers must be ClassifierSettings, got {type(s).__name__}")
    if not math.isfinite(s.eta0):
        raise ExperimentError(f"eta0 must be finite, got {s.eta0}")


def _classifier_fields(s: ClassifierSettings) -> dict[str, Any]:
    """The settings a study shares over its folds (the seed is each fold's own)."""
    d = attrs.asdict(s)
    del d["seed"]
    return d


def _classifier_text(s: ClassifierSettings) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in _classifier_fields(s).items())


_DEFAULT_CLASSIFIERS = _classifier_text(DEFAULT_SETTINGS)
_POLICY_KEY = "classifiers"


def save_policy(policy: Any, path: Path | str, classifiers: ClassifierSettings) -> Path:
    """Save a trained :class:`tutoring.policy.AdaptiveThreshold` as its JSON plus the
    classifier settings it was trained with (key ``"classifiers"``, which
    ``AdaptiveThreshold.load`` ignores)."""
    d = json.loads(policy.to_json())
    d[_POLICY_KEY] = _classifier_fields(classifiers)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(d, allow_nan=False) + "\n", encoding="utf-8")
    return path


def policy_classifiers(path: Path | str) -> ClassifierSettings:
    """The classifier settings a policy file (:func:`save_policy`) was trained with; a file
    that records none was trained before the setting existed, with the default."""
    try:
        d = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ExperimentError(f"{path}: cannot read the policy file ({exc})") from None
    raw = d.get(_POLICY_KEY) if isinstance(d, dict) else None
    if raw is None:
        return DEFAULT_SETTINGS
    try:
        return ClassifierSettings(**raw)
    except (TypeError, ValueError) as exc:
        raise ExperimentError(f"{path}: bad {_POLICY_KEY!r} record ({exc})") from None


def policy_mismatch(path: Path | str, classifiers: ClassifierSettings) -> str | None:
    """A one-line warning if the policy at ``path`` was trained with other classifier
    settings than ``classifiers`` (naming what differs), else ``None``."""
    trained = _classifier_fields(policy_classifiers(path))
    now = _classifier_fields(classifiers)
    diff = [f"{k} {trained[k]!r} (here {now[k]!r})" for k in now if trained.get(k) != now[k]]
    if not diff:
        return None
    return f"{path} was trained with classifier " + ", ".join(diff)


# ------------------------------------------------------------------------------ a study
def _digest(obj: Any) -> str:
    return hashlib.sha1(repr(obj).encode()).hexdigest()[:16]


@attrs.frozen
class Arm:
    """A condition with the threshold policy its learner follows (one curve of Fig. 6)."""

    condition: Condition
    policy: Any = attrs.field(factory=ConstantThreshold)  # a ThresholdPolicy

    @property
    def adaptive(self) -> bool:
        return not isinstance(self.policy, ConstantThreshold)

    @property
    def name(self) -> str:
        """``L+UC+CD``; ``L+UC(adaptive)+CD`` for a non-constant policy; a constant
        threshold other than 0.9 is named too: ``L+UC(0.8)+CD``."""
        c = self.condition.name
        if self.adaptive:
            tag = "(adaptive)"
        elif self.policy.positive != ConstantThreshold().positive:
            tag = f"({self.policy.positive:g})"
        else:
            return c
        return c[:4] + tag + c[4:]

    def info(self) -> ArmInfo:
        return ArmInfo(
            self.name, self.condition.name, repr(self.policy)[:200], _digest(self.policy)
        )


@attrs.frozen
class ArmInfo:
    """What a result file keeps of an arm: names and a digest of its policy."""

    name: str
    condition: str
    policy: str
    policy_digest: str


def arms_for(conditions: Iterable[Condition | str], adaptive: Any = None) -> tuple[Arm, ...]:
    """Constant-threshold arms for ``conditions`` (names or values), plus the adaptive arm
    ``L+UC(adaptive)+CD`` when an ``adaptive`` policy is given."""
    arms = [Arm(c if isinstance(c, Condition) else Condition.parse(c)) for c in conditions]
    if adaptive is not None:
        arms.append(Arm(Condition.parse("L+UC+CD"), adaptive))
    names = [a.name for a in arms]
    if len(set(names)) != len(names):
        raise ExperimentError(f"an arm is listed twice: {', '.join(names)}")
    return tuple(arms)


@attrs.frozen
class StudySettings:
    """Everything that fixes a study's folds (but not how many there are)."""

    n_images: int
    n_train: int
    step: int
    seed: int
    data: str  # StudyData.fingerprint()
    costs: str  # repr of the cost table
    classifiers: str = _DEFAULT_CLASSIFIERS
    """The learner's classifier settings but the seed (``alpha=..., eta0=..., ...``)."""

    def key(self) -> str:
        """The journal key. With the default classifier settings it is the key of the
        settings before they had ``classifiers`` (those journals were run with the default
        and still resume)."""
        t = attrs.astuple(self)
        return _digest(t[:-1] if self.classifiers == _DEFAULT_CLASSIFIERS else t)


@attrs.frozen
class FoldResult:
    """One arm's fold: its curve, the fold's split seed, and (not part of equality) how
    long its dialogues and tests took."""

    arm: str
    fold: int
    seed: int
    curve: Curve
    dialogue_seconds: float = attrs.field(default=0.0, eq=False)
    test_seconds: float = attrs.field(default=0.0, eq=False)

    def to_json(self) -> dict[str, Any]:
        return {
            "arm": self.arm,
            "fold": self.fold,
            "seed": self.seed,
            "dialogue_seconds": round(self.dialogue_seconds, 4),
            "test_seconds": round(self.test_seconds, 4),
            "curve": self.curve.to_json(),
        }

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> FoldResult:
        return cls(
            str(d["arm"]),
            int(d["fold"]),
            int(d["seed"]),
            Curve.from_json(d["curve"]),
            float(d.get("dialogue_seconds", 0.0)),
            float(d.get("test_seconds", 0.0)),
        )


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for dist in ("dsttr", "numpy", "scikit-learn", "joblib", "scipy"):
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            pass
    return out


@attrs.frozen
class StudyResult:
    """Every arm's fold curves, with the settings and package versions that made them."""

    settings: StudySettings
    arms: tuple[ArmInfo, ...]
    folds: tuple[FoldResult, ...]
    versions: Mapping[str, str] = attrs.field(factory=dict, eq=False)

    @property
    def arm_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.arms)

    def fold_results(self, arm: str) -> tuple[FoldResult, ...]:
        if arm not in self.arm_names:
            raise ExperimentError(f"no arm {arm!r} in this study ({', '.join(self.arm_names)})")
        return tuple(sorted((f for f in self.folds if f.arm == arm), key=lambda f: f.fold))

    def curves(self, arm: str) -> tuple[Curve, ...]:
        """``arm``'s fold curves, in fold order."""
        return tuple(f.curve for f in self.fold_results(arm))

    def performance(self, arm: str) -> np.ndarray:
        """Per fold: overall performance (gradient of accuracy against cost)."""
        return np.array([c.performance for c in self.curves(arm)])

    def mean_curve(self, arm: str) -> Curve:
        """The point-wise mean over folds (the curves of the paper's Fig. 6)."""
        cs = self.curves(arm)
        if not cs:
            raise ExperimentError(f"arm {arm!r} has no finished folds")
        if len({c.seen for c in cs}) != 1:
            raise ExperimentError(f"arm {arm!r}: folds of different lengths")

        def mean(name: str) -> list[float]:
            return list(np.mean([getattr(c, name) for c in cs], axis=0))

        return Curve(
            cs[0].seen,
            mean("accuracy"),
            mean("cost"),
            mean("threshold"),
            np.rint(mean("updates")).astype(int),
        )

    def summary(self) -> list[dict[str, Any]]:
        """Per arm: folds, final accuracy, total cost and overall performance (mean, sd)."""
        rows = []
        for a in self.arm_names:
            cs = self.curves(a)
            if not cs:
                continue
            acc = np.array([c.final_accuracy for c in cs])
            cost = np.array([c.total_cost for c in cs])
            perf = self.performance(a)
            rows.append(
                {
                    "arm": a,
                    "folds": len(cs),
                    "accuracy": float(acc.mean()),
                    "accuracy_sd": _sd(acc),
                    "cost": float(cost.mean()),
                    "cost_sd": _sd(cost),
                    "performance": float(perf.mean()),
                    "performance_sd": _sd(perf),
                }
            )
        return rows

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "settings": attrs.asdict(self.settings),
            "arms": [attrs.asdict(a) for a in self.arms],
            "versions": dict(self.versions),
            "summary": self.summary(),
            "folds": [f.to_json() for f in sorted(self.folds, key=lambda f: (f.arm, f.fold))],
        }

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> StudyResult:
        if d.get("format") != FORMAT:
            raise ExperimentError(
                f"not a study result (format {d.get('format')!r}, expected {FORMAT!r})"
            )
        try:
            return cls(
                StudySettings(**d["settings"]),
                tuple(ArmInfo(**a) for a in d["arms"]),
                tuple(FoldResult.from_json(f) for f in d["folds"]),
                dict(d.get("versions", {})),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ExperimentError(f"malformed study result: {exc}") from None

    def save(self, path: Path | str) -> Path:
        """Write the JSON atomically (a temporary file renamed over ``path``)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(self.to_json(), indent=1) + "\n", encoding="utf-8")
        tmp.replace(path)
        return path

    @classmethod
    def load(cls, path: Path | str) -> StudyResult:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise ExperimentError(f"{path}: cannot be read ({exc.strerror or exc})") from None
        try:
            return cls.from_json(json.loads(text))
        except json.JSONDecodeError as exc:
            raise ExperimentError(f"{path}: not JSON ({exc})") from None


def _sd(v: np.ndarray) -> float:
    return float(v.std(ddof=1)) if len(v) > 1 else 0.0


def fold_seed(seed: int, fold: int) -> int:
    """Fold ``fold``'s split seed: a function of the study seed and the fold only.

    >>> fold_seed(0, 3) == fold_seed(0, 3) != fold_seed(0, 4)
    True
    """
    return int(np.random.SeedSequence([seed, fold, 6]).generate_state(1)[0])


def _fold_task(
    arm: Arm,
    fold: int,
    fseed: int,
    data: StudyData,
    n_train: int,
    step: int,
    costs: Any,
    agents: Agents,
    classifiers: ClassifierSettings,
) -> FoldResult:
    train, test = split(len(data), n_train, fseed)
    policy = copy.deepcopy(arm.policy)
    curve, t = _run_fold(
        arm.condition, data, train, test, policy, step, fseed, costs, agents, classifiers
    )
    return FoldResult(arm.name, fold, fseed, curve, t.dialogue, t.test)


def _read_journal(path: Path, key: str) -> dict[tuple[str, str, int], FoldResult]:
    done: dict[tuple[str, str, int], FoldResult] = {}
    if not path.is_file():
        return done
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            d = json.loads(line)
            if d.get("settings") != key:
                continue
            f = FoldResult.from_json(d["result"])
            done[(str(d["policy"]), f.arm, f.fold)] = f
        except (json.JSONDecodeError, KeyError, TypeError, ValueError, ExperimentError):
            continue  # a line cut short by an interrupted run
    return done


def _journal_line(key: str, arm: Arm, f: FoldResult) -> str:
    return json.dumps({"settings": key, "policy": _digest(arm.policy), "result": f.to_json()})


def _workers(n_jobs: int) -> int:
    return (os.cpu_count() or 1) if n_jobs < 0 else max(1, n_jobs)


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
    progress: Callable[[FoldResult, int, int], None] | None = None,
    classifiers: ClassifierSettings | None = None,
) -> StudyResult:
    """Run ``folds`` folds of every arm (conditions, or :class:`Arm` values with their
    policies) on ``data`` (default :func:`load_study_data`), ``n_jobs`` in parallel.
    ``classifiers``: the learners' classifier settings (default
    :data:`grounding.classifiers.DEFAULT_SETTINGS`; each fold's seed replaces theirs),
    recorded in the result's settings.

    ``journal``: a JSON-lines file each finished fold is appended to (flushed at once); folds
    already in it with the same settings and policy are not run again. ``progress(fold,
    done, total)`` is called in this process as each fold finishes.
    """
    from joblib import Parallel, delayed

    if folds < 1:
        raise ExperimentError(f"--folds must be at least 1, got {folds}")
    arms = tuple(
        c if isinstance(c, Arm) else Arm(c if isinstance(c, Condition) else Condition.parse(c))
        for c in conditions
    )
    if not arms:
        raise ExperimentError("no conditions to run")
    if len({a.name for a in arms}) != len(arms):
        raise ExperimentError(f"an arm is listed twice: {', '.join(a.name for a in arms)}")
    if step < 1:
        raise ExperimentError(f"--step must be at least 1, got {step}")
    data = load_study_data() if data is None else data
    if not 0 < n_train < len(data):
        raise ExperimentError(
            f"--train {n_train} must be between 1 and {len(data) - 1} for {len(data)} images"
        )
    costs = _default_costs() if costs is None else costs
    agents = real_agents() if agents is None else agents
    classifiers = DEFAULT_SETTINGS if classifiers is None else classifiers
    _check_classifiers(classifiers)
    settings = StudySettings(
        len(data),
        n_train,
        step,
        seed,
        data.fingerprint(),
        repr(costs),
        _classifier_text(classifiers),
    )
    key = settings.key()
    path = Path(journal) if journal is not None else None
    done = _read_journal(path, key) if path is not None else {}
    results: list[FoldResult] = []
    todo: list[tuple[Arm, int]] = []
    for k in range(folds):
        for arm in arms:
            hit = done.get((_digest(arm.policy), arm.name, k))
            if hit is not None:
                results.append(hit)
            else:
                todo.append((arm, k))
    total = len(todo) + len(results)
    if todo:
        out = None
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            out = path.open("a", encoding="utf-8")
        try:
            tasks = (
                delayed(_fold_task)(
                    arm, k, fold_seed(seed, k), data, n_train, step, costs, agents, classifiers
                )
                for arm, k in todo
            )
            workers = min(_workers(n_jobs), len(todo))
            stream: Iterator[FoldResult]
            if workers == 1:
                stream = (fn(*a, **kw) for fn, a, kw in tasks)
            else:
                stream = Parallel(n_jobs=workers, backend="loky", return_as="generator_unordered")(
                    tasks
                )
            by_name = {a.name: a for a in arms}
            for f in stream:
                results.append(f)
                if out is not None:
                    out.write(_journal_line(key, by_name[f.arm], f) + "\n")
                    out.flush()
                    os.fsync(out.fileno())
                if progress is not None:
                    progress(f, len(results), total)
        finally:
            if out is not None:
                out.close()
    return StudyResult(
        settings,
        tuple(a.info() for a in arms),
        tuple(sorted(results, key=lambda f: (f.arm, f.fold))),
        _versions(),
    )


def summary_table(result: StudyResult) -> str:
    """Per arm: folds, final accuracy, total tutoring cost and overall performance, each the
    mean (and sd) over folds."""
    rows = result.summary()
    width = max([len("condition")] + [len(r["arm"]) for r in rows])
    head = (
        f"{'condition':<{width}}  {'folds':>5}  {'accuracy':>15}  {'cost':>17}  "
        f"{'performance (dAcc/cost)':>25}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['arm']:<{width}}  {r['folds']:>5}  "
            f"{r['accuracy']:7.3f} \u00b1{r['accuracy_sd']:6.3f}  "
            f"{r['cost']:8.1f} \u00b1{r['cost_sd']:7.1f}  "
            f"{r['performance']:12.3e} \u00b1{r['performance_sd']:10.2e}"
        )
    return "\n".join(lines)


def episode_seed(seed: int, episode: int) -> int:
    """Policy-training episode ``episode``'s split seed (a stream apart from the study's
    :func:`fold_seed`, so the adaptive policy is not trained on the splits it is tested on).

    >>> episode_seed(0, 0) != fold_seed(0, 0)
    True
    """
    return int(np.random.SeedSequence([seed, episode, 7]).generate_state(1)[0])


def train_adaptive(
    data: StudyData | None = None,
    *,
    episodes: int = 100,
    n_train: int = 500,
    step: int = 10,
    seed: int = 0,
    settings: Any = None,
    costs: Any = None,
    agents: Agents | None = None,
    checkpoint: Path | str | None = None,
    checkpoint_every: int = 10,
    on_episode: Callable[..., None] | None = None,
    classifiers: ClassifierSettings | None = None,
) -> Any:
    """Train the adaptive threshold (:func:`tutoring.policy.train_policy`, SARSA) on
    L+UC+CD: episode ``i`` is one fold on the split seeded by :func:`episode_seed`, with
    the learner's ``classifiers`` settings (default
    :data:`grounding.classifiers.DEFAULT_SETTINGS`). ``checkpoint``: the greedy policy so
    far is saved there (:func:`save_policy`, recording ``classifiers``) every
    ``checkpoint_every`` episodes and at the end. Returns the
    :class:`tutoring.policy.TrainingResult`."""

    from tutoring.policy import SarsaSettings, train_policy

    data = load_study_data() if data is None else data
    if not 0 < n_train < len(data):
        raise ExperimentError(
            f"--train {n_train} must be between 1 and {len(data) - 1} for {len(data)} images"
        )
    if settings is None:
        settings = (
            SarsaSettings()
            if n_train == 500
            else SarsaSettings(seen_max=n_train, bucket=max(1, n_train // 10))
        )
    costs = _default_costs() if costs is None else costs
    agents = real_agents() if agents is None else agents
    cls = DEFAULT_SETTINGS if classifiers is None else classifiers
    _check_classifiers(cls)
    condition = Condition.parse("L+UC+CD")

    def run_episode(policy: ThresholdPolicy, i: int) -> Curve:
        s = episode_seed(seed, i)
        train, test = split(len(data), n_train, s)
        return _run_fold(condition, data, train, test, policy, step, s, costs, agents, cls)[0]

    def after(result: Any, learner: Any) -> None:
        if checkpoint is not None and (result.index + 1) % max(1, checkpoint_every) == 0:
            save_policy(learner.greedy(), checkpoint, cls)
        if on_episode is not None:
            on_episode(result, learner)

    trained = train_policy(run_episode, episodes, settings, seed, after)
    if checkpoint is not None:
        save_policy(trained.policy, checkpoint, cls)
    return trained
