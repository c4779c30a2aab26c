"""How long the tutoring study takes, and where the time goes.

For each condition, one fold (``--train`` dialogues, a test on the held-out images every
``--step``) is timed, split into the dialogues' language side (generation, parsing, the
dialogue context, the tutor), the learner's decisions and its learning (its ``initiate``/
``respond`` and ``learn``, timed by wrapping them) and the tests (``group_accuracy`` on the
held-out images). Run it twice: the first run of a fresh checkout also fills the language
cache (each new dialogue history is generated once, then memoised on disk). The peer,
measured in the same run, is fully supervised training on the same images with the same
steps and tests (:func:`grounding.evaluate.learning_curve`): the ratio says how much dearer
learning through dialogue is than learning from labels. From the fold times it projects the
full study: 8 conditions x ``--folds`` folds over ``--jobs`` workers, plus ``--episodes``
sequential policy-training episodes (each one L+UC+CD fold), plus the adaptive arm's folds.
``--parallel`` also runs a small study with 1 and with ``--jobs`` workers to measure the
real speed-up (process start-up included).

    .venv/bin/python bench/experiment.py [--train 500] [--conditions all] [--parallel]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from typing import Any

import numpy as np


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--train", type=int, default=500)
    ap.add_argument("--step", type=int, default=10)
    ap.add_argument("--conditions", default="all")
    ap.add_argument("--folds", type=int, default=20, help="folds of the projected study")
    ap.add_argument("--episodes", type=int, default=100, help="policy episodes of the projection")
    ap.add_argument("--jobs", type=int, default=2, help="workers of the projection")
    ap.add_argument("--parallel", action="store_true", help="measure the parallel speed-up")
    args = ap.parse_args(argv)

    from threadpoolctl import threadpool_limits

    from grounding.dataset import split
    from grounding.evaluate import learning_curve
    from tutoring.conditions import CONDITIONS, Condition, ConstantThreshold
    from tutoring.costs import DEFAULT_COSTS
    from tutoring.experiment import _run_fold, load_study_data, real_agents, run_study
    from tutoring.learner import Learner

    t0 = time.perf_counter()
    data = load_study_data()
    print(
        f"data: {len(data)} images, {data.X.shape[1]}-d features, loaded in "
        f"{time.perf_counter() - t0:.2f} s (cached)"
    )
    conditions = (
        CONDITIONS
        if args.conditions == "all"
        else [Condition.parse(c) for c in args.conditions.split(",")]
    )
    train, test = split(len(data), args.train, 0)

    # The peer: fully supervised, same images, same steps and tests.
    with threadpool_limits(1):
        t0 = time.perf_counter()
        learning_curve(data.X, data.labels, data.groups, train, test, every=args.step)
        supervised = time.perf_counter() - t0
    print(f"peer: fully supervised learning curve over {args.train} images: {supervised:.2f} s\n")

    # Time the learner's side of the dialogues by wrapping its methods: its decisions
    # (initiate/respond: classifier judgements against the thresholds) and its learning
    # (learn: lessons to classifier updates). The rest of a dialogue is the language side
    # (generation, parsing, the dialogue context) and the tutor.
    spent: dict[tuple[str, str], float] = defaultdict(float)
    current = [""]
    wrapped = {"initiate": "decide", "respond": "decide", "learn": "learn"}
    originals = {m: getattr(Learner, m) for m in wrapped}

    def timer(method: str) -> Any:
        inner = originals[method]

        def timed(self: Any, *a: Any, **kw: Any) -> Any:
            s = time.perf_counter()
            try:
                return inner(self, *a, **kw)
            finally:
                spent[(current[0], wrapped[method])] += time.perf_counter() - s

        return timed

    print(
        f"{'condition':<10} {'fold s':>7} {'dlg/s':>7} {'language s':>10} {'decide s':>8} "
        f"{'learn s':>8} {'test s':>7} {'vs peer':>8} {'accuracy':>8} {'cost':>8} {'updates':>7}"
    )
    fold_seconds: dict[str, float] = {}
    for m in wrapped:
        setattr(Learner, m, timer(m))
    try:
        for c in conditions:
            current[0] = c.name
            t0 = time.perf_counter()
            curve, t = _run_fold(
                c,
                data,
                train,
                test,
                ConstantThreshold(),
                args.step,
                0,
                DEFAULT_COSTS,
                real_agents(),
            )
            total = time.perf_counter() - t0
            fold_seconds[c.name] = total
            decide, learn = spent[(c.name, "decide")], spent[(c.name, "learn")]
            lang = t.dialogue - decide - learn
            print(
                f"{c.name:<10} {total:7.2f} {t.dialogues / t.dialogue:7.1f} {lang:10.2f} "
                f"{decide:8.2f} {learn:8.2f} {t.test:7.2f} {total / supervised:7.1f}x "
                f"{curve.final_accuracy:8.3f} {curve.total_cost:8.1f} {curve.updates[-1]:7d}",
                flush=True,
            )
    finally:
        for m, f in originals.items():
            setattr(Learner, m, f)

    per_fold = list(fold_seconds.values())
    study = sum(per_fold) * args.folds * (8 / len(per_fold)) / args.jobs
    l_fold = fold_seconds.get("L+UC+CD", float(np.mean(per_fold)))
    policy = args.episodes * l_fold
    adaptive = args.folds * l_fold / args.jobs
    print(
        f"\nprojected full study ({args.train} training images, {args.jobs} workers, ideal "
        f"speed-up):\n  8 conditions x {args.folds} folds: {study / 60:6.1f} min\n"
        f"  policy training, {args.episodes} sequential episodes: {policy / 60:6.1f} min\n"
        f"  adaptive arm, {args.folds} folds: {adaptive / 60:6.1f} min\n"
        f"  total: {(study + policy + adaptive) / 60:6.1f} min"
    )

    if args.parallel:
        # A small study of the first two conditions over 4 folds, run once untimed to fill
        # the language cache (so neither timed run profits from the other's work), then with
        # 1 worker and with --jobs workers (process start-up included).
        small = list(conditions)[:2]
        n = min(100, args.train)
        kw = {"folds": 4, "n_train": n, "step": args.step, "seed": 1}
        run_study(small, data, n_jobs=1, **kw)
        timings = {}
        for jobs in (1, args.jobs):
            t0 = time.perf_counter()
            run_study(small, data, n_jobs=jobs, **kw)
            timings[jobs] = time.perf_counter() - t0
        print(
            f"\nparallel: {len(small)} conditions x 4 folds x {n} images (warm cache): "
            f"1 worker {timings[1]:.2f} s, {args.jobs} workers {timings[args.jobs]:.2f} s, "
            f"speed-up {timings[1] / timings[args.jobs]:.2f}x"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
