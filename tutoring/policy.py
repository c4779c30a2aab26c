"""The adaptive confidence threshold: SARSA over (instances seen, positive threshold).

Paper section "Learning an Adaptive Policy for a Dynamic Confidence Threshold": an MDP whose
**state** is the number of training instances seen so far and the learner's current
positive threshold, whose **actions** lower the threshold by 0.05, keep it, or raise it by
0.05, whose **local reward** is proportional to the Overall Performance Ratio
``R_perf = dAcc / C_tutor`` of the previous learning step (10 dialogues), learned with
**SARSA** (Sutton & Barto), an **episode** being one run through the 500 training
instances (50 learning steps).

The MDP, precisely (all numbers are fields of :class:`SarsaSettings`):

* State ``(b, k)``: ``b = min(seen // bucket, seen_max // bucket)`` the bucket of
  instances seen (per 50: 0-49 -> 0, ..., 450-499 -> 9, 500 -> 10, the terminal bucket);
  ``k`` the level of the positive threshold ``base + k * step`` on the grid from ``base``
  (0.5) to 1.0 (11 levels at step 0.05). The threshold never leaves the grid, so it always
  lies in ``[base, 1]``.
* Actions ``-step, 0, +step``; an action that would leave the grid (down at ``base``, up at
  1.0) is not available in that state, so no two actions of a state mean the same.
* Timing: at ``start()`` the state is ``(0, initial)`` (0.9, the paper's constant); the
  chosen action gives the threshold of the first step. After each step ``next(obs)``
  receives the reward of that step, observes the new state ``(bucket(obs.seen), level of
  the threshold just used)``, picks the next action (epsilon-greedy) and performs the
  SARSA(0) update ``Q(s, a) += alpha * (r + gamma * Q(s', a') - Q(s, a))``; once
  ``obs.seen >= seen_max`` the episode is over and the target is ``r`` alone.
* Reward ``r = reward_scale * obs.performance``, optionally clipped to
  ``[-reward_clip, reward_clip]``: proportional to the step's performance ratio, as the
  paper's. This is the reward SARSA learns from (the default, plain SARSA) and the reward
  reported per episode.
* Optionally (``center_rewards=True``) SARSA learns from the centred reward
  ``r_c = r - mean_reward``, the running mean of every reward so far, across episodes
  (reward centring, Naik, Wan, Tomar & Sutton 2024). The rewards here are almost all
  positive (accuracy rises), so a zero-initialised table is pessimistic: a well-trodden
  action's value grows towards ``r / (1 - gamma)`` while a new state's untried actions stay
  at 0, and plain SARSA tends to keep the first schedule it follows. After centring an
  untried action (0) is "average". Every episode has the same 50 steps, so the amount
  subtracted at a step depends only on the steps to go, the same for every action, and the
  optimal policy is unchanged (up to the several steps that share a bucket). But the
  centred reward is affine in ``R_perf`` and drifts as the mean moves, where the paper's
  is proportional, so it is an option, not the default; ``bench/policy.py`` measures both
  on a synthetic learner with a known optimal schedule.
* Optionally (``sample_average=True``; off by default) the step size is
  ``max(alpha, 1 / n)``, ``n`` the visits of ``(s, a)``: the first visits average their
  targets.

Reward scaling. ``R_perf`` is accuracy per unit of tutoring cost, about ``1e-3`` for a
step of L+UC+CD. With Q initialised to 0 SARSA (with or without centring) is
scale-invariant: multiplying every reward by ``c > 0`` multiplies every Q value by ``c``
and leaves every greedy and epsilon-greedy choice (and every random draw) unchanged. The
scale is therefore for legibility only; the default 20 normalises by the cost table: 20 is
the cost of a learning step in which the tutor informs both attributes of each of its ten
objects (``10 dialogues * 2 * C_inf``, ``C_inf = 1``), so a step costing that much earns
exactly its accuracy gain. ``reward_clip`` (off by default, the paper's reward is
proportional) bounds the ratio of a nearly free step, ``dAcc / C_tutor`` with a tiny
``C_tutor``, which is noise amplified rather than signal; clipping breaks the scale
invariance, so it is stated in the same units as the scaled reward.

Training cost and budget. One episode is one ``run_fold``: 500 tutoring dialogues and 50
evaluations on the 100 held-out images, i.e. the cost of one fold of the main study; the
SARSA bookkeeping is negligible. The table has 11 buckets x 11 levels x 3 actions (at most
330 live entries) but an episode is only 50 transitions, most near the current schedule,
so the number of episodes is the budget: **100 episodes** with the defaults (epsilon 0.3
decaying by 0.98 per episode, floor 0.02; constant alpha 0.1; gamma 0.95). Gamma 0.95 (a
horizon of ~20 steps, 200 instances) because what the classifiers learn now changes later
gains and costs, and below 1 because the local rewards are noisy ratios. How much of a
known optimum each budget and setting recovers is what ``bench/policy.py`` prints.

Training: :func:`tutoring.policy_training.train_policy` runs SARSA over episodes the
caller supplies (the experiment's ``dsttr train-policy``).

Because the state holds only ``seen`` and the threshold, the greedy policy is an open-loop
schedule: :meth:`AdaptiveThreshold.schedule` lists it.

Laws (each a Hypothesis test of the same name in ``tests/tutoring/test_policy.py``):
**thresholds stay on the grid** (every threshold either policy sets is a grid level in
``[base, 1]``, at most one step from the last); **scale invariance** (rewards times
``c > 0``: the same thresholds, Q times ``c``); **determinism** (the same seed and
episodes: the same thresholds and table); **json round trip**
(``AdaptiveThreshold.from_json(p.to_json()) == p``).

>>> s = SarsaSettings()
>>> s.levels[0], s.levels[-1], len(s.levels), s.n_buckets
(0.5, 1.0, 11, 11)
>>> q = np.zeros(s.shape); q[:, :, KEEP] = 0.001        # keeping is (slightly) best
>>> greedy = SarsaSettings(epsilon=0.0, epsilon_min=0.0, center_rewards=False)
>>> learner = SarsaThreshold(greedy, seed=1, q=q)
>>> learner.start()
0.9
>>> learner.next(StepObservation(10, 0.9, 0.40, 0.1, 20.0))    # r = 20 * 0.1 / 20 = 0.1
0.9
>>> round(float(learner.q[0, 8, KEEP]), 6)    # 0.001 + 0.1 * (0.1 + 0.95 * 0.001 - 0.001)
0.010995
>>> learner.greedy().schedule()[:3]
(0.9, 0.9, 0.9)
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import attrs
import numpy as np

from tutoring.conditions import StepObservation
from tutoring.errors import TutoringError

__all__ = [
    "AdaptiveThreshold",
    "PolicyError",
    "SarsaSettings",
    "SarsaThreshold",
]

DOWN, KEEP, UP = 0, 1, 2
"""Action indices into the last axis of a Q table: threshold ``-step``, ``0``, ``+step``."""

_FORMAT = "dsttr-adaptive-threshold"
_VERSION = 1
_EPS = 1e-6


class PolicyError(TutoringError, ValueError):
    """Bad settings, an observation the policy cannot use, or a bad saved policy file."""


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise PolicyError(message)


@attrs.frozen
class SarsaSettings:
    """Every number of the MDP and of SARSA(0), with the defaults we recommend.

    Grid: ``base`` (the base threshold, the grid's floor), ``step`` (the action size; the
    grid runs from ``base`` to 1.0 in steps of ``step``), ``initial`` (the threshold at
    ``start()``). Time: ``bucket`` (instances per bucket of the ``seen`` variable),
    ``seen_max`` (instances in an episode; ``seen >= seen_max`` ends it). Learning:
    ``alpha`` (learning rate, the floor of ``1 / visits`` if ``sample_average``),
    ``gamma`` (discount), ``epsilon`` (exploration in episode 0), ``epsilon_decay``
    (factor per episode), ``epsilon_min`` (its floor), ``center_rewards`` (learn from
    the reward minus its running mean; off: plain SARSA). Reward:
    ``reward_scale`` (``r = reward_scale * R_perf``) and ``reward_clip`` (``None``: none).

    >>> SarsaSettings(step=0.3)
    Traceback (most recent call last):
    ...
    tutoring.policy.PolicyError: step 0.3 does not divide 1.0 - base 0.5 into whole steps
    """

    base: float = 0.5
    step: float = 0.05
    initial: float = 0.9
    bucket: int = 50
    seen_max: int = 500
    alpha: float = 0.1
    gamma: float = 0.95
    epsilon: float = 0.3
    epsilon_decay: float = 0.98
    epsilon_min: float = 0.02
    sample_average: bool = False
    center_rewards: bool = False
    reward_scale: float = 20.0
    reward_clip: float | None = None

    def __attrs_post_init__(self) -> None:
        for name in ("base", "step", "initial", "alpha", "gamma", "epsilon", "epsilon_decay",
                     "epsilon_min", "reward_scale"):
            value = getattr(self, name)
            _check(isinstance(value, (int, float)) and not isinstance(value, bool)
                   and math.isfinite(value), f"{name} must be a finite number, got {value!r}")
        _check(0.0 <= self.base < 1.0, f"base must be in [0, 1), got {self.base}")
        _check(self.step > 0, f"step must be positive, got {self.step}")
        n = (1.0 - self.base) / self.step
        _check(abs(n - round(n)) < _EPS,
               f"step {self.step} does not divide 1.0 - base {self.base} into whole steps")
        _check(self.base - _EPS <= self.initial <= 1.0 + _EPS,
               f"initial {self.initial} is outside [base {self.base}, 1]")
        k = (self.initial - self.base) / self.step
        _check(abs(k - round(k)) < _EPS,
               f"initial {self.initial} is not on the grid {self.base} + k * {self.step}")
        for name in ("bucket", "seen_max"):
            value = getattr(self, name)
            _check(isinstance(value, int) and not isinstance(value, bool) and value >= 1,
                   f"{name} must be a positive integer, got {value!r}")
        _check(0.0 < self.alpha <= 1.0, f"alpha must be in (0, 1], got {self.alpha}")
        _check(0.0 <= self.gamma <= 1.0, f"gamma must be in [0, 1], got {self.gamma}")
        _check(0.0 <= self.epsilon_min <= self.epsilon <= 1.0,
               f"need 0 <= epsilon_min <= epsilon <= 1, got {self.epsilon_min}, {self.epsilon}")
        _check(0.0 < self.epsilon_decay <= 1.0,
               f"epsilon_decay must be in (0, 1], got {self.epsilon_decay}")
        for name in ("sample_average", "center_rewards"):
            _check(isinstance(getattr(self, name), bool),
                   f"{name} must be a bool, got {getattr(self, name)!r}")
        _check(self.reward_scale > 0, f"reward_scale must be positive, got {self.reward_scale}")
        _check(self.reward_clip is None or (isinstance(self.reward_clip, (int, float))
                                            and math.isfinite(self.reward_clip)
                                            and self.reward_clip > 0),
               f"reward_clip must be None or a positive number, got {self.reward_clip!r}")

    @property
    def levels(self) -> tuple[float, ...]:
        """The thresholds of the grid, from ``base`` to 1.0."""
        n = round((1.0 - self.base) / self.step)
        return tuple(round(self.base + k * self.step, 10) for k in range(n + 1))

    @property
    def n_buckets(self) -> int:
        """Buckets of ``seen``, the last one (``seen >= seen_max``) terminal."""
        return self.seen_max // self.bucket + 1

    @property
    def shape(self) -> tuple[int, int, int]:
        """The shape of a Q table: (buckets, levels, 3 actions)."""
        return (self.n_buckets, len(self.levels), 3)

    def bucket_of(self, seen: int) -> int:
        """The bucket of ``seen`` instances (past ``seen_max``: the terminal bucket)."""
        _check(seen >= 0, f"seen must be >= 0, got {seen}")
        return min(int(seen) // self.bucket, self.n_buckets - 1)

    def level_of(self, threshold: float) -> int:
        """The grid level of ``threshold``, which must lie in ``[base, 1]`` (snapped to the
        nearest level)."""
        _check(math.isfinite(threshold) and self.base - _EPS <= threshold <= 1.0 + _EPS,
               f"threshold {threshold} is outside [base {self.base}, 1]")
        return min(len(self.levels) - 1, max(0, round((threshold - self.base) / self.step)))

    def allowed(self, level: int) -> tuple[int, ...]:
        """The actions available at grid level ``level`` (none leaves the grid)."""
        top = len(self.levels) - 1
        return tuple(a for a in (DOWN, KEEP, UP)
                     if 0 <= level + a - 1 <= top)

    def epsilon_at(self, episode: int) -> float:
        """Exploration in episode ``episode`` (0-based):
        ``max(epsilon_min, epsilon * epsilon_decay ** episode)``."""
        return max(self.epsilon_min, self.epsilon * self.epsilon_decay ** episode)

    def reward(self, obs: StepObservation) -> float:
        """The local reward of a step: ``reward_scale * R_perf``, clipped if asked."""
        perf = obs.performance
        _check(math.isfinite(perf), f"the step's performance is not finite: {obs!r}")
        r = self.reward_scale * perf
        if self.reward_clip is not None:
            r = min(self.reward_clip, max(-self.reward_clip, r))
        return r


def _greedy(q: np.ndarray, allowed: tuple[int, ...]) -> int:
    """The best allowed action; ties go to KEEP, then to the lower threshold."""
    best = max(float(q[a]) for a in allowed)
    if KEEP in allowed and float(q[KEEP]) == best:
        return KEEP
    return next(a for a in allowed if float(q[a]) == best)


class SarsaThreshold:
    """A learning threshold policy: SARSA(0) with epsilon-greedy exploration.

    A mutable agent (like ``Learner``), not a value. ``start()`` begins an episode,
    ``next(obs)`` learns from the step just finished and returns the next threshold.
    ``q`` is the Q table (``settings.shape``), ``visits`` how often each entry was
    updated, ``episode`` the number of episodes begun, ``episode_reward`` the (uncentred)
    reward collected in the current one, ``mean_reward`` the running mean of the ``steps``
    rewards so far, ``threshold`` the current positive threshold. All randomness comes from one ``np.random.Generator`` seeded by
    ``seed``: the same seed and observations give the same thresholds and table.
    """

    def __init__(self, settings: SarsaSettings = SarsaSettings(), *,
                 seed: int | np.random.Generator = 0, q: np.ndarray | None = None,
                 visits: np.ndarray | None = None) -> None:
        self.settings = settings
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self.q = _table(q, settings, "Q table")
        self.visits = _table(visits, settings, "visit table")
        _check(bool((self.visits >= 0).all()), "visit counts must be >= 0")
        self.episode = 0
        self.episode_reward = 0.0
        self.steps = 0
        self.mean_reward = 0.0
        self.threshold = settings.initial
        self._state: tuple[int, int] | None = None
        self._action = KEEP
        self._epsilon = settings.epsilon_at(0)

    def start(self) -> float:
        """Begin an episode: state ``(0, initial)``, the first action, its threshold."""
        s = self.settings
        self._epsilon = s.epsilon_at(self.episode)
        self.episode += 1
        self.episode_reward = 0.0
        self._state = (0, s.level_of(s.initial))
        self._action = self._choose(self._state)
        return self._apply(self._state, self._action)

    def next(self, obs: StepObservation) -> float:
        """Learn from the step ``obs`` reports and give the threshold for the next one."""
        _check(self._state is not None, "next() called before start()")
        assert self._state is not None
        s = self.settings
        _check(abs(obs.threshold - self.threshold) < _EPS,
               f"the step used threshold {obs.threshold}, but this policy set "
               f"{self.threshold}: call next() once after every learning step")
        r = s.reward(obs)
        self.episode_reward += r
        if s.center_rewards:
            self.steps += 1
            self.mean_reward += (r - self.mean_reward) / self.steps
            r -= self.mean_reward
        state = (s.bucket_of(obs.seen), s.level_of(self.threshold))
        action = self._choose(state)
        target = r if obs.seen >= s.seen_max else r + s.gamma * float(self.q[state + (action,)])
        here = self._state + (self._action,)
        self.visits[here] += 1
        alpha = max(s.alpha, 1.0 / self.visits[here]) if s.sample_average else s.alpha
        self.q[here] += alpha * (target - self.q[here])
        self._state, self._action = state, action
        return self._apply(state, action)

    @property
    def epsilon(self) -> float:
        """The exploration rate of the current episode."""
        return self._epsilon

    def greedy(self) -> AdaptiveThreshold:
        """The greedy policy on the current Q table, as a frozen value."""
        return AdaptiveThreshold.from_array(self.q, self.settings, self.visits)

    def _choose(self, state: tuple[int, int]) -> int:
        allowed = self.settings.allowed(state[1])
        if self.rng.random() < self._epsilon:
            return allowed[int(self.rng.integers(len(allowed)))]
        values = self.q[state]
        best = max(float(values[a]) for a in allowed)
        ties = [a for a in allowed if float(values[a]) == best]
        return ties[int(self.rng.integers(len(ties)))] if len(ties) > 1 else ties[0]

    def _apply(self, state: tuple[int, int], action: int) -> float:
        self.threshold = self.settings.levels[state[1] + action - 1]
        return self.threshold


def _table(values: np.ndarray | None, settings: SarsaSettings, what: str) -> np.ndarray:
    if values is None:
        return np.zeros(settings.shape)
    table = np.array(values, dtype=float)
    _check(table.shape == settings.shape,
           f"{what} has shape {table.shape}, the settings need {settings.shape}")
    _check(bool(np.isfinite(table).all()), f"{what} has non-finite values")
    return table


QTable = tuple[tuple[tuple[float, ...], ...], ...]


def _to_table(q: Any) -> QTable:
    return tuple(tuple(tuple(float(v) for v in level) for level in bucket) for bucket in q)


@attrs.frozen
class AdaptiveThreshold:
    """The trained policy: greedy on a Q table. A frozen value (the table is nested tuples).

    ``next(obs)`` reads the state from ``obs.seen`` and ``obs.threshold`` alone; ties (and
    states never visited, whose values are all 0) keep the threshold. ``visits`` (same
    shape) records how often training updated each entry: empty (all 0) if unknown.
    ``save``/``load`` write and read JSON.

    >>> p = AdaptiveThreshold.from_array(np.zeros(SarsaSettings().shape))
    >>> p.start(), p.next(StepObservation(10, 0.9, 0.4, 0.1, 20.0))
    (0.9, 0.9)
    """

    q: QTable = attrs.field(converter=_to_table)
    settings: SarsaSettings = SarsaSettings()
    visits: QTable = attrs.field(default=(), converter=_to_table)

    def __attrs_post_init__(self) -> None:
        for what, table in (("Q table", self.q), ("visit table", self.visits)):
            if what == "visit table" and table == ():
                continue
            shape = np.shape(np.array(table, dtype=float)) if table else (0,)
            _check(shape == self.settings.shape,
                   f"{what} has shape {shape}, the settings need {self.settings.shape}")
            _check(all(math.isfinite(v) for b in table for lv in b for v in lv),
                   f"{what} has non-finite values")
        _check(all(v >= 0 for b in self.visits for lv in b for v in lv),
               "visit counts must be >= 0")

    @classmethod
    def from_array(cls, q: np.ndarray, settings: SarsaSettings = SarsaSettings(),
                   visits: np.ndarray | None = None) -> AdaptiveThreshold:
        """The greedy policy on the array ``q`` (shape ``settings.shape``)."""
        table = _table(q, settings, "Q table")
        counts: QTable = () if visits is None else _to_table(_table(visits, settings,
                                                                     "visit table"))
        return cls(_to_table(table), settings, counts)

    def q_array(self) -> np.ndarray:
        """The Q table as a fresh array (e.g. to continue training from it)."""
        return np.array(self.q, dtype=float)

    def visits_array(self) -> np.ndarray:
        """The visit counts as a fresh array (zeros if unknown)."""
        return (np.array(self.visits, dtype=float) if self.visits
                else np.zeros(self.settings.shape))

    def choose(self, seen: int, threshold: float) -> float:
        """The threshold the policy picks in state ``(seen, threshold)``."""
        s = self.settings
        level = s.level_of(threshold)
        values = np.asarray(self.q[s.bucket_of(seen)][level])
        return s.levels[level + _greedy(values, s.allowed(level)) - 1]

    def start(self) -> float:
        return self.choose(0, self.settings.initial)

    def next(self, obs: StepObservation) -> float:
        return self.choose(obs.seen, obs.threshold)

    def schedule(self, step: int = 10) -> tuple[float, ...]:
        """The threshold of every learning step of an episode of ``step`` instances a step
        (the greedy policy ignores accuracy and cost, so the schedule is fixed)."""
        _check(step >= 1, f"step must be >= 1, got {step}")
        t = self.start()
        out = [t]
        for seen in range(step, self.settings.seen_max, step):
            t = self.choose(seen, t)
            out.append(t)
        return tuple(out)

    def to_json(self) -> str:
        """The policy as JSON text: a format tag, the settings, the Q table."""
        return json.dumps({"format": _FORMAT, "version": _VERSION,
                           "settings": attrs.asdict(self.settings), "q": self.q,
                           "visits": self.visits}, allow_nan=False)

    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> AdaptiveThreshold:
        """Read :meth:`to_json`'s text; errors name ``source`` (a file's path)."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise PolicyError(f"{source}:{exc.lineno}:{exc.colno}: not JSON: {exc.msg}") from exc
        _check(isinstance(data, dict) and data.get("format") == _FORMAT,
               f"{source}: not a saved adaptive threshold policy (no \"format\": \"{_FORMAT}\")")
        _check(data.get("version") == _VERSION,
               f"{source}: unsupported version {data.get('version')!r} (expected {_VERSION})")
        raw = data.get("settings")
        _check(isinstance(raw, dict), f"{source}: \"settings\" must be an object")
        names = {f.name for f in attrs.fields(SarsaSettings)}
        unknown = sorted(set(raw) - names)
        _check(not unknown, f"{source}: unknown settings {', '.join(unknown)}")
        try:
            settings = SarsaSettings(**raw)
            q = data.get("q")
            _check(isinstance(q, list), "\"q\" must be a nested list")
            visits = data.get("visits", [])
            _check(isinstance(visits, list), "\"visits\" must be a nested list")
            counts = np.array(visits, dtype=float) if visits else None
            return cls.from_array(np.array(q, dtype=float), settings, counts)
        except (PolicyError, TypeError, ValueError) as exc:
            raise PolicyError(f"{source}: {exc}") from exc

    def save(self, path: str | Path) -> None:
        """Write the policy to ``path`` as JSON."""
        Path(path).write_text(self.to_json() + "\n", encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path) -> AdaptiveThreshold:
        """Read a policy :meth:`save` wrote; a missing or bad file raises
        :class:`PolicyError` naming ``path``."""
        try:
            text = Path(path).read_text(encoding="utf-8")
        except FileNotFoundError as exc:
            raise PolicyError(f"{path}: no such policy file") from exc
        except (OSError, UnicodeDecodeError) as exc:
            raise PolicyError(f"{path}: cannot read the policy file: {exc}") from exc
        return cls.from_json(text, source=str(path))
