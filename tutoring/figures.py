"""The paper's Fig. 6 from a study result: (a) accuracy and (b) cumulative tutoring cost
against training instances seen, (c) accuracy against tutoring cost.

One curve per arm, the mean over its folds (:meth:`tutoring.experiment.StudyResult.mean_curve`),
with an optional band of plus or minus one standard deviation over the folds; the adaptive
arm (``L+UC(adaptive)+CD``) is drawn in red, as in the paper. The legend of (c) gives each
arm's mean overall performance (the gradient ``tan(beta)``). Drawn with matplotlib's Agg
backend: a bare ``matplotlib.figure.Figure``, never pyplot, so no display or global state.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tutoring.experiment import StudyResult

__all__ = ["figure6", "write_figures"]

# Learner-initiative conditions in blues/greys, tutor-initiative in warm colours; red is
# kept for the adaptive arm.
_COLOURS = {
    "L+UC+CD": "#1f3f8f",
    "L+UC-CD": "#8c8c8c",
    "L-UC+CD": "#3a9ad9",
    "L-UC-CD": "#17becf",
    "T+UC+CD": "#2ca02c",
    "T+UC-CD": "#9467bd",
    "T-UC+CD": "#ff7f0e",
    "T-UC-CD": "#8c564b",
}
_ADAPTIVE = "#d62728"


def _style(arm: str) -> dict[str, Any]:
    if "(" in arm:
        return {"color": _ADAPTIVE, "linewidth": 2.2}
    return {
        "color": _COLOURS.get(arm, None),
        "linewidth": 1.4,
        "linestyle": "-" if arm.startswith("L") else "--",
    }


def figure6(result: StudyResult, *, band: bool = True) -> Any:
    """A matplotlib figure of the three panels (not registered with pyplot)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12, 9), layout="constrained")
    grid = fig.add_gridspec(2, 2)
    ax_acc, ax_cost = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_perf = fig.add_subplot(grid[1, :])
    for arm in result.arm_names:
        curves = result.curves(arm)
        if not curves:
            continue
        mean = result.mean_curve(arm)
        seen = np.array(mean.seen)
        acc = np.array([c.accuracy for c in curves])
        cost = np.array([c.cost for c in curves])
        style = _style(arm)
        ax_acc.plot(seen, acc.mean(0), label=arm, **style)
        ax_cost.plot(seen, cost.mean(0), label=arm, **style)
        perf = result.performance(arm).mean()
        ax_perf.plot(cost.mean(0), acc.mean(0), label=f"{arm}  (tan \u03b2 = {perf:.2e})", **style)
        if band and len(curves) > 1:
            for ax, y in ((ax_acc, acc), (ax_cost, cost)):
                ax.fill_between(
                    seen,
                    y.mean(0) - y.std(0, ddof=1),
                    y.mean(0) + y.std(0, ddof=1),
                    color=style["color"],
                    alpha=0.12,
                    linewidth=0,
                )
            ax_perf.fill_between(
                cost.mean(0),
                acc.mean(0) - acc.std(0, ddof=1),
                acc.mean(0) + acc.std(0, ddof=1),
                color=style["color"],
                alpha=0.12,
                linewidth=0,
            )
    folds = max((len(result.curves(a)) for a in result.arm_names), default=0)
    note = f" (mean of {folds} folds" + (", band: \u00b11 sd)" if band and folds > 1 else ")")
    ax_acc.set(
        title="(a) Accuracy" + note,
        xlabel="training instances",
        ylabel="test accuracy",
        ylim=(0, 1),
    )
    ax_cost.set(
        title="(b) Tutoring cost" + note,
        xlabel="training instances",
        ylabel="cumulative tutoring cost",
    )
    ax_perf.set(
        title="(c) Overall performance: accuracy against tutoring cost",
        xlabel="cumulative tutoring cost",
        ylabel="test accuracy",
        ylim=(0, 1),
    )
    for ax in (ax_acc, ax_cost, ax_perf):
        ax.grid(True, alpha=0.3)
    ax_acc.legend(fontsize=8, loc="lower right")
    ax_perf.legend(fontsize=8, loc="lower right", ncol=2)
    return fig


def write_figures(
    result: StudyResult,
    out: Path | str,
    *,
    stem: str = "fig6",
    formats: Sequence[str] = ("png", "pdf"),
    band: bool = True,
) -> list[Path]:
    """Write :func:`figure6` as ``out/<stem>.<format>`` for each format; the paths written."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    fig = figure6(result, band=band)
    paths = []
    for fmt in formats:
        p = out / f"{stem}.{fmt}"
        fig.savefig(p, dpi=120)
        paths.append(p)
    return paths
