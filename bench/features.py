"""Benchmark of the grounding layer on the built-in image set.

Prints, each measured in this run:

1. feature extraction speed at 128 px: images/s with all cores (target >= 40 on 2 cores)
   against the same extraction on one worker (the peer), as a ratio;
2. visual dictionary build time (target <= 60 s), rendering and k-means separately;
3. classifier update and prediction time (one ``partial_fit`` of one concept on one
   image; one concept's probability for one image; all concepts for 100 images);
4. the normalisation ablation (sqrt-l2 / l2 / none) at 500 training images;
5. the fully supervised accuracy curve (colour and shape, every 10 training images);
6. the calibration report: after 1, 10, 50 and 500 training images, the share of test
   predictions (image x concept) with P > 0.9 and with P > 0.5, and how many of those are
   right (the concept is the image's label), for the chosen settings and for the
   alternatives the choice was made against.

Usage: ``.venv/bin/python bench/features.py [--n 600] [--train 500] [--seed 0]
[--cache DIR]``. Timings use a fresh temporary cache; ``--cache`` (default: a temporary
folder) keeps the rendered images between runs.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from grounding.classifiers import PRESETS, ClassifierSet, ClassifierSettings
from grounding.dataset import builtin_dataset, split
from grounding.evaluate import group_accuracy, learning_curve, supervised_accuracy, train_supervised
from grounding.features import FeatureExtractor, normalise

ALTERNATIVES = {
    **{f"preset {name!r}": settings for name, settings in PRESETS.items()},
    "scikit-learn's defaults ('optimal' schedule, alpha 1e-4)": ClassifierSettings(
        learning_rate="optimal", alpha=1e-4, class_weighting=False
    ),
    "constant eta0=0.01 (WEKA's SGD default), no class weighting": ClassifierSettings(
        eta0=0.01, class_weighting=False
    ),
    "constant eta0=0.5, no class weighting": ClassifierSettings(
        eta0=0.5, class_weighting=False
    ),
    "optimal schedule, alpha 1e-2": ClassifierSettings(
        learning_rate="optimal", alpha=1e-2, class_weighting=False
    ),
}


def _rule(title: str) -> None:
    print(f"\n== {title} " + "=" * max(0, 70 - len(title)))


def calibration(X, labels, groups, train, test, settings, points=(1, 10, 50, 500)):
    """Rows ``(n, share>0.9, right>0.9, share>0.5, right>0.5, acc per group)``."""
    cs = ClassifierSet(settings)
    done, rows = 0, []
    words = sorted({w for row in labels for w in row})
    truth = np.array([[w in labels[j] for w in words] for j in test])
    for n in points:
        if n > len(train):
            break
        train_supervised(cs, X, labels, groups, train[done:n])
        done = n
        known = [w for w in words if w in cs]
        P = cs.degrees(X[test], known)
        Y = truth[:, [words.index(w) for w in known]]
        row = [n]
        for t in (0.9, 0.5):
            m = P > t
            row += [float(m.mean()), float(Y[m].mean()) if m.any() else math.nan]
        rows.append((row, group_accuracy(cs, X, labels, groups, test)))
    return rows


def _extraction(ds, cores: int):
    """Sections 1 and 2; returns the raw vectors."""
    _rule("visual dictionary")
    with tempfile.TemporaryDirectory(prefix="dsttr-bench-") as tmp:
        fx = FeatureExtractor(cache_dir=tmp, n_jobs=-1)
        fx.dictionary()
        s = fx.settings
        print(f"{s.n_words} words from {s.dictionary_images} separate images "
              f"({s.dictionary_image_size} px): {fx.stats.dictionary_seconds:.1f} s "
              f"(target <= 60 s)")

        _rule("feature extraction (128 px)")
        t = time.perf_counter()
        X_raw = fx.raw(ds.paths)
        par = len(ds) / (time.perf_counter() - t)
        sub = ds.paths[: min(100, len(ds))]
        one = FeatureExtractor(cache_dir=Path(tmp) / "serial", n_jobs=1)
        one._dictionary = fx.dictionary()
        t = time.perf_counter()
        one.raw(sub)
        ser = len(sub) / (time.perf_counter() - t)
        print(f"{cores} workers: {par:6.1f} images/s (target >= 40)")
        print(f"1 worker:  {ser:6.1f} images/s  -> ratio {par / ser:.2f}x")
        t = time.perf_counter()
        fx.raw(ds.paths)
        print(f"second run from the cache: {len(ds) / (time.perf_counter() - t):.0f} images/s, "
              f"computed {fx.stats.computed}")
    return X_raw


def _timings(X, ds, train, test) -> None:
    """Section 3."""
    _rule("classifiers")
    cs = ClassifierSet()
    train_supervised(cs, X, ds.labels, ds.groups, train[:20])
    reps = 300
    t = time.perf_counter()
    for i in range(reps):
        cs.learn("red", X[train[i % len(train)]][None], [i % 6 == 0])
    upd = (time.perf_counter() - t) / reps
    t = time.perf_counter()
    for i in range(reps):
        cs.degree("red", X[i % len(X)])
    pred = (time.perf_counter() - t) / reps
    t = time.perf_counter()
    for _ in range(20):
        cs.degrees(X[test], cs.concepts)
    allp = (time.perf_counter() - t) / 20
    t = time.perf_counter()
    train_supervised(ClassifierSet(), X, ds.labels, ds.groups, train)
    full = time.perf_counter() - t
    print(f"update (partial_fit, 1 concept, 1 image): {upd * 1e3:.2f} ms")
    print(f"predict (1 concept, 1 image):            {pred * 1e6:.0f} us "
          f"(update/predict ratio {upd / pred:.0f}x)")
    print(f"predict ({len(cs.concepts)} concepts x {len(test)} images):        {allp * 1e3:.2f} ms")
    print(f"train {len(train)} images x {len(cs.concepts)} concepts (batched per concept): "
          f"{full:.2f} s")


def _accuracy(X_raw, X, ds, train, test) -> None:
    """Sections 4 to 6."""
    _rule(f"normalisation ablation ({len(train)} train, {len(test)} test, one pass)")
    for norm in ("sqrt-l2", "l2", "none"):
        acc = supervised_accuracy(normalise(X_raw, norm), ds.labels, ds.groups, train, test)
        print(f"{norm:8s} " + "  ".join(f"{g} {a:.3f}" for g, a in acc.items()))

    _rule("fully supervised accuracy curve (every 10 training images)")
    curve = learning_curve(X, ds.labels, ds.groups, train, test, every=10)
    print("  n  " + "  ".join(f"{g:>7s}" for g in ds.groups))
    for n, acc in curve:
        print(f"{n:4d} " + "  ".join(f"{acc[g]:7.3f}" for g in ds.groups))

    _rule("calibration (test predictions = test images x known concepts)")
    for name, settings in ALTERNATIVES.items():
        print(name)
        print("      n  P>0.9 share  right   P>0.5 share  right   " + "  ".join(ds.groups))
        for row, acc in calibration(X, ds.labels, ds.groups, train, test, settings):
            n, s9, r9, s5, r5 = row
            print(f"   {n:4d}     {s9:6.3f}   {r9:6.3f}      {s5:6.3f}   {r5:6.3f}   "
                  + "  ".join(f"{acc[g]:.3f}" for g in ds.groups))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=600)
    ap.add_argument("--train", type=int, default=500)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cache", default=None)
    args = ap.parse_args()
    cores = os.cpu_count() or 1
    images_cache = Path(args.cache) if args.cache else Path(tempfile.mkdtemp(prefix="dsttr-bench-"))
    t0 = time.perf_counter()
    ds = builtin_dataset(n=args.n, seed=args.seed, cache_dir=images_cache)
    print(f"built-in set: {len(ds)} images at 128 px ({time.perf_counter() - t0:.1f} s to "
          f"render or load), groups {', '.join(ds.groups)}; {cores} cores; "
          f"load average {os.getloadavg()[0]:.1f}")
    X_raw = _extraction(ds, cores)
    X = normalise(X_raw)
    train, test = split(len(ds), args.train, args.seed)
    _timings(X, ds, train, test)
    _accuracy(X_raw, X, ds, train, test)


if __name__ == "__main__":
    main()
