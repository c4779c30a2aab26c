"""Training the adaptive threshold on the study's folds, and the policy file.

:func:`train_adaptive` runs SARSA (:func:`tutoring.policy_training.train_policy`) with one
L+UC+CD fold per episode, each on its own split (:func:`episode_seed`, a stream apart
from the study's folds, so the policy is not tested on the splits it learned from).
:func:`save_policy` writes the policy file atomically with the classifier settings it was
trained with; :func:`policy_mismatch` warns when a study uses other settings.

>>> episode_seed(0, 0) == episode_seed(0, 0) != episode_seed(0, 1)
True
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import attrs
import numpy as np

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from grounding.dataset import split
from tutoring.atomic import write_text_atomic
from tutoring.conditions import Condition, ThresholdPolicy, Thresholds
from tutoring.costs import DEFAULT_COSTS
from tutoring.fold import Agents, fold_outcome, real_agents
from tutoring.policy import SarsaSettings
from tutoring.policy_training import TrainingResult, train_policy
from tutoring.results import Curve, ExperimentError
from tutoring.studydata import StudyData

__all__ = ["episode_seed", "policy_classifiers", "policy_mismatch", "save_policy",
           "train_adaptive"]

_POLICY_KEY = "classifiers"


def episode_seed(seed: int, episode: int) -> int:
    """Policy-training episode ``episode``'s split seed."""
    return int(np.random.SeedSequence([seed, episode, 7]).generate_state(1)[0])


def _classifier_fields(s: ClassifierSettings) -> dict[str, Any]:
    d = attrs.asdict(s)
    del d["seed"]
    return d


def save_policy(policy: Any, path: Path | str, classifiers: ClassifierSettings) -> Path:
    """Save a trained :class:`tutoring.policy.AdaptiveThreshold` atomically, as its JSON
    plus the classifier settings it was trained with (key ``"classifiers"``, which
    ``AdaptiveThreshold.load`` ignores)."""
    d = json.loads(policy.to_json())
    d[_POLICY_KEY] = _classifier_fields(classifiers)
    return write_text_atomic(path, json.dumps(d, allow_nan=False) + "\n")


def policy_classifiers(path: Path | str) -> ClassifierSettings:
    """The classifier settings a policy file (:func:`save_policy`) was trained with; a file
    that records none was trained with the default."""
    try:
        d = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ExperimentError(f"{path}: cannot read the policy file ({exc})",
                              setting="policy") from None
    raw = d.get(_POLICY_KEY) if isinstance(d, dict) else None
    if raw is None:
        return DEFAULT_SETTINGS
    try:
        return ClassifierSettings(**raw)
    except (TypeError, ValueError) as exc:
        raise ExperimentError(f"{path}: bad {_POLICY_KEY!r} record ({exc})",
                              setting="policy") from None


def policy_mismatch(path: Path | str, classifiers: ClassifierSettings) -> str | None:
    """A one-line warning if the policy at ``path`` was trained with other classifier
    settings than ``classifiers`` (naming what differs), else ``None``."""
    trained = _classifier_fields(policy_classifiers(path))
    now = _classifier_fields(classifiers)
    diff = [f"{k} {trained[k]!r} (here {now[k]!r})" for k in now if trained.get(k) != now[k]]
    if not diff:
        return None
    return f"{path} was trained with classifier " + ", ".join(diff)


def train_adaptive(
    data: StudyData,
    *,
    episodes: int = 100,
    n_train: int = 500,
    step: int = 10,
    seed: int = 0,
    settings: SarsaSettings | None = None,
    costs: Any = None,
    agents: Agents | None = None,
    checkpoint: Path | str | None = None,
    checkpoint_every: int = 10,
    on_episode: Callable[..., None] | None = None,
    classifiers: ClassifierSettings | None = None,
    thresholds: Thresholds | None = None,
) -> TrainingResult:
    """Train the adaptive threshold on L+UC+CD: episode ``i`` is one fold on the split
    seeded by :func:`episode_seed`, with the learner's ``classifiers`` settings (default
    :data:`grounding.classifiers.DEFAULT_SETTINGS`) and the base threshold of
    ``thresholds``. ``checkpoint``: the greedy policy so far is saved there
    (:func:`save_policy`) every ``checkpoint_every`` episodes and at the end."""
    if not 0 < n_train < len(data):
        raise ExperimentError(f"train {n_train} must be between 1 and {len(data) - 1} for "
                              f"{len(data)} images", setting="train")
    if episodes < 1:
        raise ExperimentError(f"episodes must be at least 1, got {episodes}",
                              setting="episodes")
    if settings is None:
        settings = (SarsaSettings() if n_train == 500
                    else SarsaSettings(seen_max=n_train, bucket=max(1, n_train // 10)))
    costs = DEFAULT_COSTS if costs is None else costs
    agents = real_agents() if agents is None else agents
    cls = DEFAULT_SETTINGS if classifiers is None else classifiers
    condition = Condition.parse("L+UC+CD")

    def run_episode(policy: ThresholdPolicy, i: int) -> Curve:
        s = episode_seed(seed, i)
        train, test = split(len(data), n_train, s)
        return fold_outcome(condition, data, train, test, policy, step, s, costs, agents, cls,
                            thresholds).curve

    def after(result: Any, learner: Any) -> None:
        if checkpoint is not None and (result.index + 1) % max(1, checkpoint_every) == 0:
            save_policy(learner.greedy(), checkpoint, cls)
        if on_episode is not None:
            on_episode(result, learner)

    trained = train_policy(run_episode, episodes, settings, seed, after)
    if checkpoint is not None:
        save_policy(trained.policy, checkpoint, cls)
    return trained
