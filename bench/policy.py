"""Benchmark of the SARSA adaptive threshold (tutoring/policy.py) on a synthetic learner.

The real training episode is a whole fold of L+UC+CD (500 dialogues), far too slow to tune
on; this bench uses a simulated learner with a known optimal schedule instead, so it can
say how much of the optimum SARSA recovers for a given budget of episodes. Prints, each
measured in this run:

1. quality against budget: for 25/50/100/200 episodes, the greedy schedule's noise-free
   return as the share of the way from the constant 0.9 (the peer, 0%) to the optimal
   schedule (100%), mean and worst over seeds, at two noise levels, for the recommended
   settings and the alternatives they were chosen against;
2. the cost of the policy itself: microseconds per ``SarsaThreshold.next`` against
   ``ConstantThreshold.next`` (the peer) in the same loop, as a ratio.

The synthetic learner: a step (10 dialogues, cost 10) gains ``0.1 * (1 - 4 |t - t*(seen)|)``
accuracy plus Gaussian noise, ``t*`` falling linearly from 0.9 (seen = 0) to 0.6
(seen = 500): lower thresholds pay later in training, the paper's hypothesis. The optimal
schedule tracks ``t*`` in moves of 0.05.

Usage: ``.venv/bin/python bench/policy.py [--seeds 5]`` (about two minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import attrs
import numpy as np

from tutoring.conditions import ConstantThreshold, StepObservation, ThresholdPolicy
from tutoring.policy import SarsaSettings, SarsaThreshold
from tutoring.policy_training import train_policy

BUDGETS = (25, 50, 100, 200)
VARIANTS = {
    "default: plain SARSA (alpha 0.1, gamma 0.95, eps 0.3 * 0.98^k)": SarsaSettings(),
    "rewards centred (the option)": SarsaSettings(center_rewards=True),
    "plain, sample-average step size": SarsaSettings(sample_average=True),
    "centred and sample-average step size": SarsaSettings(center_rewards=True,
                                                          sample_average=True),
    "plain, gamma 0.9": SarsaSettings(gamma=0.9),
    "plain, gamma 0.99": SarsaSettings(gamma=0.99),
    "plain, alpha 0.2": SarsaSettings(alpha=0.2),
    "plain, epsilon decay 0.96": SarsaSettings(epsilon_decay=0.96),
}


def target(seen: int) -> float:
    return 0.9 - 0.3 * seen / 500


def gain(t: float, seen: int) -> float:
    return 0.1 * (1 - 4 * abs(t - target(seen)))


@attrs.frozen
class Curve:
    accuracy: tuple[float, ...]
    cost: tuple[float, ...]


def environment(noise: float, seed: int) -> Callable[[ThresholdPolicy, int], Curve]:
    def run(policy: ThresholdPolicy, episode: int) -> Curve:
        rng = np.random.default_rng((seed, episode))
        t, acc, accs, costs = policy.start(), 0.3, [], []
        for k in range(10, 501, 10):
            g = gain(t, k - 10) + float(rng.normal(0, noise))
            acc += g
            accs.append(acc)
            costs.append(10.0 * len(costs) + 10.0)
            t = policy.next(StepObservation(k, t, acc, g, 10.0))
        return Curve(tuple(accs), tuple(costs))

    return run


def value(schedule: tuple[float, ...]) -> float:
    return sum(gain(t, 10 * k) for k, t in enumerate(schedule))


def optimal() -> tuple[float, ...]:
    t, out = 0.9, []
    for k in range(50):
        options = [round(t + d, 10) for d in (-0.05, 0.0, 0.05) if 0.5 - 1e-9 <= t + d <= 1.0]
        t = min(options, key=lambda c: abs(c - target(10 * k)))
        out.append(t)
    return tuple(out)


def quality(settings: SarsaSettings, noise: float, seeds: int) -> dict[int, list[float]]:
    peer, best = value((ConstantThreshold(0.9).start(),) * 50), value(optimal())
    out: dict[int, list[float]] = {e: [] for e in BUDGETS}
    for seed in range(seeds):
        for e in BUDGETS:
            result = train_policy(environment(noise, seed), e, settings, seed=seed)
            out[e].append((value(result.policy.schedule()) - peer) / (best - peer))
    return out


def overhead(steps: int = 20_000) -> tuple[float, float]:
    rng = np.random.default_rng(0)
    deltas = rng.normal(0.01, 0.02, steps)

    def loop(policy: ThresholdPolicy) -> float:
        t = policy.start()
        t0 = time.perf_counter()
        for i in range(steps):
            seen = 10 * (i % 50) + 10
            if seen == 10 and i:
                t = policy.start()
            t = policy.next(StepObservation(seen, t, 0.5, float(deltas[i]), 10.0))
        return (time.perf_counter() - t0) / steps * 1e6

    return loop(SarsaThreshold(seed=0)), loop(ConstantThreshold(0.9))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    args = parser.parse_args()
    print(f"optimal schedule (every 5th step): {optimal()[::5]}")
    print(f"noise-free return: optimal {value(optimal()):.3f}, "
          f"constant 0.9 (peer) {value((0.9,) * 50):.3f}")
    print("\n== 1. share of the way from constant 0.9 (0%) to the optimum (100%), "
          f"mean / worst over {args.seeds} seeds")
    for noise in (0.02, 0.05):
        print(f"\nper-step accuracy noise sd {noise}")
        print(f"{'settings':<72}" + "".join(f"{e:>6} ep     " for e in BUDGETS))
        for name, settings in VARIANTS.items():
            t0 = time.perf_counter()
            q = quality(settings, noise, args.seeds)
            cells = "".join(f"{100 * np.mean(q[e]):5.0f}% /{100 * min(q[e]):4.0f}% "
                            for e in BUDGETS)
            print(f"{name:<72}{cells} ({time.perf_counter() - t0:.0f}s)")
    sarsa, constant = overhead()
    print("\n== 2. cost of one next() call")
    print(f"SarsaThreshold {sarsa:.1f} us, ConstantThreshold (peer) {constant:.2f} us, "
          f"ratio {sarsa / constant:.0f}x; an episode's 50 calls: {50 * sarsa / 1000:.2f} ms")


if __name__ == "__main__":
    main()
