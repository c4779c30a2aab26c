"""The open set of incremental concept classifiers."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSet, ClassifierSettings
from grounding.errors import GroundingError
from tests.grounding.conftest import toy_blobs


@settings(max_examples=15)
@given(st.integers(0, 10_000))
def test_learns_a_separable_toy_problem(seed: int) -> None:
    X, y = toy_blobs(120, seed=seed)
    cs = ClassifierSet()
    for i in range(0, 80, 8):  # small batches (same as one at a time, see below)
        cs.learn("red", X[i : i + 8], y[i : i + 8])
    p = cs.degrees(X[80:], ["red"])[:, 0]
    assert ((p > 0.5) == y[80:]).mean() >= 0.95


def test_concepts_are_created_on_first_use_and_unknown_ones_have_no_opinion() -> None:
    cs = ClassifierSet()
    assert cs.concepts == () and cs.degree("red", np.ones(3)) is None
    cs.learn("red", np.ones((1, 3)), [True])
    cs.learn("wug", np.zeros((1, 3)), [False])
    assert cs.concepts == ("red", "wug") and "wug" in cs
    assert cs.counts("red") == (1, 0) and cs.counts("wug") == (0, 1)
    with pytest.raises(GroundingError, match="unknown concept"):
        cs.degrees(np.ones((1, 3)), ["blue"])


def test_one_example_does_not_make_the_learner_certain() -> None:
    """The early-overconfidence problem: with the chosen settings one positive example
    leans towards yes on everything but is nowhere near the 0.9 positive threshold."""
    rng = np.random.default_rng(0)
    X = np.abs(rng.normal(size=(50, 64)))
    X /= np.linalg.norm(X, axis=1, keepdims=True)
    cs = ClassifierSet()
    cs.learn("red", X[:1], [True])
    p = cs.degrees(X[1:], ["red"])[:, 0]
    assert (p < 0.9).all()
    hasty = ClassifierSet(ClassifierSettings(learning_rate="optimal", class_weighting=False))
    hasty.learn("red", X[:1], [True])
    assert (hasty.degrees(X[1:], ["red"])[:, 0] > 0.9).mean() > 0.9  # the default schedule


def test_degree_is_predict_proba() -> None:
    X, y = toy_blobs(40, seed=3)
    cs = ClassifierSet()
    cs.learn("c", X, y)
    model = cs._concepts["c"].model
    assert np.allclose(cs.degrees(X, ["c"])[:, 0], model.predict_proba(X)[:, 1])


def test_settings_are_in_one_place_and_used() -> None:
    clf = DEFAULT_SETTINGS.make()
    assert clf.loss == "log_loss" and clf.learning_rate == DEFAULT_SETTINGS.learning_rate
    assert clf.eta0 == DEFAULT_SETTINGS.eta0 and clf.alpha == DEFAULT_SETTINGS.alpha


def test_bad_updates_are_rejected() -> None:
    cs = ClassifierSet()
    cs.learn("red", np.ones((1, 3)), [True])
    with pytest.raises(GroundingError, match="3-d"):
        cs.learn("red", np.ones((1, 4)), [True])
    with pytest.raises(GroundingError, match="labels"):
        cs.learn("red", np.ones((2, 3)), [True])
    with pytest.raises(GroundingError):
        cs.learn("", np.ones((1, 3)), [True])


def test_categories_group_concepts() -> None:
    cs = ClassifierSet()
    for c in ("red", "square", "blue"):
        cs.learn(c, np.ones((1, 2)), [True])
    cs.set_category("red", "color")
    cs.set_category("blue", "color")
    assert cs.in_category("color") == ("red", "blue") and cs.category("square") is None


def test_one_batch_update_equals_row_by_row_updates() -> None:
    X, y = toy_blobs(30, seed=5)
    batch, rows = ClassifierSet(), ClassifierSet()
    batch.learn("c", X[:4], y[:4])
    batch.learn("c", X[4:], y[4:])
    for i in range(30):
        rows.learn("c", X[i : i + 1], [bool(y[i])])
    assert np.allclose(batch.degrees(X, ["c"]), rows.degrees(X, ["c"]))
    assert batch.counts("c") == rows.counts("c")
