"""The open set of incremental concept classifiers."""

from __future__ import annotations

import itertools
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from grounding.classifiers import (
    CRITERION_RATES,
    DEFAULT_SETTINGS,
    PRESETS,
    ClassifierSet,
    ClassifierSettings,
)
from grounding.errors import GroundingError
from tests.grounding.conftest import toy_blobs

TOL = 1e-9  # the equality with scikit-learn asked for; measured differences are ~1e-15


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
    assert cs.weights("red") is None
    cs.learn("red", np.ones((1, 3)), [True])
    cs.learn("wug", np.zeros((1, 3)), [False])
    assert cs.concepts == ("red", "wug") and "wug" in cs
    assert cs.counts("red") == (1, 0) and cs.counts("wug") == (0, 1)
    with pytest.raises(GroundingError, match="unknown concept"):
        cs.degrees(np.ones((1, 3)), ["blue"])


def test_the_calibrated_preset_is_not_certain_after_one_example() -> None:
    """With the calibrated preset one positive example leans towards yes on everything but
    is nowhere near the 0.9 positive threshold; the default's larger step makes it
    certain of many objects at once (confidence unreliable early), scikit-learn's
    'optimal' schedule of nearly all."""
    rng = np.random.default_rng(0)
    X = np.abs(rng.normal(size=(50, 64)))
    X /= np.linalg.norm(X, axis=1, keepdims=True)

    def certain(settings: ClassifierSettings) -> float:
        cs = ClassifierSet(settings)
        cs.learn("red", X[:1], [True])
        return float((cs.degrees(X[1:], ["red"])[:, 0] > 0.9).mean())

    assert certain(PRESETS["calibrated"]) == 0.0
    assert 0.3 < certain(DEFAULT_SETTINGS)
    assert certain(ClassifierSettings(learning_rate="optimal")) > 0.9


def test_the_default_is_plain_logistic_sgd() -> None:
    d = DEFAULT_SETTINGS
    assert (d.learning_rate, d.class_weighting, d.alpha, d.negatives) == (
        "constant", False, 1e-4, "dialogue")
    assert d.eta0 in CRITERION_RATES and PRESETS["default"] == d
    c = PRESETS["calibrated"]
    assert (c.learning_rate, c.eta0, c.class_weighting) == ("constant", 0.5, True)


def test_settings_are_in_one_place_and_used() -> None:
    clf = DEFAULT_SETTINGS.make()
    assert clf.loss == "log_loss" and clf.learning_rate == DEFAULT_SETTINGS.learning_rate
    assert clf.eta0 == DEFAULT_SETTINGS.eta0 and clf.alpha == DEFAULT_SETTINGS.alpha
    assert not DEFAULT_SETTINGS.uses_sklearn  # the fast engine by default
    assert ClassifierSettings(average=True).uses_sklearn


@pytest.mark.parametrize(
    "kwargs",
    [
        {"learning_rate": "sometimes"},
        {"engine": "torch"},
        {"engine": "numpy", "average": True},
        {"alpha": -1.0},
        {"learning_rate": "optimal", "alpha": 0.0},
        {"eta0": 0.0},
    ],
)
def test_bad_settings_are_rejected(kwargs: dict[str, object]) -> None:
    with pytest.raises(GroundingError):
        ClassifierSettings(**kwargs)  # type: ignore[arg-type]


def test_bad_updates_are_rejected() -> None:
    cs = ClassifierSet()
    cs.learn("red", np.ones((1, 3)), [True])
    with pytest.raises(GroundingError, match="3-d"):
        cs.learn("red", np.ones((1, 4)), [True])
    with pytest.raises(GroundingError, match="3-d"):
        cs.learn("blue", np.ones((1, 4)), [True])  # one dimension per set
    with pytest.raises(GroundingError, match="labels"):
        cs.learn("red", np.ones((2, 3)), [True])
    with pytest.raises(GroundingError):
        cs.learn("", np.ones((1, 3)), [True])
    with pytest.raises(GroundingError, match="one feature row"):
        cs.learn_many(np.ones((2, 3)), {"red": True})
    with pytest.raises(GroundingError, match="3-d"):
        cs.degree("red", np.ones(4))
    assert cs.concepts == ("red",) and cs.counts("red") == (1, 0)


@pytest.mark.parametrize("engine", ["numpy", "sklearn"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_features_are_rejected_and_leave_no_trace(engine: str, bad: float) -> None:
    cs = ClassifierSet(ClassifierSettings(engine=engine))
    cs.learn("red", [[1.0, 0.0]], [True])
    before = cs.weights("red")
    row = np.array([[bad, 0.0]])
    for update in (
        lambda: cs.learn("red", row, [True]),
        lambda: cs.learn("blue", row, [True]),
        lambda: cs.learn("red", np.vstack([[0.0, 1.0], row]), [True, False]),
        lambda: cs.learn_many(row[0], {"red": True, "blue": False}),
    ):
        with pytest.raises(GroundingError, match="non-finite"):
            update()
    assert cs.concepts == ("red",) and cs.counts("red") == (1, 0)
    after = cs.weights("red")
    assert before is not None and after is not None
    assert np.array_equal(before[0], after[0]) and before[1] == after[1]


def test_categories_group_concepts() -> None:
    cs = ClassifierSet()
    for c in ("red", "square", "blue"):
        cs.learn(c, np.ones((1, 2)), [True])
    cs.set_category("red", "color")
    cs.set_category("blue", "color")
    assert cs.in_category("color") == ("red", "blue") and cs.category("square") is None


@given(st.integers(0, 10_000), st.lists(st.integers(1, 29), max_size=4))
def test_one_batch_update_equals_row_by_row_updates(seed: int, cuts: list[int]) -> None:
    X, y = toy_blobs(30, seed=seed)
    batch, rows = ClassifierSet(), ClassifierSet()
    edges = [0, *sorted(set(cuts)), 30]
    for lo, hi in itertools.pairwise(edges):
        batch.learn("c", X[lo:hi], y[lo:hi])
    for i in range(30):
        rows.learn("c", X[i : i + 1], [bool(y[i])])
    np.testing.assert_allclose(batch.degrees(X, ["c"]), rows.degrees(X, ["c"]), atol=1e-12)
    assert batch.counts("c") == rows.counts("c")


# ---- the same model as scikit-learn's partial_fit -------------------------------------

_SCHEDULES = st.one_of(
    st.builds(
        lambda a, e, r: ("constant" if r else "adaptive", a, e),
        st.sampled_from([0.0, 1e-6, 1e-4, 1e-2, 0.5, 1.0, 2.0]),
        st.sampled_from([0.01, 0.5, 0.999999, 1.0]),
        st.booleans(),
    ),
    st.tuples(st.just("optimal"), st.sampled_from([1e-6, 1e-4, 1e-2, 1.0]), st.just(0.5)),
    st.tuples(st.just("invscaling"), st.sampled_from([1e-4, 0.1]), st.sampled_from([0.1, 1.0])),
)


@st.composite
def update_sequences(
    draw: st.DrawFn,
) -> tuple[ClassifierSettings, list[tuple[str, np.ndarray, list[bool]]]]:
    """Settings and a sequence of ``learn`` calls (concept, rows, labels) on random rows."""
    rate, alpha, eta0 = draw(_SCHEDULES)
    s = ClassifierSettings(
        alpha=alpha, eta0=eta0, learning_rate=rate, class_weighting=draw(st.booleans())
    )
    d = draw(st.sampled_from([1, 3, 17, 1280]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    scale = draw(st.sampled_from([0.1, 1.0, 10.0]))
    calls = []
    for _ in range(draw(st.integers(1, 10))):
        labels = draw(st.lists(st.booleans(), min_size=1, max_size=4))
        X = rng.normal(size=(len(labels), d)) * scale
        if draw(st.booleans()):
            X = np.abs(X) / np.maximum(np.linalg.norm(X, axis=1, keepdims=True), 1e-12)
        calls.append((draw(st.sampled_from(["red", "blue", "square"])), X, labels))
    return s, calls


def _reference(
    s: ClassifierSettings, calls: list[tuple[str, np.ndarray, list[bool]]]
) -> dict[str, object]:
    """scikit-learn's SGDClassifier.partial_fit per concept, the class weights counted here."""
    models: dict[str, object] = {}
    seen: dict[str, list[int]] = {}
    for concept, X, labels in calls:
        model = models.setdefault(concept, s.make())
        counts = seen.setdefault(concept, [0, 0])  # negatives, positives
        weights = []
        for y in labels:
            counts[int(y)] += 1
            weights.append(sum(counts) / (2.0 * counts[int(y)]))
        model.partial_fit(  # type: ignore[attr-defined]
            X,
            np.array(labels, dtype=int),
            classes=[0, 1],
            sample_weight=np.array(weights) if s.class_weighting else None,
        )
    return models


@given(update_sequences())
def test_updates_equal_scikit_learn_partial_fit(
    case: tuple[ClassifierSettings, list[tuple[str, np.ndarray, list[bool]]]],
) -> None:
    s, calls = case
    cs = ClassifierSet(s)
    for concept, X, labels in calls:
        cs.learn(concept, X, labels)
    models = _reference(s, calls)
    assert set(cs.concepts) == set(models)
    probe = np.vstack([X for _, X, _ in calls])
    for concept, model in models.items():
        w = cs.weights(concept)
        assert w is not None
        np.testing.assert_allclose(w[0], model.coef_[0], rtol=TOL, atol=TOL)  # type: ignore[attr-defined]
        np.testing.assert_allclose(w[1], model.intercept_[0], rtol=TOL, atol=TOL)  # type: ignore[attr-defined]
        np.testing.assert_allclose(
            cs.degrees(probe, [concept])[:, 0],
            model.predict_proba(probe)[:, 1],  # type: ignore[attr-defined]
            rtol=TOL,
            atol=TOL,
        )


def test_degree_is_predict_proba() -> None:
    X, y = toy_blobs(40, seed=3)
    ours, theirs = ClassifierSet(), ClassifierSet(ClassifierSettings(engine="sklearn"))
    ours.learn("c", X, y)
    theirs.learn("c", X, y)
    model = theirs._models["c"]
    assert np.allclose(ours.degrees(X, ["c"])[:, 0], model.predict_proba(X)[:, 1], atol=TOL)
    assert np.allclose(theirs.degrees(X, ["c"])[:, 0], model.predict_proba(X)[:, 1], atol=TOL)
    assert ours.degree("c", X[0]) == pytest.approx(model.predict_proba(X[:1])[0, 1], abs=TOL)


def test_averaged_sgd_is_served_by_scikit_learn() -> None:
    X, y = toy_blobs(120, seed=1)
    s = ClassifierSettings(learning_rate="optimal", alpha=1e-3, class_weighting=False, average=True)
    cs = ClassifierSet(s)
    for i in range(0, 80, 8):
        cs.learn("c", X[i : i + 8], y[i : i + 8])
    model = cs._models["c"]
    assert np.allclose(cs.degrees(X[80:], ["c"])[:, 0], model.predict_proba(X[80:])[:, 1])
    assert ((cs.degrees(X[80:], ["c"])[:, 0] > 0.5) == y[80:]).mean() >= 0.95


# ---- many concepts at once, forks, processes ------------------------------------------


@given(
    st.integers(0, 2**32 - 1),
    st.lists(
        st.dictionaries(
            st.sampled_from(["red", "blue", "green", "square"]), st.booleans(), max_size=4
        ),
        min_size=1,
        max_size=8,
    ),
    st.sampled_from(
        [
            DEFAULT_SETTINGS,
            ClassifierSettings(learning_rate="optimal", class_weighting=False),
            ClassifierSettings(alpha=1.0, eta0=1.0),
            ClassifierSettings(engine="sklearn"),
        ]
    ),
)
def test_learn_many_equals_one_learn_per_concept(
    seed: int, steps: list[dict[str, bool]], s: ClassifierSettings
) -> None:
    rng = np.random.default_rng(seed)
    many, one = ClassifierSet(s), ClassifierSet(s)
    one.learn("green", np.ones((1, 6)), [True])  # a concept order that differs from the steps'
    many.learn("green", np.ones((1, 6)), [True])
    for labels in steps:
        x = rng.normal(size=6)
        many.learn_many(x, labels)
        for c, y in labels.items():
            one.learn(c, x[None], [y])
    assert many.concepts == one.concepts
    for c in one.concepts:
        assert many.counts(c) == one.counts(c)
        a, b = many.weights(c), one.weights(c)
        assert a is not None and b is not None
        np.testing.assert_allclose(a[0], b[0], rtol=1e-12, atol=1e-12)
        assert a[1] == pytest.approx(b[1], rel=1e-12, abs=1e-12)


@settings(max_examples=20)
@given(
    st.integers(0, 2**32 - 1),
    st.sampled_from([DEFAULT_SETTINGS, ClassifierSettings(engine="sklearn")]),
)
def test_a_copy_is_independent_and_equal(seed: int, s: ClassifierSettings) -> None:
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(20, 5))
    cs = ClassifierSet(s)
    cs.learn("red", X[:10], rng.random(10) < 0.5)
    cs.set_category("red", "color")
    fork = cs.copy()
    assert np.array_equal(fork.degrees(X), cs.degrees(X)) and fork.category("red") == "color"
    before = cs.degrees(X)
    for _ in range(3):
        fork.learn_many(X[10], {"red": False, "blue": True})  # grows the fork's matrix too
    fork.learn("red", X[11:], rng.random(9) < 0.5)
    fork.set_category("blue", "color")
    assert np.array_equal(cs.degrees(X), before)
    assert cs.concepts == ("red",) and sum(cs.counts("red")) == 10
    assert cs.in_category("color") == ("red",) and sum(fork.counts("red")) == 22
    # the original goes on learning exactly as the fork did from the same point
    twin = cs.copy()
    cs.learn("red", X[11:], [True] * 9)
    twin.learn("red", X[11:], [True] * 9)
    assert np.array_equal(cs.degrees(X), twin.degrees(X))


@pytest.mark.parametrize("s", [DEFAULT_SETTINGS, ClassifierSettings(engine="sklearn")])
def test_a_pickled_set_learns_on_identically(s: ClassifierSettings) -> None:
    rng = np.random.default_rng(7)
    X = rng.normal(size=(30, 8))
    cs = ClassifierSet(s)
    for i in range(10):
        cs.learn_many(X[i], {"red": i % 3 == 0, "blue": i % 3 == 1, "green": i % 3 == 2})
    cs.set_category("red", "color")
    back = pickle.loads(pickle.dumps(cs))
    assert back.concepts == cs.concepts and back.category("red") == "color"
    assert np.array_equal(back.degrees(X), cs.degrees(X))
    for i in range(10, 30):  # more concepts than the pickled matrix has rows
        for c in (cs, back):
            c.learn_many(X[i], {"red": i % 2 == 0, f"new{i}": True})
    assert back.concepts == cs.concepts
    assert np.array_equal(back.degrees(X), cs.degrees(X))


def test_degrees_of_all_concepts_equal_each_degree() -> None:
    rng = np.random.default_rng(2)
    X = rng.normal(size=(12, 4))
    cs = ClassifierSet()
    for i, c in enumerate(("a", "b", "c")):
        cs.learn(c, X[i::3], [j % 2 == 0 for j in range(4)])
    P = cs.degrees(X)
    assert P.shape == (12, 3)
    sub = cs.degrees(X, ["c", "a"])
    for i in range(12):
        for j, c in enumerate(cs.concepts):
            assert P[i, j] == pytest.approx(cs.degree(c, X[i]), abs=1e-14)
        assert np.allclose(sub[i], [P[i, 2], P[i, 0]])
    assert cs.judgements(X[0]) == pytest.approx(dict(zip(cs.concepts, P[0], strict=True)))
    assert ClassifierSet().degrees(X).shape == (12, 0)


def _round_trip(cs: ClassifierSet) -> ClassifierSet:
    import io

    buf = io.BytesIO()
    np.savez(buf, **cs.to_arrays())
    with np.load(io.BytesIO(buf.getvalue()), allow_pickle=False) as z:
        return ClassifierSet.from_arrays({k: z[k] for k in z.files})


@settings(max_examples=20)
@given(st.integers(0, 2**32 - 1), st.integers(0, 12),
       st.sampled_from([DEFAULT_SETTINGS, ClassifierSettings(class_weighting=True, eta0=0.5),
                        ClassifierSettings(learning_rate="optimal")]))
def test_arrays_round_trip(seed: int, n: int, s: ClassifierSettings) -> None:
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n + 10, 4))
    cs = ClassifierSet(s)
    for i in range(n):
        cs.learn_many(X[i], {"red": bool(i % 2), f"c{i % 3}": True})
    cs.set_category("red", "color")
    cs.set_category("pink", "color")  # declared, never trained
    back = _round_trip(cs)
    assert back.settings == cs.settings and back.concepts == cs.concepts
    assert back.in_category("color") == ("red", "pink")
    assert all(back.counts(c) == cs.counts(c) for c in cs.concepts)
    assert np.array_equal(back.degrees(X), cs.degrees(X))
    twin = cs.copy()  # a related set: the original learns on as its round trip does
    for i in range(n, n + 10):
        for c in (twin, back):
            c.learn_many(X[i], {"red": i % 3 == 0, f"new{i % 4}": True})
    assert back.concepts == twin.concepts
    assert np.array_equal(back.degrees(X), twin.degrees(X))


@pytest.mark.parametrize("damage", ["missing", "shape", "kind", "nan", "settings"])
def test_damaged_arrays_are_refused(damage: str) -> None:
    cs = ClassifierSet()
    cs.learn("red", np.eye(2), [True, False])
    a = dict(cs.to_arrays())
    match damage:
        case "missing":
            del a["W"]
        case "shape":
            a["b"] = np.zeros(3)
        case "kind":
            a["pos"] = np.array(["x"])
        case "nan":
            a["W"] = np.full((1, 2), np.nan)
        case "settings":
            a["settings"] = np.array('{"eta0": -1}')
    with pytest.raises(GroundingError):
        ClassifierSet.from_arrays(a)


def test_a_set_of_scikit_learns_models_is_not_plain_arrays() -> None:
    cs = ClassifierSet(ClassifierSettings(engine="sklearn"))
    cs.learn("red", np.eye(2), [True, False])
    with pytest.raises(GroundingError):
        cs.to_arrays()
