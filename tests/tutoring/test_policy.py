"""The SARSA-trained adaptive threshold: the update rule, the grid, learning a known
schedule, determinism, saving and loading, and the errors."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import attrs
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tutoring.conditions import ConstantThreshold, StepObservation, ThresholdPolicy
from tutoring.policy import (
    DOWN,
    KEEP,
    UP,
    AdaptiveThreshold,
    PolicyError,
    SarsaSettings,
    SarsaThreshold,
)
from tutoring.policy_training import train_policy

GREEDY = SarsaSettings(epsilon=0.0, epsilon_min=0.0)


@attrs.frozen
class Curve:
    """The fields of ``tutoring.experiment.Curve``."""

    seen: tuple[int, ...]
    accuracy: tuple[float, ...]
    cost: tuple[float, ...]
    threshold: tuple[float, ...]


def synthetic(target: Callable[[int], float], noise: float = 0.02, seed: int = 0,
              n: int = 500, step: int = 10
              ) -> Callable[[ThresholdPolicy, int], Curve]:
    """A simulated learner whose step gains most accuracy when the threshold it used is
    ``target(seen)`` (``seen`` at the step's start): ``dAcc = 0.1 (1 - 4 |t - target|)``
    plus Gaussian noise, each step costing 10, so ``R_perf = dAcc / 10``."""

    def run(policy: ThresholdPolicy, episode: int) -> Curve:
        rng = np.random.default_rng((seed, episode))
        t, acc, cost = policy.start(), 0.3, 0.0
        seen, accs, costs, ts = [], [], [], []
        for k in range(step, n + 1, step):
            gain = 0.1 * (1 - 4 * abs(t - target(k - step))) + float(rng.normal(0, noise))
            acc, cost = acc + gain, cost + 10.0
            seen.append(k), accs.append(acc), costs.append(cost), ts.append(t)
            t = policy.next(StepObservation(k, t, acc, gain, 10.0))
        return Curve(tuple(seen), tuple(accs), tuple(costs), tuple(ts))

    return run


def falling(seen: int) -> float:
    """The optimal threshold falls from 0.9 to 0.6 over the 500 instances."""
    return 0.9 - 0.3 * seen / 500


def value(schedule: tuple[float, ...], target: Callable[[int], float] = falling) -> float:
    """The noise-free return (in R_perf * 20) of a schedule on :func:`synthetic`."""
    return sum(2 * 0.1 * (1 - 4 * abs(t - target(10 * k))) for k, t in enumerate(schedule))


def optimal(target: Callable[[int], float] = falling) -> tuple[float, ...]:
    """The best schedule: track ``target`` in moves of 0.05."""
    t, out = 0.9, []
    for k in range(50):
        t = min((round(t + d, 10) for d in (-0.05, 0.0, 0.05) if 0.5 <= round(t + d, 10) <= 1),
                key=lambda c: abs(c - target(10 * k)))
        out.append(t)
    return tuple(out)


def share(schedule: tuple[float, ...]) -> float:
    """How far ``schedule`` gets from the constant 0.9 (0) to the optimum (1)."""
    peer = value((0.9,) * 50)
    return (value(schedule) - peer) / (value(optimal()) - peer)


def obs(seen: int, threshold: float, delta: float = 0.1, cost: float = 5.0) -> StepObservation:
    return StepObservation(seen, threshold, 0.5, delta, cost)


# The update rule.

def test_sarsa_update_on_a_hand_worked_example() -> None:
    s = attrs.evolve(GREEDY, alpha=0.5, gamma=0.9, sample_average=False, center_rewards=False)
    q = np.zeros(s.shape)
    q[0, 8, DOWN] = 1.0      # at 0.9 (level 8) in bucket 0, lowering looks best
    q[0, 7, UP] = 2.0        # at 0.85, raising looks best
    learner = SarsaThreshold(s, q=q)
    assert learner.start() == 0.85
    # r = 20 * 0.1 / 5 = 0.4; s' = (0, 7), a' = UP; target 0.4 + 0.9 * 2 = 2.2
    assert learner.next(obs(10, 0.85)) == 0.9
    expected = q.copy()
    expected[0, 8, DOWN] = 1.0 + 0.5 * (2.2 - 1.0)
    np.testing.assert_allclose(learner.q, expected)
    assert learner.episode_reward == pytest.approx(0.4)
    # the episode's last step: no bootstrap; Q(0, 7, UP) += 0.5 * (0.1 - 2)
    learner.next(obs(500, 0.9, delta=0.05, cost=10.0))
    expected[0, 7, UP] = 2.0 + 0.5 * (0.1 - 2.0)
    np.testing.assert_allclose(learner.q, expected)
    assert learner.visits.sum() == 2


def test_sample_average_step_size_averages_the_first_targets() -> None:
    s = attrs.evolve(GREEDY, alpha=0.1, gamma=0.0, center_rewards=False, sample_average=True)
    q = np.zeros(s.shape)
    q[:, :, KEEP] = 1e-3
    learner = SarsaThreshold(s, q=q)
    assert learner.start() == 0.9
    learner.next(obs(10, 0.9, delta=0.1))       # r = 0.4, first visit: Q = 0.4
    assert learner.q[0, 8, KEEP] == pytest.approx(0.4)
    learner.next(obs(20, 0.9, delta=0.05))      # r = 0.2, second: the mean 0.3
    assert learner.q[0, 8, KEEP] == pytest.approx(0.3)
    assert learner.visits[0, 8, KEEP] == 2


def test_centred_rewards_subtract_the_running_mean() -> None:
    s = attrs.evolve(GREEDY, alpha=0.5, gamma=0.0, sample_average=False, center_rewards=True)
    q = np.zeros(s.shape)
    q[:, :, KEEP] = 1e-3
    learner = SarsaThreshold(s, q=q)
    learner.start()
    learner.next(obs(10, 0.9, delta=0.1))       # r = 0.4, the mean 0.4: centred 0
    assert learner.q[0, 8, KEEP] == pytest.approx(1e-3 + 0.5 * (0.0 - 1e-3))
    learner.start()                             # the mean runs across episodes
    learner.next(obs(10, 0.9, delta=0.05))      # r = 0.2, the mean 0.3: centred -0.1
    assert learner.q[0, 8, KEEP] == pytest.approx(5e-4 + 0.5 * (-0.1 - 5e-4))
    assert learner.mean_reward == pytest.approx(0.3) and learner.steps == 2
    assert learner.episode_reward == pytest.approx(0.2)   # reported uncentred


def test_a_new_episode_restarts_from_the_initial_threshold() -> None:
    learner = SarsaThreshold(attrs.evolve(GREEDY, epsilon=1.0, epsilon_min=1.0), seed=3)
    t = learner.start()
    for seen in range(10, 200, 10):
        t = learner.next(obs(seen, t))
    assert learner.start() in (0.85, 0.9, 0.95)
    assert learner.episode == 2 and learner.episode_reward == 0.0


def test_epsilon_decays_per_episode_to_its_floor() -> None:
    s = SarsaSettings(epsilon=0.5, epsilon_decay=0.5, epsilon_min=0.1)
    assert [s.epsilon_at(k) for k in range(4)] == [0.5, 0.25, 0.125, 0.1]
    learner = SarsaThreshold(s)
    learner.start()
    learner.start()
    assert learner.epsilon == 0.25


def test_reward_is_proportional_to_the_performance_ratio_and_clipped() -> None:
    assert SarsaSettings().reward(obs(10, 0.9, 0.1, 20.0)) == pytest.approx(0.1)
    assert SarsaSettings(reward_scale=1.0).reward(obs(10, 0.9, 0.1, 20.0)) == \
        pytest.approx(0.005)
    assert SarsaSettings().reward(obs(10, 0.9, 0.1, 0.0)) == 0.0
    assert SarsaSettings(reward_clip=0.5).reward(obs(10, 0.9, 0.1, 0.5)) == 0.5
    assert SarsaSettings(reward_clip=0.5).reward(obs(10, 0.9, -0.1, 0.5)) == -0.5


# Laws.

@given(st.sampled_from([(0.5, 0.05), (0.3, 0.1), (0.0, 0.25), (0.8, 0.2)]),
       st.integers(0, 2**32 - 1),
       st.lists(st.tuples(st.floats(-0.5, 0.5), st.one_of(st.just(0.0), st.floats(0.25, 50))),
                min_size=1, max_size=80))
def test_thresholds_stay_on_the_grid(grid: tuple[float, float], seed: int,
                                     steps: list[tuple[float, float]]) -> None:
    """Every threshold either policy sets is a grid level in [base, 1], one step at most
    from the last."""
    base, step = grid
    s = SarsaSettings(base=base, step=step, initial=base, epsilon=1.0, epsilon_min=1.0)
    learner = SarsaThreshold(s, seed=seed)
    t = learner.start()
    seen = 0
    for delta, cost in steps:
        assert t in s.levels and base <= t <= 1.0
        seen += 10
        new = learner.next(StepObservation(seen, t, 0.5, delta, cost))
        assert abs(new - t) <= step + 1e-9
        t = new
    for t in learner.greedy().schedule():
        assert t in s.levels and base <= t <= 1.0


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1), st.integers(1, 8))
def test_scale_invariance(seed: int, power: int) -> None:
    """Scaling every reward by c > 0 scales Q by c and changes no choice (c a power of 2,
    so the floating-point arithmetic scales exactly)."""
    c = 2.0 ** power
    run = synthetic(falling, noise=0.05, seed=seed, n=200)
    a = train_policy(run, 3, SarsaSettings(seen_max=200), seed=seed)
    b = train_policy(run, 3, SarsaSettings(seen_max=200, reward_scale=20.0 * c), seed=seed)
    assert [e.thresholds for e in a.episodes] == [e.thresholds for e in b.episodes]
    np.testing.assert_array_equal(a.q * c, b.q)


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1))
def test_determinism(seed: int) -> None:
    """The same seed and the same episodes give the same thresholds and Q table."""
    run = synthetic(falling, noise=0.05, seed=1, n=200)
    s = SarsaSettings(seen_max=200, epsilon=0.5)
    a, b = (train_policy(run, 4, s, seed=seed) for _ in range(2))
    assert a == b
    assert np.array_equal(a.q, b.q) and a.episodes == b.episodes


def test_different_seeds_explore_differently() -> None:
    run = synthetic(falling, seed=1, n=200)
    s = SarsaSettings(seen_max=200, epsilon=0.5, epsilon_min=0.5)
    a, b = train_policy(run, 3, s, seed=0), train_policy(run, 3, s, seed=1)
    assert [e.thresholds for e in a.episodes] != [e.thresholds for e in b.episodes]


finite = st.floats(-1e6, 1e6, allow_nan=False)


@given(st.integers(0, 2**32 - 1), finite, st.lists(finite, max_size=10))
def test_json_round_trip(seed: int, scale: float, special: list[float]) -> None:
    """``from_json(to_json(p)) == p``."""
    s = SarsaSettings(alpha=0.2, reward_clip=3.0)
    rng = np.random.default_rng(seed)
    q = rng.normal(size=s.shape) * scale
    q.flat[:len(special)] = special
    p = AdaptiveThreshold.from_array(q, s, rng.integers(0, 10**6, size=s.shape))
    assert AdaptiveThreshold.from_json(p.to_json()) == p


# Learning a known schedule.

@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("centred, first, last, least", [(False, 0.8, 0.72, 0.55),
                                                         (True, 0.85, 0.7, 0.85)])
def test_learns_to_lower_the_threshold_later_in_training(
    seed: int, centred: bool, first: float, last: float, least: float
) -> None:
    result = train_policy(synthetic(falling, noise=0.05, seed=seed), 100,
                          SarsaSettings(center_rewards=centred), seed=seed)
    schedule = result.policy.schedule()
    assert len(schedule) == 50
    assert np.mean(schedule[:10]) >= first
    assert np.mean(schedule[-10:]) <= last
    assert share(schedule) >= least
    assert share((ConstantThreshold(0.9).start(),) * 50) == 0.0
    # the greedy policy, run as a policy, follows its schedule
    assert synthetic(falling, noise=0.0)(result.policy, 0).threshold == schedule


def test_the_default_is_plain_sarsa_and_centring_learns_better_here() -> None:
    def mean_share(settings: SarsaSettings) -> float:
        return float(np.mean([
            share(train_policy(synthetic(falling, noise=0.05, seed=seed), 100, settings,
                               seed=seed).policy.schedule()) for seed in range(3)]))

    assert not SarsaSettings().center_rewards
    assert mean_share(SarsaSettings(center_rewards=True)) > mean_share(SarsaSettings()) + 0.1


def test_keeps_the_threshold_when_that_is_best() -> None:
    """The control: when 0.9 is always best the policy does not drift down."""
    flat: Callable[[int], float] = lambda seen: 0.9
    result = train_policy(synthetic(flat, noise=0.05), 100, SarsaSettings(), seed=0)
    schedule = result.policy.schedule()
    assert np.mean(schedule[-10:]) >= 0.85
    assert value(schedule, flat) >= 0.9 * value((0.9,) * 50, flat)


# The greedy policy.

def test_greedy_keeps_on_ties_and_respects_the_grid() -> None:
    s = SarsaSettings()
    assert AdaptiveThreshold.from_array(np.zeros(s.shape)).schedule() == (0.9,) * 50
    down = np.zeros(s.shape)
    down[:, :, DOWN] = 1.0
    schedule = AdaptiveThreshold.from_array(down).schedule()
    assert schedule[:9] == (0.85, 0.8, 0.75, 0.7, 0.65, 0.6, 0.55, 0.5, 0.5)
    assert min(schedule) == 0.5
    up = np.zeros(s.shape)
    up[:, :, UP] = 1.0
    assert AdaptiveThreshold.from_array(up).schedule()[:3] == (0.95, 1.0, 1.0)


def test_greedy_reads_the_state_from_the_observation() -> None:
    s = SarsaSettings()
    q = np.zeros(s.shape)
    q[6:, :, DOWN] = 1.0                      # lower from seen = 300 on
    p = AdaptiveThreshold.from_array(q, s)
    assert p.next(obs(290, 0.9)) == 0.9
    assert p.next(obs(300, 0.9)) == 0.85
    assert p.choose(10_000, 0.7) == 0.65      # past the end: the terminal bucket
    assert p == AdaptiveThreshold.from_array(q, s)   # a value: equal by content
    assert hash(p) == hash(AdaptiveThreshold.from_array(q, s))


def test_save_and_load(tmp_path: Path) -> None:
    result = train_policy(synthetic(falling, n=200), 5, SarsaSettings(seen_max=200), seed=0)
    path = tmp_path / "adaptive.json"
    result.policy.save(path)
    loaded = AdaptiveThreshold.load(path)
    assert loaded == result.policy
    assert loaded.schedule() == result.policy.schedule()
    assert loaded.visits_array().sum() == 5 * 20


# Errors.

def test_load_a_missing_file_names_it(tmp_path: Path) -> None:
    path = tmp_path / "nope.json"
    with pytest.raises(PolicyError, match=f"{path}: no such policy file"):
        AdaptiveThreshold.load(path)


@pytest.mark.parametrize("text, message", [
    ("{\n  \"format\": oops", r"bad\.json:2:13: not JSON"),
    ("[1, 2]", "not a saved adaptive threshold policy"),
    ('{"format": "dsttr-adaptive-threshold", "version": 9}', "unsupported version 9"),
    ('{"format": "dsttr-adaptive-threshold", "version": 1, "settings": {"alpah": 1}}',
     "unknown settings alpah"),
    ('{"format": "dsttr-adaptive-threshold", "version": 1, "settings": {"step": 0.3}}',
     "does not divide"),
    ('{"format": "dsttr-adaptive-threshold", "version": 1, "settings": {}, "q": [[1, 2]]}',
     r"shape \(1, 2\)"),
    ('{"format": "dsttr-adaptive-threshold", "version": 1, "settings": {}, "q": 3}',
     "nested list"),
])
def test_load_a_bad_file_names_it(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(PolicyError, match=message) as info:
        AdaptiveThreshold.load(path)
    assert str(path) in str(info.value)


def test_saved_file_is_plain_json(tmp_path: Path) -> None:
    path = tmp_path / "p.json"
    AdaptiveThreshold.from_array(np.zeros(SarsaSettings().shape)).save(path)
    data = json.loads(path.read_text())
    assert data["format"] == "dsttr-adaptive-threshold" and data["settings"]["step"] == 0.05
    assert np.shape(data["q"]) == (11, 11, 3)


@pytest.mark.parametrize("kwargs, message", [
    ({"base": 1.0}, "base must be in"),
    ({"step": 0.0}, "step must be positive"),
    ({"step": 0.07}, "does not divide"),
    ({"initial": 0.93}, "not on the grid"),
    ({"initial": 0.4}, "outside"),
    ({"bucket": 0}, "bucket must be a positive integer"),
    ({"seen_max": 2.5}, "seen_max must be a positive integer"),
    ({"alpha": 0.0}, "alpha must be in"),
    ({"gamma": 1.5}, "gamma must be in"),
    ({"epsilon": 0.01, "epsilon_min": 0.1}, "epsilon_min <= epsilon"),
    ({"epsilon_decay": 0.0}, "epsilon_decay"),
    ({"reward_scale": -1.0}, "reward_scale must be positive"),
    ({"reward_clip": 0.0}, "reward_clip"),
    ({"alpha": float("nan")}, "finite"),
    ({"sample_average": "yes"}, "sample_average must be a bool"),
    ({"center_rewards": 1}, "center_rewards must be a bool"),
])
def test_bad_settings_are_rejected(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(PolicyError, match=message):
        SarsaSettings(**kwargs)  # type: ignore[arg-type]


def test_bad_use_of_the_learner_is_rejected() -> None:
    learner = SarsaThreshold()
    with pytest.raises(PolicyError, match="before start"):
        learner.next(obs(10, 0.9))
    t = learner.start()
    with pytest.raises(PolicyError, match="once after every learning step"):
        learner.next(obs(10, round(t + 0.1, 2)))
    with pytest.raises(PolicyError, match="not finite"):
        learner.next(StepObservation(10, t, 0.5, float("nan"), 1.0))
    with pytest.raises(PolicyError, match="shape"):
        SarsaThreshold(q=np.zeros((2, 2, 3)))
    with pytest.raises(PolicyError, match="non-finite"):
        SarsaThreshold(q=np.full(SarsaSettings().shape, np.inf))
    with pytest.raises(PolicyError, match="outside"):
        AdaptiveThreshold.from_array(np.zeros(SarsaSettings().shape)).choose(10, 0.3)
