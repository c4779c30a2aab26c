"""The ANOVA: checked against scipy's one-way ANOVA and an independent regression on
effect-coded (+1/-1) columns, and its sums of squares against the total."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.stats import f as f_dist
from scipy.stats import f_oneway

from tutoring.conditions import CONDITIONS
from tutoring.stats import (
    FACTORS,
    PAPER_PARTIAL_ETA_SQUARED,
    StatsError,
    condition_anova,
    effect_order,
    factorial_anova,
    one_way_anova,
    paper_comparison,
    threshold_anova,
)

values = st.floats(-100, 100, allow_nan=False, allow_infinity=False)


@given(st.integers(2, 5), st.integers(2, 6), st.data())
def test_one_factor_equals_f_oneway(groups: int, n: int, data: st.DataObject) -> None:
    cells = {(g,): data.draw(st.lists(values, min_size=n, max_size=n)) for g in range(groups)}
    ys = [np.asarray(v) for v in cells.values()]
    if sum(((v - v.mean()) ** 2).sum() for v in ys) < 1e-6:
        return  # no within-group variance: F undefined
    ours = factorial_anova(cells, ("G",)).row("G")
    ref = f_oneway(*ys)
    assert ours.f == pytest.approx(ref.statistic, rel=1e-6, abs=1e-9)
    if math.isnan(ref.pvalue):  # scipy gives no p when the group means are equal (F = 0)
        assert ours.f == pytest.approx(0.0, abs=1e-9) and ours.p == pytest.approx(1.0)
    else:
        assert ours.p == pytest.approx(ref.pvalue, rel=1e-6, abs=1e-12)


@given(st.lists(st.lists(values, min_size=1, max_size=6), min_size=2, max_size=4))
def test_one_way_with_unequal_groups_equals_f_oneway(groups: list[list[float]]) -> None:
    ys = [np.asarray(v) for v in groups]
    if sum(len(v) for v in ys) <= len(ys) or sum(((v - v.mean()) ** 2).sum() for v in ys) < 1e-6:
        return
    ours = one_way_anova({str(i): v for i, v in enumerate(groups)}).row("Group")
    ref = f_oneway(*ys)
    assert ours.f == pytest.approx(ref.statistic, rel=1e-6, abs=1e-9)
    if math.isnan(ref.pvalue):  # scipy gives no p when the group means are equal (F = 0)
        assert ours.f == pytest.approx(0.0, abs=1e-9) and ours.p == pytest.approx(1.0)
    else:
        assert ours.p == pytest.approx(ref.pvalue, rel=1e-6, abs=1e-12)


def _regression_reference(Y: np.ndarray) -> dict[tuple[int, ...], tuple[float, float]]:
    """2x2x2 by least squares on +1/-1 effect-coded columns and their products:
    ``SS_effect = N * beta^2`` (orthogonal columns); F against the residual mean square."""
    cells = list(itertools.product((0, 1), repeat=3))
    n = Y.shape[-1]
    rows, y = [], []
    for c in cells:
        for v in Y[c]:
            rows.append([1 if b else -1 for b in c])
            y.append(v)
    X0, yv = np.array(rows, float), np.array(y)
    subsets = [s for r in (1, 2, 3) for s in itertools.combinations(range(3), r)]
    X = np.column_stack([np.ones(len(yv))] + [np.prod(X0[:, list(s)], axis=1) for s in subsets])
    beta, *_ = np.linalg.lstsq(X, yv, rcond=None)
    resid = yv - X @ beta
    df_e = len(yv) - X.shape[1]
    mse = float(resid @ resid) / df_e
    assert df_e == 8 * (n - 1)
    out = {}
    for j, s in enumerate(subsets, start=1):
        ss = len(yv) * beta[j] ** 2
        f = ss / mse
        out[s] = (f, float(f_dist.sf(f, 1, df_e)))
    return out


@given(st.integers(2, 5), st.integers(0, 10_000))
def test_three_factors_equal_effect_coded_regression(n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    Y = rng.normal(0, 1, (2, 2, 2, n)) + rng.normal(0, 2, (2, 2, 2, 1))
    cells = {c: list(Y[c]) for c in itertools.product((0, 1), repeat=3)}
    t = factorial_anova(cells, ("A", "B", "C"))
    ref = _regression_reference(Y)
    for s, (f, p) in ref.items():
        row = t.row(" x ".join("ABC"[i] for i in s))
        assert row.df == 1
        assert row.f == pytest.approx(f, rel=1e-7)
        assert row.p == pytest.approx(p, rel=1e-6, abs=1e-300)


@given(st.lists(st.integers(2, 3), min_size=1, max_size=3), st.integers(2, 4), st.integers(0, 1000))
def test_sums_of_squares_add_up(shape: list[int], n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    cells = {c: list(rng.normal(0, 1, n) + sum(c)) for c in itertools.product(*map(range, shape))}
    t = factorial_anova(cells, [f"F{i}" for i in range(len(shape))])
    total = t.row("Total")
    assert sum(r.ss for r in t.rows if r.effect != "Total") == pytest.approx(total.ss, rel=1e-9)
    assert sum(r.df for r in t.rows if r.effect != "Total") == total.df


def test_hand_computed_two_by_two() -> None:
    # Cell means ax 1.5, ay 3.5, bx 2.5, by 6.5; grand 3.5; each cell's SS 0.5.
    cells = {("a", "x"): [1, 2], ("a", "y"): [3, 4], ("b", "x"): [2, 3], ("b", "y"): [6, 7]}
    t = factorial_anova(cells, ("A", "B"))
    assert [(r.effect, r.ss) for r in t.rows] == [
        ("A", 8.0),
        ("B", 18.0),
        ("A x B", 2.0),
        ("Error", 2.0),
        ("Total", 30.0),
    ]
    assert t.row("B").f == pytest.approx(36.0)
    assert t.row("A x B").f == pytest.approx(4.0)


def test_unbalanced_or_incomplete_designs_are_rejected() -> None:
    with pytest.raises(StatsError, match="unbalanced"):
        factorial_anova({("a",): [1, 2], ("b",): [1, 2, 3]}, ("A",))
    with pytest.raises(StatsError, match="no observations"):
        factorial_anova({("a", "x"): [1, 2], ("b", "y"): [1, 2]}, ("A", "B"))
    with pytest.raises(StatsError, match="at least 2"):
        factorial_anova({("a",): [1], ("b",): [2]}, ("A",))


def test_zero_variance_gives_no_f() -> None:
    t = factorial_anova({("a",): [1, 1], ("b",): [2, 2]}, ("A",))
    assert math.isnan(t.row("A").f) and math.isnan(t.row("A").p)
    assert "A" in t.render()


def test_condition_anova_names_the_paper_factors() -> None:
    rng = np.random.default_rng(0)
    perf = {
        c.name: list(rng.normal(1.0 if c.initiative == "learner" else 0.0, 0.1, 4))
        for c in CONDITIONS
    }
    perf["L+UC(adaptive)+CD"] = [9.0] * 4  # ignored
    t = condition_anova(perf)
    assert [r.effect for r in t.effects] == [
        "Initiative",
        "Uncertainty",
        "Context-Dependency",
        "Initiative x Uncertainty",
        "Initiative x Context-Dependency",
        "Uncertainty x Context-Dependency",
        "Initiative x Uncertainty x Context-Dependency",
    ]
    assert t.row("Initiative").p < 1e-6 < t.row("Uncertainty").p
    text = t.render()
    assert "Initiative x Uncertainty" in text and "**" in text
    assert t.to_json()["rows"][-1]["f"] is None
    with pytest.raises(StatsError, match="missing T-UC-CD"):
        condition_anova({k: v for k, v in perf.items() if k != "T-UC-CD"})
    assert FACTORS[0] == "Initiative"


def test_threshold_anova_is_a_one_way_comparison() -> None:
    t = threshold_anova([1.0, 1.1, 0.9], [2.0, 2.1, 1.9, 2.0])
    ref = f_oneway([1.0, 1.1, 0.9], [2.0, 2.1, 1.9, 2.0])
    assert t.row("Confidence Threshold").f == pytest.approx(ref.statistic)


# ---- effect sizes ----------------------------------------------------------------------


@given(st.lists(st.integers(2, 3), min_size=1, max_size=3), st.integers(2, 4), st.integers(0, 1000))
def test_partial_eta_squared_is_f_over_f_plus_error_df(shape: list[int], n: int,
                                                       seed: int) -> None:
    rng = np.random.default_rng(seed)
    cells = {c: list(rng.normal(0, 1, n) + 0.5 * sum(c)) for c in
             itertools.product(*map(range, shape))}
    t = factorial_anova(cells, [f"F{i}" for i in range(len(shape))])
    df_e = t.row("Error").df
    for r in t.effects:
        assert 0.0 <= r.partial_eta_squared <= 1.0
        # eta_p^2 = SS / (SS + SS_e) = F df / (F df + df_e)
        assert r.partial_eta_squared == pytest.approx(r.f * r.df / (r.f * r.df + df_e), rel=1e-9)
    assert math.isnan(t.row("Error").partial_eta_squared)


@given(st.integers(2, 5), st.integers(0, 10_000))
def test_contrasts_are_differences_of_the_cell_means(n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    Y = rng.normal(0, 1, (2, 2, 2, n))
    t = factorial_anova({c: list(Y[c]) for c in itertools.product((0, 1), repeat=3)},
                        ("A", "B", "C"))
    m = Y.mean(-1)
    assert t.row("A").contrast == pytest.approx(m[0].mean() - m[1].mean())
    ab = (m[0, 0] - m[0, 1]).mean() - (m[1, 0] - m[1, 1]).mean()
    assert t.row("A x B").contrast == pytest.approx(ab)
    assert t.row("A x B").contrast_label == "(0 - 1) x (0 - 1)"
    # a main effect's SS is N * (contrast / 2)^2 for two levels
    assert t.row("A").ss == pytest.approx(Y.size * (t.row("A").contrast / 2) ** 2)
    assert dict(t.means)[("1", "0", "1")] == pytest.approx(m[1, 0, 1])


def test_the_study_contrasts_read_as_the_paper_names_them() -> None:
    rng = np.random.default_rng(1)
    perf = {c.name: list(rng.normal(2.0 if c.initiative == "learner" else 1.0, 0.1, 5))
            for c in CONDITIONS}
    t = condition_anova(perf)
    assert t.row("Initiative").contrast_label == "learner - tutor"
    assert t.row("Initiative").contrast == pytest.approx(1.0, abs=0.15)
    assert t.row("Uncertainty").contrast_label == "+UC - -UC"
    assert "eta_p^2" in t.render() and "cell means" in t.render()
    assert t.to_json()["rows"][0]["partial_eta_squared"] > 0.9
    assert effect_order(t)[0] == "Initiative"
    assert "here I >" in paper_comparison(t)


def test_the_paper_effect_sizes_follow_from_its_f_values() -> None:
    assert PAPER_PARTIAL_ETA_SQUARED == {"Initiative": 0.747, "Uncertainty": 0.575,
                                         "Initiative x Uncertainty": 0.561,
                                         "Context-Dependency": 0.028}


def test_the_one_way_anova_has_its_effect_size_and_contrast() -> None:
    t = threshold_anova([1.0, 1.1, 0.9], [2.0, 2.1, 1.9, 2.0])
    r = t.row("Confidence Threshold")
    assert r.contrast == pytest.approx(-1.0) and r.contrast_label == "constant - adaptive"
    assert r.partial_eta_squared == pytest.approx(r.ss / (r.ss + t.row("Error").ss))
