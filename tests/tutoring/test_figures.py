"""Fig. 6 from a (synthetic) study result: three panels, one line per arm, files written."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tutoring.experiment import ArmInfo, Curve, FoldResult, StudyResult, StudySettings
from tutoring.figures import figure6, write_figures

ARMS = ("L+UC+CD", "T-UC-CD", "L+UC(adaptive)+CD")


def synthetic_result(folds: int = 3) -> StudyResult:
    rng = np.random.default_rng(0)
    out = []
    for a, arm in enumerate(ARMS):
        for k in range(folds):
            seen = np.arange(0, 60, 10)
            acc = np.minimum(1, seen / (60 + 20 * a)) + rng.normal(0, 0.01, len(seen))
            acc[0] = 0
            cost = np.cumsum(np.r_[0, rng.uniform(5 + 5 * a, 10 + 5 * a, len(seen) - 1)])
            out.append(FoldResult(arm, k, k, Curve(seen, acc, cost, [0.9] * len(seen), seen * 2)))
    return StudyResult(
        StudySettings(100, 50, 10, 0, "x", "c"),
        tuple(ArmInfo(a, a.replace("(adaptive)", ""), "p", "d") for a in ARMS),
        tuple(out),
    )


def test_three_panels_one_line_per_arm() -> None:
    r = synthetic_result()
    fig = figure6(r)
    axes = fig.get_axes()
    assert len(axes) == 3
    for ax in axes:
        assert len(ax.get_lines()) == len(ARMS)
    # (c) plots mean accuracy against mean cost.
    m = r.mean_curve("T-UC-CD")
    x, y = axes[2].get_lines()[1].get_data()
    assert np.allclose(x, m.cost) and np.allclose(y, m.accuracy)
    labels = [t.get_text() for t in axes[2].get_legend().get_texts()]
    assert labels[2].startswith("L+UC(adaptive)+CD")
    assert axes[2].get_lines()[2].get_color() == "#d62728"


@pytest.mark.parametrize("band", [True, False])
def test_band_is_optional(band: bool) -> None:
    ax = figure6(synthetic_result(), band=band).get_axes()[0]
    assert (len(ax.collections) == len(ARMS)) is band


def test_single_fold_draws_no_band() -> None:
    assert len(figure6(synthetic_result(folds=1)).get_axes()[0].collections) == 0


def test_writes_png_and_pdf(tmp_path: Path) -> None:
    paths = write_figures(synthetic_result(), tmp_path / "out")
    assert [p.name for p in paths] == ["fig6.png", "fig6.pdf"]
    assert paths[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert paths[1].read_bytes()[:5] == b"%PDF-"
