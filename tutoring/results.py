"""The study's values: a fold's learning curve, a fold's result, the settings that fix a
study's folds, and the whole result with its summary and its JSON file.

A fold's :class:`Curve` has one point per learning step plus the starting point (nothing
seen, nothing learned: accuracy 0, cost 0), so its **overall performance** (the paper's
``tan(beta)`` on Fig. 6c, the gradient of the line from the first to the last point of
accuracy against cumulative cost) is ``final accuracy / total cost``.

>>> c = Curve(seen=(0, 10, 20), accuracy=(0.0, 0.3, 0.5), cost=(0.0, 20.0, 25.0),
...           threshold=(0.9, 0.9, 0.9), updates=(0, 40, 60))
>>> c.performance, c.final_accuracy, c.total_cost
(0.02, 0.5, 25.0)
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import platform
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import attrs
import numpy as np

from tutoring.atomic import write_text_atomic
from tutoring.errors import TutoringError

__all__ = [
    "FORMAT",
    "ArmInfo",
    "Curve",
    "ExperimentError",
    "FoldResult",
    "StudyResult",
    "StudySettings",
    "Transcript",
    "summary_table",
    "versions",
]

FORMAT = "dsttr-study/2"


class ExperimentError(TutoringError, ValueError):
    """The study cannot run as asked: bad settings, a missing or foreign result file.

    ``setting`` names the study setting at fault (``"train"``, ``"eta0"``...), if one is,
    so that a command line can say which of its options to change."""

    def __init__(self, message: str, *, setting: str | None = None) -> None:
        super().__init__(message)
        self.setting = setting

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild_error, (type(self), str(self), self.setting))


def _rebuild_error(cls: type[ExperimentError], message: str, setting: str | None
                   ) -> ExperimentError:
    err = ExperimentError.__new__(cls)
    ExperimentError.__init__(err, message, setting=setting)
    return err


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


def _turns(turns: Iterable[Any]) -> tuple[tuple[str, str, tuple[str, ...], float], ...]:
    return tuple((str(s), str(t), tuple(str(a) for a in acts), float(c))
                 for s, t, acts, c in turns)


@attrs.frozen
class Transcript:
    """One dialogue of a fold, kept as a sample: which one (``index``: its position in
    the fold, from 0), its turns ``(speaker, text, acts, cost)`` and its total cost."""

    index: int
    turns: tuple[tuple[str, str, tuple[str, ...], float], ...] = attrs.field(converter=_turns)
    cost: float = attrs.field(converter=float)

    def to_json(self) -> dict[str, Any]:
        return {"index": self.index, "cost": self.cost,
                "turns": [[s, t, list(a), c] for s, t, a, c in self.turns]}

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> Transcript:
        return cls(int(d["index"]), d["turns"], d["cost"])


@attrs.frozen
class FoldResult:
    """One arm's fold: its curve, the fold's split seed, sampled dialogues, and (not part
    of equality) how long its dialogues and tests took."""

    arm: str
    fold: int
    seed: int
    curve: Curve
    dialogue_seconds: float = attrs.field(default=0.0, eq=False)
    test_seconds: float = attrs.field(default=0.0, eq=False)
    transcripts: tuple[Transcript, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {
            "arm": self.arm,
            "fold": self.fold,
            "seed": self.seed,
            "dialogue_seconds": round(self.dialogue_seconds, 4),
            "test_seconds": round(self.test_seconds, 4),
            "curve": self.curve.to_json(),
            "transcripts": [t.to_json() for t in self.transcripts],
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
            tuple(Transcript.from_json(t) for t in d.get("transcripts", ())),
        )


@attrs.frozen
class ArmInfo:
    """What a result file keeps of an arm: its name, condition, threshold policy (its
    ``repr``, a digest, and ``threshold``: the constant positive threshold or
    ``"adaptive"``)."""

    name: str
    condition: str
    policy: str
    policy_digest: str
    threshold: str = ""


def _digest(obj: Any) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:16]


@attrs.frozen
class StudySettings:
    """Everything that fixes a study's folds (but not how many there are): the sizes and
    seed, the data, the costs, the classifier settings, the base threshold, and the
    identity of every component and of the code that computes a fold."""

    n_images: int
    n_train: int
    step: int
    seed: int
    data: str
    """The data's fingerprint (features, labels, categories)."""
    costs: str
    """The cost table (its ``repr``)."""
    classifiers: str = ""
    """The learner's classifier settings but the seed (``alpha=..., eta0=..., ...``)."""
    base: float = 0.5
    """The base confidence threshold."""
    images: str = ""
    """Where the images came from (the built-in set's name or the folder)."""
    grammar: str = ""
    """The grammar folder's name and a digest of its files."""
    learner: str = ""
    """The learner component: ``module:Class version code-digest``."""
    tutor: str = ""
    dialogue: str = ""
    """The dialogue function (the language, costs and everything it calls)."""
    runner: str = ""
    """A digest of the code that runs a fold and tests it."""

    def key(self) -> str:
        """The journal key: a digest of every field."""
        return _digest(attrs.asdict(self))


def versions() -> dict[str, str]:
    """The versions of Python and of the packages that compute a study."""
    out = {"python": platform.python_version()}
    for dist in ("dsttr", "numpy", "scikit-learn", "joblib", "scipy", "distributed"):
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            pass
    return out


def _sd(v: np.ndarray) -> float:
    return float(v.std(ddof=1)) if len(v) > 1 else 0.0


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

    def arm(self, name: str) -> ArmInfo:
        for a in self.arms:
            if a.name == name:
                return a
        raise ExperimentError(f"no arm {name!r} in this study ({', '.join(self.arm_names)})")

    def fold_results(self, arm: str) -> tuple[FoldResult, ...]:
        self.arm(arm)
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
        return write_text_atomic(path, json.dumps(self.to_json(), indent=1) + "\n")

    @classmethod
    def load(cls, path: Path | str) -> StudyResult:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise ExperimentError(f"{path}: cannot be read ({exc})") from None
        try:
            return cls.from_json(json.loads(text))
        except json.JSONDecodeError as exc:
            raise ExperimentError(f"{path}: not JSON ({exc})") from None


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
