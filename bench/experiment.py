"""How long the tutoring study takes, where the time goes, and whether the full protocol
(``make study``) fits in 10 minutes on this machine.

For each condition, one fold (``--train`` dialogues, a test on the held-out images every
``--step``) is timed, split into the dialogues' language side (generation, parsing, the
dialogue context, the tutor), the learner's decisions and its learning (its ``initiate``/
``respond`` and ``learn``, timed by wrapping them) and the tests. Run it twice: the first
run of a fresh checkout also fills the language memo. The peer, measured in the same run,
is fully supervised training on the same images with the same steps and tests
(:func:`grounding.evaluate.learning_curve`): the ratio says how much dearer learning
through dialogue is than learning from labels. From the fold times it projects the full
protocol: 8 conditions x ``--folds`` folds over ``--jobs`` workers, ``--episodes``
sequential policy-training episodes (each one L+UC+CD fold) and the adaptive arm's folds.

``--parallel`` runs a small study on 1 and on ``--jobs`` local processes and, with the
``cluster`` extra, on a local Dask cluster of ``--jobs`` workers, and checks that all
three give the same numbers. ``--study`` runs the full protocol itself, as ``make study``
does (policy training, then the study with the adaptive arm), into a temporary folder,
and prints its wall time against the 10-minute budget.

    .venv/bin/python bench/experiment.py [--train 500] [--conditions all] [--parallel] [--study]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

BUDGET = 600.0  # seconds: the full protocol's target on 2 cores


def _timed_folds(args: argparse.Namespace, data: Any, conditions: Any
                 ) -> dict[str, tuple[float, float]]:
    """Per condition: the first fold's time (this process realises or loads, and checks,
    every dialogue history it meets for the first time) and a second fold's on another
    split (the steady state of a worker that has run folds before)."""
    from grounding.dataset import split
    from tutoring.conditions import ConstantThreshold
    from tutoring.costs import DEFAULT_COSTS
    from tutoring.fold import fold_outcome, real_agents
    from tutoring.learner import Learner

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

    print(f"{'condition':<10} {'fold s':>7} {'dlg/s':>7} {'language s':>10} {'decide s':>8} "
          f"{'learn s':>8} {'test s':>7} {'accuracy':>8} {'cost':>8} {'updates':>7} "
          f"{'2nd fold s':>10}")
    fold_seconds: dict[str, tuple[float, float]] = {}
    for m in wrapped:
        setattr(Learner, m, timer(m))
    try:
        for c in conditions:
            current[0] = c.name
            times = []
            for k in (0, 1):
                train, test = split(len(data), args.train, k)
                spent.clear()
                t0 = time.perf_counter()
                out = fold_outcome(c, data, train, test, ConstantThreshold(), args.step, k,
                                   DEFAULT_COSTS, real_agents())
                times.append(time.perf_counter() - t0)
                if k == 0:
                    first = out
                    decide, learn = spent[(c.name, "decide")], spent[(c.name, "learn")]
            fold_seconds[c.name] = (times[0], times[1])
            lang = first.dialogue_seconds - decide - learn
            curve = first.curve
            print(f"{c.name:<10} {times[0]:7.2f} {args.train / first.dialogue_seconds:7.1f} "
                  f"{lang:10.2f} {decide:8.2f} {learn:8.2f} {first.test_seconds:7.2f} "
                  f"{curve.final_accuracy:8.3f} {curve.total_cost:8.1f} {curve.updates[-1]:7d} "
                  f"{times[1]:10.2f}", flush=True)
    finally:
        for m, f in originals.items():
            setattr(Learner, m, f)
    return fold_seconds


def _parallel(args: argparse.Namespace, data: Any, conditions: Any) -> None:
    from tutoring.experiment import run_study
    from tutoring.parallel import DaskExecutor, JoblibExecutor, SerialExecutor

    small = list(conditions)[:2]
    n = min(100, args.train)
    kw: dict[str, Any] = {"folds": 4, "n_train": n, "step": args.step, "seed": 1}
    base = run_study(small, data, runner=SerialExecutor(), **kw)  # also warms the memo
    runners: list[tuple[str, Any]] = [("1 process", SerialExecutor()),
                                      (f"{args.jobs} processes", JoblibExecutor(args.jobs))]
    try:
        import distributed  # noqa: F401  (the optional cluster extra)

        runners.append((f"Dask, {args.jobs} workers", DaskExecutor(local=args.jobs)))
    except ImportError:
        print("(no Dask: install the 'cluster' extra to compare it)")
    print(f"\nparallel: {len(small)} conditions x 4 folds x {n} images, each executor's "
          "second run (its workers started and warm)")
    first = None
    for name, runner in runners:
        run_study(small, data, runner=runner, **kw)  # start and warm its workers
        t0 = time.perf_counter()
        r = run_study(small, data, runner=runner, **kw)
        dt = time.perf_counter() - t0
        first = first or dt
        print(f"  {name:<18} {dt:7.2f} s  speed-up {first / dt:4.2f}x  "
              f"same numbers as 1 process: {r == base}")
        close = getattr(runner, "close", None)
        if close is not None:
            close()


def _full_study(args: argparse.Namespace) -> None:
    """The full protocol, as ``make study`` runs it, timed."""
    from tutoring.cli import main as dsttr

    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(io.StringIO()):
        out = Path(tmp)
        t0 = time.perf_counter()
        code = dsttr(["train-policy", "--episodes", str(args.episodes),
                      "--out", str(out / "policy.json"), "--json"])
        t1 = time.perf_counter()
        code = code or dsttr(["experiment", "--folds", str(args.folds), "--jobs", str(args.jobs),
                              "--policy", str(out / "policy.json"), "--out", str(out), "--json"])
        t2 = time.perf_counter()
    print(f"\nfull protocol ({'ok' if code == 0 else f'exit {code}'}): policy training "
          f"{(t1 - t0) / 60:.1f} min, study {(t2 - t1) / 60:.1f} min, total "
          f"{(t2 - t0) / 60:.1f} min = {(t2 - t0) / BUDGET:.2f} of the 10-minute budget")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--train", type=int, default=500)
    ap.add_argument("--step", type=int, default=10)
    ap.add_argument("--conditions", default="all")
    ap.add_argument("--folds", type=int, default=20, help="folds of the projected study")
    ap.add_argument("--episodes", type=int, default=100, help="policy episodes of the projection")
    ap.add_argument("--jobs", type=int, default=2, help="workers of the projection")
    ap.add_argument("--parallel", action="store_true", help="compare executors")
    ap.add_argument("--study", action="store_true", help="run the full protocol, timed")
    args = ap.parse_args(argv)

    from threadpoolctl import threadpool_limits

    from grounding.dataset import split
    from grounding.evaluate import learning_curve
    from tutoring.conditions import CONDITIONS, Condition
    from tutoring.studydata import load_study_data

    t0 = time.perf_counter()
    data = load_study_data()
    print(f"data: {len(data)} images, {data.X.shape[1]}-d features, loaded in "
          f"{time.perf_counter() - t0:.2f} s (cached)")
    conditions = (CONDITIONS if args.conditions == "all"
                  else [Condition.parse(c) for c in args.conditions.split(",")])
    train, test = split(len(data), args.train, 0)
    with threadpool_limits(1):
        t0 = time.perf_counter()
        learning_curve(data.X, data.labels, data.groups, train, test, every=args.step)
        supervised = time.perf_counter() - t0
    print(f"peer: fully supervised learning curve over {args.train} images: {supervised:.2f} s\n")

    fold_seconds = _timed_folds(args, data, conditions)
    first = [a for a, _ in fold_seconds.values()]
    steady = [b for _, b in fold_seconds.values()]
    print(f"mean fold {np.mean(first):.2f} s first, {np.mean(steady):.2f} s later = "
          f"{np.mean(steady) / supervised:.1f}x the supervised peer")
    scale = 8 / len(first)
    study = (sum(first) + (args.folds - 1) * sum(steady)) * scale / args.jobs
    l_first, l_steady = fold_seconds.get("L+UC+CD", (np.mean(first), np.mean(steady)))
    policy = l_first + (args.episodes - 1) * l_steady
    adaptive = args.folds * l_steady / args.jobs
    # make study trains the policy first, then runs the study on every core.
    total = policy + study + adaptive
    print(f"\nprojected full protocol ({args.train} training images, {args.jobs} workers, "
          f"ideal speed-up, warm memo):\n  policy training, {args.episodes} sequential "
          f"episodes: {policy / 60:6.1f} min\n  8 conditions x {args.folds} folds: "
          f"{study / 60:6.1f} min\n  adaptive arm, {args.folds} folds: {adaptive / 60:6.1f} min\n"
          f"  total: {total / 60:6.1f} min = {total / BUDGET:.2f} of the 10-minute budget")
    if args.parallel:
        _parallel(args, data, conditions)
    if args.study:
        _full_study(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
