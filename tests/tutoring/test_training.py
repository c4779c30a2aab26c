"""Training the adaptive threshold on the study's folds, and the policy file."""

from __future__ import annotations

from pathlib import Path

import attrs
import numpy as np
import pytest

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from tests.tutoring.fakes import FAKE, FakeCosts, FakeLearner, synthetic
from tutoring.conditions import Condition, Thresholds
from tutoring.experiment import fold_seed
from tutoring.fold import Agents
from tutoring.policy import AdaptiveThreshold, SarsaSettings
from tutoring.results import ExperimentError
from tutoring.settings import classifier_settings
from tutoring.training import (
    episode_seed,
    policy_classifiers,
    policy_mismatch,
    save_policy,
    train_adaptive,
)

DATA = synthetic()
FAST = ClassifierSettings(eta0=2.0)


def test_episode_seeds_are_apart_from_fold_seeds() -> None:
    assert episode_seed(0, 0) != fold_seed(0, 0)
    assert len({episode_seed(0, i) for i in range(50)}) == 50


def test_train_adaptive_uses_and_records_the_classifier_settings(tmp_path: Path) -> None:
    got: list[ClassifierSettings] = []

    def learner(c: Condition, t: Thresholds, s: ClassifierSettings) -> FakeLearner:
        got.append(s)
        return FakeLearner(c, t, s)

    path = tmp_path / "policy.json"
    trained = train_adaptive(DATA, episodes=2, n_train=40, costs=FakeCosts(),
                             agents=Agents(learner, FAKE.tutor, FAKE.dialogue),
                             checkpoint=path, checkpoint_every=1, classifiers=FAST)
    assert got == [attrs.evolve(FAST, seed=episode_seed(0, i)) for i in range(2)]
    assert AdaptiveThreshold.load(path) == trained.policy  # still a policy file
    assert policy_classifiers(path) == attrs.evolve(FAST, seed=0)
    assert policy_mismatch(path, FAST) is None
    warning = policy_mismatch(path, DEFAULT_SETTINGS)
    assert warning is not None and f"eta0 2.0 (here {DEFAULT_SETTINGS.eta0})" in warning
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]  # written atomically


def test_train_adaptive_rejects_bad_sizes() -> None:
    with pytest.raises(ExperimentError, match="train") as err:
        train_adaptive(DATA, episodes=1, n_train=len(DATA), agents=FAKE, costs=FakeCosts())
    assert err.value.setting == "train"
    with pytest.raises(ExperimentError, match="episodes"):
        train_adaptive(DATA, episodes=0, n_train=40, agents=FAKE, costs=FakeCosts())


def test_a_policy_file_without_a_record_was_trained_with_the_default(tmp_path: Path) -> None:
    p = AdaptiveThreshold.from_array(np.zeros(SarsaSettings().shape))
    p.save(tmp_path / "old.json")
    assert policy_classifiers(tmp_path / "old.json") == DEFAULT_SETTINGS
    assert policy_mismatch(tmp_path / "old.json", DEFAULT_SETTINGS) is None
    save_policy(p, tmp_path / "new.json", classifier_settings(1.0))
    assert AdaptiveThreshold.load(tmp_path / "new.json") == p
    assert policy_classifiers(tmp_path / "new.json").eta0 == 1.0
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(ExperimentError, match="cannot read the policy file"):
        policy_classifiers(tmp_path / "bad.json")
