"""The fully supervised upper bound: train the attribute classifiers on a split, test the rest.

Every training image is one instance seen once, in a seeded random order, by the same
incremental learner the dialogue uses (:mod:`grounding.learning`): positive for its label
in each attribute group (a column of ``labels.csv``), negative for the other words of that
group (the group is the concept's category). A test image's prediction for a group is the
group's concept with the highest degree; accuracy is the share predicted right.

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> X = np.vstack([rng.normal(m, 0.3, (40, 2)) for m in ((0, 3), (3, 0))])
>>> labels = [("a",)] * 40 + [("b",)] * 40
>>> order = rng.permutation(80)
>>> tr, te = [int(i) for i in order[:60]], [int(i) for i in order[60:]]
>>> supervised_accuracy(X, labels, ("g",), tr, te)
{'g': 1.0}
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import attrs
import numpy as np

from grounding.classifiers import ClassifierSet, ClassifierSettings
from grounding.dataset import Dataset, builtin_dataset, load_dataset, split

__all__ = [
    "EvalResult",
    "evaluate",
    "group_accuracy",
    "learning_curve",
    "supervised_accuracy",
    "train_supervised",
]


@attrs.frozen
class EvalResult:
    """What ``dsttr grounding eval`` reports; :meth:`to_json` is the ``--json`` contract."""

    images: int
    n_train: int
    n_test: int
    accuracy: Mapping[str, float]
    feature_seconds: float

    def to_json(self) -> dict[str, Any]:
        return {
            "images": self.images,
            "n_train": self.n_train,
            "n_test": self.n_test,
            "accuracy": {g: round(float(a), 4) for g, a in self.accuracy.items()},
            "feature_seconds": round(self.feature_seconds, 3),
        }


def _words(labels: Sequence[Sequence[str]], groups: Sequence[str]) -> dict[str, tuple[str, ...]]:
    return {g: tuple(sorted({row[k] for row in labels})) for k, g in enumerate(groups)}


def train_supervised(
    classifiers: ClassifierSet,
    X: np.ndarray,
    labels: Sequence[Sequence[str]],
    groups: Sequence[str],
    indices: Sequence[int],
) -> None:
    """Feed ``indices`` (in that order) to ``classifiers`` as fully labelled instances.

    The same as calling :func:`grounding.learning.update` with each image's labels in turn
    (each word is in its group's category, so the other words of the group are its
    negatives), but with one ``partial_fit`` call per concept instead of one per image and
    concept: the concepts' classifiers are independent and each sees its rows in the same
    order with the same weights, so the result is identical, only faster (law
    ``test_supervised_training_equals_one_update_per_image``).
    """
    words = _words(labels, groups)
    for g, ws in words.items():
        for w in ws:
            classifiers.set_category(w, g)
    idx = list(indices)
    if not idx:
        return
    for k, ws in enumerate(words.values()):
        column = np.array([labels[i][k] for i in idx])
        for w in ws:
            classifiers.learn(w, X[idx], column == w)


def group_accuracy(
    classifiers: ClassifierSet,
    X: np.ndarray,
    labels: Sequence[Sequence[str]],
    groups: Sequence[str],
    indices: Sequence[int],
) -> dict[str, float]:
    """Per group: share of ``indices`` whose most probable concept of the group is right
    (a group with an unlearned word scores on the learned ones)."""
    out: dict[str, float] = {}
    for k, g in enumerate(groups):
        words = [w for w in classifiers.in_category(g) if w in classifiers]
        if not words:
            out[g] = 0.0
            continue
        P = classifiers.degrees(X[list(indices)], words)
        pred = np.array(words)[P.argmax(axis=1)]
        truth = np.array([labels[i][k] for i in indices])
        out[g] = float((pred == truth).mean())
    return out


def supervised_accuracy(
    X: np.ndarray,
    labels: Sequence[Sequence[str]],
    groups: Sequence[str],
    train: Sequence[int],
    test: Sequence[int],
    settings: ClassifierSettings | None = None,
    epochs: int = 1,
) -> dict[str, float]:
    """Train a fresh classifier set on ``train`` (``epochs`` passes, each in the given
    order) and return accuracy per group on ``test``."""
    cs = ClassifierSet(settings)
    for _ in range(epochs):
        train_supervised(cs, X, labels, groups, train)
    return group_accuracy(cs, X, labels, groups, test)


def learning_curve(
    X: np.ndarray,
    labels: Sequence[Sequence[str]],
    groups: Sequence[str],
    train: Sequence[int],
    test: Sequence[int],
    every: int = 10,
    settings: ClassifierSettings | None = None,
) -> list[tuple[int, dict[str, float]]]:
    """Accuracy per group on ``test`` after every ``every`` training images."""
    cs = ClassifierSet(settings)
    train_supervised(cs, X, labels, groups, [])
    out = []
    for start in range(0, len(train), every):
        train_supervised(cs, X, labels, groups, train[start : start + every])
        out.append((min(start + every, len(train)), group_accuracy(cs, X, labels, groups, test)))
    return out


def evaluate(
    images: Path | str | None = None,
    n_train: int = 500,
    seed: int = 0,
    cache_dir: Path | str | None = None,
    n_jobs: int = -1,
    settings: ClassifierSettings | None = None,
) -> EvalResult:
    """``dsttr grounding eval``: load (or render) the dataset, extract or load the cached
    features, train on a seeded random split of ``n_train`` images, test on the rest.

    The folder is validated in full before any feature is computed.
    """
    from grounding.features import FeatureExtractor

    ds: Dataset = (
        builtin_dataset(cache_dir=cache_dir) if images is None else load_dataset(images)
    )
    train, test = split(len(ds), n_train, seed)
    fx = FeatureExtractor(cache_dir=cache_dir, n_jobs=n_jobs)
    t0 = time.perf_counter()
    X = fx.features(ds.paths)
    seconds = time.perf_counter() - t0
    acc = supervised_accuracy(X, ds.labels, ds.groups, train, test, settings)
    return EvalResult(len(ds), len(train), len(test), acc, seconds)
