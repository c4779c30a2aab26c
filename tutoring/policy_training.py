"""Training the adaptive threshold: :func:`train_policy` runs SARSA
(:class:`~tutoring.policy.SarsaThreshold`) over episodes the caller supplies and returns
every episode and the greedy policy.

Wiring (the experiment's ``dsttr train-policy``, ``tutoring/experiment_cli.py``, through
``tutoring.experiment.train_adaptive``): the training loop here does not know dialogues
(this module does not import the experiment); the caller supplies ``run_episode(policy,
episode_index) -> curve``. In outline (not a doctest: it runs the full experiment)::

    data = load_study_data()
    condition = Condition.parse("L+UC+CD")
    def run_episode(policy, i):
        s = episode_seed(seed, i)               # a fresh random 500/100 split per episode,
        train, test = split(len(data), 500, s)  # apart from the study's fold seeds
        return run_fold(condition, data, train, test, policy=policy, seed=s)
    def after(e, learner):                      # progress and checkpoints
        print(e.index, e.reward, e.accuracy, e.cost, e.epsilon)
        learner.greedy().save("adaptive.json")
    result = train_policy(run_episode, 100, SarsaSettings(), seed, after)
    result.policy.save("adaptive.json")         # AdaptiveThreshold.load("adaptive.json")

``run_fold`` calls ``policy.start()`` once and ``policy.next(obs)`` after every learning
step (the threshold the last call returns goes unused). The returned curve only needs
``accuracy`` and ``cost`` (cumulative) sequences, and optionally ``threshold``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol

import attrs
import numpy as np

from tutoring.conditions import StepObservation, ThresholdPolicy
from tutoring.policy import AdaptiveThreshold, PolicyError, SarsaSettings, SarsaThreshold

__all__ = ["CurveLike", "EpisodeResult", "TrainingResult", "train_policy"]

_DEFAULT_SETTINGS = SarsaSettings()


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise PolicyError(message)


class CurveLike(Protocol):
    """What ``run_episode`` returns (``tutoring.experiment.Curve`` fits): per learning
    step, test ``accuracy`` and cumulative tutoring ``cost``."""

    @property
    def accuracy(self) -> Sequence[float]: ...

    @property
    def cost(self) -> Sequence[float]: ...


@attrs.frozen
class EpisodeResult:
    """One training episode: its index, the total (scaled) reward the policy collected,
    the final test accuracy and total tutoring cost of the run, the exploration rate, and
    the thresholds the policy set (in the order it set them)."""

    index: int
    reward: float
    accuracy: float
    cost: float
    epsilon: float
    thresholds: tuple[float, ...]


@attrs.frozen
class TrainingResult:
    """What :func:`train_policy` learned: every episode and the greedy policy."""

    episodes: tuple[EpisodeResult, ...]
    policy: AdaptiveThreshold
    seed: int

    @property
    def rewards(self) -> tuple[float, ...]:
        return tuple(e.reward for e in self.episodes)

    @property
    def accuracies(self) -> tuple[float, ...]:
        return tuple(e.accuracy for e in self.episodes)

    @property
    def costs(self) -> tuple[float, ...]:
        return tuple(e.cost for e in self.episodes)

    @property
    def q(self) -> np.ndarray:
        """The learned Q table."""
        return self.policy.q_array()


class _Recording:
    """Passes calls through to the learner, remembering the thresholds it sets."""

    def __init__(self, learner: SarsaThreshold) -> None:
        self.learner = learner
        self.thresholds: list[float] = []

    def start(self) -> float:
        self.thresholds = [self.learner.start()]
        return self.thresholds[-1]

    def next(self, obs: StepObservation) -> float:
        self.thresholds.append(self.learner.next(obs))
        return self.thresholds[-1]


def train_policy(run_episode: Callable[[ThresholdPolicy, int], CurveLike], episodes: int,
                 settings: SarsaSettings = _DEFAULT_SETTINGS, seed: int = 0,
                 on_episode: Callable[[EpisodeResult, SarsaThreshold], None] | None = None,
                 *, initial: AdaptiveThreshold | None = None) -> TrainingResult:
    """Train a :class:`SarsaThreshold` for ``episodes`` episodes.

    ``run_episode(policy, i)`` runs episode ``i`` (0-based) with ``policy`` as the
    learner's threshold policy and returns its curve; it must call ``policy.start()``
    once and ``policy.next(obs)`` after every learning step. ``on_episode(result,
    learner)``, if given, is called after each episode (progress, checkpoints:
    ``learner.greedy().save(path)``). ``initial`` continues from a saved policy's table.
    Deterministic given ``seed`` and a deterministic ``run_episode``.

    >>> def run(policy, i):            # a toy run: two steps, each gaining 0.1 for cost 5
    ...     t, acc = policy.start(), 0.0
    ...     for seen in (10, 20):
    ...         acc += 0.1
    ...         t = policy.next(StepObservation(seen, t, acc, 0.1, 5.0))
    ...     return attrs.make_class("C", ["accuracy", "cost"])((0.1, acc), (5.0, 10.0))
    >>> result = train_policy(run, 3, SarsaSettings(seen_max=20, bucket=10), seed=0)
    >>> [round(e.reward, 6) for e in result.episodes], result.costs
    ([0.8, 0.8, 0.8], (10.0, 10.0, 10.0))
    """
    _check(isinstance(episodes, int) and episodes >= 1,
           f"episodes must be a positive integer, got {episodes!r}")
    if initial is not None:
        _check(initial.settings.shape == settings.shape,
               f"the initial policy's table has shape {initial.settings.shape}, "
               f"the settings need {settings.shape}")
    learner = SarsaThreshold(
        settings, seed=seed, q=None if initial is None else initial.q_array(),
        visits=None if initial is None else initial.visits_array())
    done: list[EpisodeResult] = []
    for i in range(episodes):
        recording = _Recording(learner)
        curve = run_episode(recording, i)
        _check(len(recording.thresholds) > 0, f"episode {i}: run_episode never called start()")
        _check(len(curve.accuracy) > 0 and len(curve.cost) > 0,
               f"episode {i}: run_episode returned an empty curve")
        result = EpisodeResult(i, learner.episode_reward, float(curve.accuracy[-1]),
                               float(curve.cost[-1]), learner.epsilon,
                               tuple(recording.thresholds))
        done.append(result)
        if on_episode is not None:
            on_episode(result, learner)
    return TrainingResult(tuple(done), learner.greedy(), seed)
