"""Classifier update and prediction cost: the NumPy SGD of ``grounding.classifiers`` against
scikit-learn's ``SGDClassifier.partial_fit`` / ``predict_proba``, measured in the same run.

    .venv/bin/python bench/classifiers.py [--dim 1280] [--concepts 9] [--reps 2000]

Both learners see the same rows and labels (1280-d non-negative unit rows like the visual
features, one positive in six); the peer is ``ClassifierSettings(engine="sklearn")``, i.e.
``partial_fit`` with the same class weighting (what ``ClassifierSet.learn`` did before).
Each figure is the best of ``--repeat`` rounds (rounds alternate ours / theirs, so a busy
machine slows both). Also prints how far the two models are apart after the run, and what
the updates cost the tutoring study (90,000 dialogues x 10 updates).
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

import numpy as np

from grounding.classifiers import ClassifierSet, ClassifierSettings


def _best(fns: dict[str, Callable[[int], None]], reps: int, repeat: int) -> dict[str, float]:
    """Seconds per call of each ``fn(i)``, best of ``repeat`` rounds of ``reps`` calls."""
    best = dict.fromkeys(fns, float("inf"))
    for _ in range(repeat):
        for name, fn in fns.items():
            t = time.perf_counter()
            for i in range(reps):
                fn(i)
            best[name] = min(best[name], (time.perf_counter() - t) / reps)
    return best


def _line(what: str, ours: float, theirs: float, unit: float = 1e-6) -> None:
    u = "us" if unit == 1e-6 else "ms"
    print(
        f"{what:44s} ours {ours / unit:9.1f} {u}   scikit-learn {theirs / unit:9.1f} {u}"
        f"   ratio {theirs / ours:7.1f}x"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dim", type=int, default=1280)
    ap.add_argument("--concepts", type=int, default=9)
    ap.add_argument("--reps", type=int, default=500, help="calls per round")
    ap.add_argument("--repeat", type=int, default=5, help="rounds; the best is reported")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()

    rng = np.random.default_rng(args.seed)
    n_rows = 400
    X = np.abs(rng.normal(size=(n_rows, args.dim)))
    X /= np.linalg.norm(X, axis=1, keepdims=True)
    names = [f"c{j}" for j in range(args.concepts)]
    ours = ClassifierSet()
    theirs = ClassifierSet(ClassifierSettings(engine="sklearn"))
    for cs in (ours, theirs):  # warm: every concept has seen 20 rows
        for j, c in enumerate(names):
            cs.learn(c, X[:20], [(i + j) % 6 == 0 for i in range(20)])

    print(
        f"{args.dim}-d rows, {args.concepts} concepts, best of {args.repeat} x {args.reps} calls;"
        f" load average {os.getloadavg()[0]:.1f},"
        f" OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )

    def learn(cs: ClassifierSet) -> Callable[[int], None]:
        return lambda i: cs.learn("c1", X[i % n_rows][None], [i % 6 == 0])

    t = _best({"ours": learn(ours), "theirs": learn(theirs)}, args.reps, args.repeat)
    _line("update (learn: 1 concept, 1 row)", t["ours"], t["theirs"])
    upd = t["ours"], t["theirs"]

    def many(cs: ClassifierSet) -> Callable[[int], None]:
        return lambda i: cs.learn_many(
            X[i % n_rows], {c: (i + j) % 6 == 0 for j, c in enumerate(names)}
        )

    def one_by_one(cs: ClassifierSet) -> Callable[[int], None]:
        def fn(i: int) -> None:
            for j, c in enumerate(names):
                cs.learn(c, X[i % n_rows][None], [(i + j) % 6 == 0])

        return fn

    reps = max(1, args.reps // 5)
    t = _best({"ours": many(ours), "theirs": one_by_one(theirs)}, reps, args.repeat)
    _line(f"update all {args.concepts} concepts, 1 row (learn_many)", t["ours"], t["theirs"])
    t2 = _best({"ours": one_by_one(ours.copy())}, reps, args.repeat)  # a fork: same history
    print(f"{'':44s} ours with one learn per concept: {t2['ours'] * 1e6:.1f} us")

    models = theirs._models
    t = _best(
        {
            "ours": lambda i: ours.degree("c1", X[i % n_rows]),
            "theirs": lambda i: models["c1"].predict_proba(X[i % n_rows][None]),
        },
        args.reps,
        args.repeat,
    )
    _line("predict (degree: 1 concept, 1 row)", t["ours"], t["theirs"])
    pred = t["ours"], t["theirs"]

    test = X[200:300]
    t = _best(
        {
            "ours": lambda i: ours.degrees(test),
            "theirs": lambda i: np.stack(
                [models[c].predict_proba(test)[:, 1] for c in names], axis=1
            ),
        },
        max(1, args.reps // 10),
        args.repeat,
    )
    _line(f"predict (degrees: {args.concepts} concepts x {len(test)} rows)", t["ours"], t["theirs"])

    gap_w = max(
        float(np.abs(ours.weights(c)[0] - models[c].coef_[0]).max())  # type: ignore[index]
        for c in names
    )
    gap_p = float(
        np.abs(
            ours.degrees(X) - np.stack([models[c].predict_proba(X)[:, 1] for c in names], axis=1)
        ).max()
    )
    seen = sum(sum(ours.counts(c)) for c in names)
    assert seen == sum(sum(theirs.counts(c)) for c in names)  # the same updates
    print(
        f"after the same {seen} updates: max |coef ours - coef sklearn| = {gap_w:.1e},"
        f" max |P ours - P sklearn| = {gap_p:.1e}"
    )
    n_updates = 90_000 * 10
    print(
        f"study (90,000 dialogues x 10 updates, update + predict each):"
        f" ours {n_updates * (upd[0] + pred[0]):.0f} s,"
        f" scikit-learn {n_updates * (upd[1] + pred[1]):.0f} s"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
