"""Classifier update and prediction cost, and the criterion that chooses the default setting.

    .venv/bin/python bench/classifiers.py [--dim 1280] [--concepts 9] [--reps 500]
                                          [--criterion-folds 4] [--no-criterion]

1. Speed: the NumPy SGD of ``grounding.classifiers`` against scikit-learn's
   ``SGDClassifier.partial_fit`` / ``predict_proba``, measured in the same run. Both
   learners see the same rows and labels (1280-d non-negative unit rows like the visual
   features, one positive in six); the peer is ``ClassifierSettings(engine="sklearn")``.
   Each figure is the best of ``--repeat`` rounds (rounds alternate ours / theirs, so a busy
   machine slows both). Also prints how far the two models are apart after the run, and
   what the updates cost the tutoring study.
2. The criterion (``grounding/classifiers.py``): for each constant learning rate of plain
   SGD logistic regression (no class weighting, alpha 1e-4) and for the named presets,
   L+UC+CD's total tutoring cost and final accuracy over 500 dialogues on the built-in
   set, mean over ``--criterion-folds`` folds of the study's protocol; the default is the
   rate whose cost is closest to the paper's ~1000. The peer is the paper's figure.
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


def _speed(args: argparse.Namespace) -> None:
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
    pred = _predict(ours, theirs, names, X, n_rows, args)
    _gap(ours, theirs, names, X)
    n_updates = 90_000 * 10
    print(
        f"study (90,000 dialogues x 10 updates, update + predict each):"
        f" ours {n_updates * (upd[0] + pred[0]):.0f} s,"
        f" scikit-learn {n_updates * (upd[1] + pred[1]):.0f} s"
    )


def _predict(ours: ClassifierSet, theirs: ClassifierSet, names: list[str], X: np.ndarray,
             n_rows: int, args: argparse.Namespace) -> tuple[float, float]:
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
    return pred


def _gap(ours: ClassifierSet, theirs: ClassifierSet, names: list[str], X: np.ndarray) -> None:
    models = theirs._models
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


def _criterion(folds: int) -> None:
    from grounding.classifiers import CRITERION_RATES, PAPER_L_UC_CD_COST, PRESETS
    from tutoring.experiment import load_study_data, run_study

    print(f"\n== criterion: L+UC+CD over 500 dialogues, mean of {folds} folds "
          f"(the paper: total cost ~{PAPER_L_UC_CD_COST:.0f})")
    data = load_study_data()
    candidates = {f"constant eta0={e:g}": ClassifierSettings(eta0=e, class_weighting=False)
                  for e in CRITERION_RATES}
    candidates.update({f"preset {k!r}": v for k, v in PRESETS.items()})
    rows = []
    for name, settings in candidates.items():
        t0 = time.perf_counter()
        r = run_study(["L+UC+CD"], data, folds=folds, classifiers=settings)
        (row,) = r.summary()
        rows.append((name, row["cost"], row["accuracy"], row["cost_sd"]))
        print(f"  {name:<28} cost {row['cost']:7.0f} +- {row['cost_sd']:5.0f}   accuracy "
              f"{row['accuracy']:.3f}   ({time.perf_counter() - t0:.0f} s)")
    best = min((r for r in rows if r[0].startswith("constant")),
               key=lambda r: abs(r[1] - PAPER_L_UC_CD_COST))
    print(f"closest to the paper: {best[0]} (cost {best[1]:.0f}, ratio to the paper "
          f"{best[1] / PAPER_L_UC_CD_COST:.2f}); the default is "
          f"eta0={PRESETS['default'].eta0:g}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dim", type=int, default=1280)
    ap.add_argument("--concepts", type=int, default=9)
    ap.add_argument("--reps", type=int, default=500, help="calls per round")
    ap.add_argument("--repeat", type=int, default=5, help="rounds; the best is reported")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--criterion-folds", type=int, default=4)
    ap.add_argument("--no-criterion", action="store_true", help="only the speed section")
    args = ap.parse_args()
    _speed(args)
    if not args.no_criterion:
        _criterion(args.criterion_folds)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
