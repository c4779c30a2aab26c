"""Training the adaptive threshold (tutoring/policy_training.py): every episode recorded,
continuing from a saved policy, and the errors of bad training calls."""

from __future__ import annotations

import numpy as np
import pytest

from tests.tutoring.test_policy import Curve, falling, synthetic
from tutoring.policy import DOWN, AdaptiveThreshold, PolicyError, SarsaSettings, SarsaThreshold
from tutoring.policy_training import EpisodeResult, TrainingResult, train_policy


def test_training_result_records_every_episode() -> None:
    seen: list[tuple[EpisodeResult, SarsaThreshold]] = []
    run = synthetic(falling, noise=0.0, n=100)
    result = train_policy(run, 3, SarsaSettings(seen_max=100), seed=0,
                          on_episode=lambda e, learner: seen.append((e, learner)))
    assert isinstance(result, TrainingResult)
    assert [e.index for e in result.episodes] == [0, 1, 2]
    assert [e for e, _ in seen] == list(result.episodes)
    e = result.episodes[0]
    assert len(e.thresholds) == 11          # start() and ten next() calls
    assert e.cost == 100.0
    assert e.reward == pytest.approx(sum(2 * 0.1 * (1 - 4 * abs(t - falling(10 * k)))
                                         for k, t in enumerate(e.thresholds[:10])))
    assert result.rewards[0] == e.reward and result.costs == (100.0,) * 3
    assert result.accuracies[0] == pytest.approx(0.3 + e.reward / 2)
    assert result.q.shape == (3, 11, 3) and seen[-1][1].episode == 3


def test_training_continues_from_an_initial_policy() -> None:
    s = SarsaSettings(seen_max=100, epsilon=0.0, epsilon_min=0.0)
    q = np.zeros(s.shape)
    q[:, :, DOWN] = 100.0
    start = AdaptiveThreshold.from_array(q, s)
    result = train_policy(synthetic(falling, n=100), 1, s, initial=start)
    assert result.episodes[0].thresholds[:4] == (0.85, 0.8, 0.75, 0.7)


def test_bad_training_calls_are_rejected() -> None:
    run = synthetic(falling, n=100)
    with pytest.raises(PolicyError, match="episodes must be a positive integer"):
        train_policy(run, 0)
    with pytest.raises(PolicyError, match="never called start"):
        train_policy(lambda policy, i: Curve((), (), (), ()), 1)
    with pytest.raises(PolicyError, match="empty curve"):
        train_policy(lambda policy, i: (policy.start(), Curve((), (), (), ()))[1], 1)
    other = AdaptiveThreshold.from_array(np.zeros(SarsaSettings(seen_max=100).shape),
                                         SarsaSettings(seen_max=100))
    with pytest.raises(PolicyError, match="initial policy"):
        train_policy(run, 1, SarsaSettings(), initial=other)
