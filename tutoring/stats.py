"""Analysis of variance of the study's overall performance (folds are the subjects).

:func:`factorial_anova` is the between-subjects ANOVA of a balanced full factorial design
(every cell the same number of observations), any number of factors with any number of
levels; for the study's 2x2x2 design (:func:`condition_anova`) it gives the main effects of
Initiative, Uncertainty and Context-Dependency and all their interactions, each with its F
ratio against the within-cell mean square and its p value (``scipy.stats.f.sf``).

The sums of squares come from the cell means by inclusion-exclusion: the effect of a set
``S`` of factors at a cell is ``sum over T subset of S of (-1)^(|S|-|T|) * mean_T``, where
``mean_T`` is the mean of the observations agreeing with the cell on the factors in ``T``
(``mean_{}`` the grand mean); ``SS_S = sum over observations of effect_S^2`` with
``prod(levels - 1)`` degrees of freedom. In a balanced design these effects are orthogonal,
so the law ``test_sums_of_squares_add_up`` holds: the effects' and the error's sums of
squares add up to the total. With one factor it is the one-way ANOVA
(``test_one_factor_equals_f_oneway``); :func:`one_way_anova` also takes unequal groups.

**Effect sizes.** F grows with the precision of the folds as much as with the size of an
effect: between folds of simulated, balanced images the within-cell variance is tiny and F
runs into the thousands. Each row therefore also carries its **partial eta squared**
``SS_effect / (SS_effect + SS_error)`` (the share of the variance the effect and the error
leave that the effect explains, in [0, 1], law
``test_partial_eta_squared_is_f_over_f_plus_error_df``), and, when every factor of the
effect has two levels, its signed **contrast**: a main effect's difference of marginal means
(first level minus second, levels in sorted order: ``learner - tutor``, ``+UC - -UC``,
``+CD - -CD``), an interaction's difference of differences; the table keeps the cell means.
The study is compared with the paper by the *order* of the effect sizes
(:func:`effect_order`; the paper's own, :data:`PAPER_PARTIAL_ETA_SQUARED`, follows from
its F values with 1 and 152 degrees of freedom: 8 cells of 20 folds).

>>> cells = {("a", "x"): [1.0, 2.0], ("a", "y"): [3.0, 4.0],
...          ("b", "x"): [2.0, 3.0], ("b", "y"): [6.0, 7.0]}
>>> t = factorial_anova(cells, ("A", "B"))
>>> [(r.effect, r.df, r.ss) for r in t.rows]
[('A', 1, 8.0), ('B', 1, 18.0), ('A x B', 1, 2.0), ('Error', 4, 2.0), ('Total', 7, 30.0)]
>>> round(t.row("A").f, 6), round(t.row("A").p, 4), t.row("A").partial_eta_squared
(16.0, 0.0161, 0.8)
>>> t.row("A").contrast, t.row("B").contrast, t.row("A x B").contrast   # b - a, y - x
(-2.0, -3.0, 2.0)
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import attrs
import numpy as np

from tutoring.errors import TutoringError

__all__ = [
    "ADAPTIVE_ARM",
    "FACTORS",
    "PAPER_F",
    "PAPER_PARTIAL_ETA_SQUARED",
    "Analysis",
    "AnovaRow",
    "AnovaTable",
    "StatsError",
    "analyse",
    "condition_anova",
    "effect_order",
    "factorial_anova",
    "one_way_anova",
    "paper_comparison",
    "threshold_anova",
]

FACTORS = ("Initiative", "Uncertainty", "Context-Dependency")

PAPER_F: dict[str, float] = {
    "Initiative": 448.33,
    "Uncertainty": 206.06,
    "Initiative x Uncertainty": 194.31,
    "Context-Dependency": 4.31,
}
"""The F values the paper reports for its 2x2x2 ANOVA (the others are not reported)."""
PAPER_ERROR_DF = 8 * (20 - 1)
PAPER_PARTIAL_ETA_SQUARED: dict[str, float] = {
    k: round(f / (f + PAPER_ERROR_DF), 3) for k, f in PAPER_F.items()
}
"""The paper's partial eta squared, ``F / (F + 152)`` for its F values with 1 and 152
degrees of freedom: Initiative 0.747, Uncertainty 0.575, Initiative x Uncertainty 0.561,
Context-Dependency 0.028."""


class StatsError(TutoringError, ValueError):
    """The data do not make the design asked for (unbalanced, a missing cell, no error df)."""


@attrs.frozen
class AnovaRow:
    """One line of an ANOVA table; ``f``, ``p`` and ``partial_eta_squared`` are NaN on the
    Error and Total lines (``f`` and ``p`` also when the within-cell variance is zero)."""

    effect: str
    df: int
    ss: float
    ms: float
    f: float = math.nan
    p: float = math.nan
    partial_eta_squared: float = math.nan
    """``SS_effect / (SS_effect + SS_error)`` (NaN on the Error and Total lines)."""
    contrast: float = math.nan
    """The signed effect when every factor has two levels (see the module docstring)."""
    contrast_label: str = ""
    """What the contrast subtracts: ``learner - tutor``; ``(learner - tutor) x (+UC - -UC)``."""


@attrs.frozen
class AnovaTable:
    """An ANOVA table: effect rows, then ``Error`` and ``Total``."""

    title: str
    rows: tuple[AnovaRow, ...]
    means: tuple[tuple[tuple[str, ...], float], ...] = ()
    """The cell means: (the cell's levels, one per factor; its mean), in level order."""
    factors: tuple[str, ...] = ()

    def row(self, effect: str) -> AnovaRow:
        for r in self.rows:
            if r.effect == effect:
                return r
        raise KeyError(effect)

    @property
    def effects(self) -> tuple[AnovaRow, ...]:
        return tuple(r for r in self.rows if r.effect not in ("Error", "Total"))

    def render(self) -> str:
        """A fixed-width table with partial eta squared and the signed contrast beside F,
        significance marked ``*`` (p < 0.05) and ``**`` (p < 0.01), then the cell means."""
        width = max(len(r.effect) for r in self.rows)
        head = (f"{'effect':<{width}}  {'df':>4}  {'SS':>11}  {'MS':>11}  {'F':>9}  {'p':>9}"
                f"  {'eta_p^2':>7}  contrast")
        lines = [self.title, head, "-" * len(head)]
        for r in self.rows:
            lines.append(_render_row(r, width))
        if self.means:
            lines += ["", "cell means (" + ", ".join(self.factors) + "):"]
            lines += [f"  {' '.join(levels):<{width}}  {m:.4g}" for levels, m in self.means]
        return "\n".join(lines)

    def to_json(self) -> dict[str, object]:
        def num(x: float) -> float | None:
            return None if math.isnan(x) else float(x)

        return {
            "title": self.title,
            "rows": [
                {
                    "effect": r.effect,
                    "df": r.df,
                    "ss": r.ss,
                    "ms": r.ms,
                    "f": num(r.f),
                    "p": num(r.p),
                    "partial_eta_squared": num(r.partial_eta_squared),
                    "contrast": num(r.contrast),
                    "contrast_label": r.contrast_label,
                }
                for r in self.rows
            ],
            "factors": list(self.factors),
            "means": [{"cell": list(levels), "mean": m} for levels, m in self.means],
        }


def _render_row(r: AnovaRow, width: int) -> str:
    f = "" if math.isnan(r.f) else f"{r.f:9.2f}"
    p = "" if math.isnan(r.p) else (f"{r.p:9.2g}" if r.p < 1e-3 else f"{r.p:9.4f}")
    star = "" if math.isnan(r.p) else ("**" if r.p < 0.01 else "*" if r.p < 0.05 else "")
    eta = "" if math.isnan(r.partial_eta_squared) else f"{r.partial_eta_squared:7.3f}"
    con = "" if math.isnan(r.contrast) else f"{r.contrast:+.4g} ({r.contrast_label})"
    line = (f"{r.effect:<{width}}  {r.df:>4}  {r.ss:11.4g}  {r.ms:11.4g}  {f:>9}  {p:>9}"
            f"{star:<2}  {eta:>7}  {con}")
    return line.rstrip()


def _f_test(ss: float, df: int, ms_error: float, df_error: int) -> tuple[float, float]:
    from scipy.stats import f as f_dist

    if df_error <= 0 or not ms_error > 0:
        return math.nan, math.nan
    f = (ss / df) / ms_error
    return float(f), float(f_dist.sf(f, df, df_error))


def _grid(cells: Mapping[tuple[object, ...], Sequence[float]], k: int
          ) -> tuple[list[list[object]], np.ndarray]:
    """The levels of each factor (sorted) and the observations as ``Y[cell..., obs]``."""
    if any(len(key) != k for key in cells):
        raise StatsError(f"every cell needs one level for each of the {k} factors")
    levels = [sorted({key[i] for key in cells}, key=str) for i in range(k)]
    missing = [key for key in itertools.product(*levels) if key not in cells]
    if missing:
        raise StatsError(f"unbalanced design: no observations for {', '.join(map(str, missing))}")
    sizes = {len(v) for v in cells.values()}
    if len(sizes) != 1:
        raise StatsError(f"unbalanced design: cells have {sorted(sizes)} observations")
    n = sizes.pop()
    if n < 2:
        raise StatsError("an ANOVA needs at least 2 observations per cell (folds)")
    Y = np.empty([len(lv) for lv in levels] + [n])
    for key, vals in cells.items():
        Y[tuple(levels[i].index(key[i]) for i in range(k))] = np.asarray(vals, dtype=float)
    return levels, Y


def _effect_grid(cell_mean: np.ndarray, subset: tuple[int, ...]) -> np.ndarray:
    """The effect of the factors ``subset`` at each cell, by inclusion-exclusion over the
    marginal means (see the module docstring)."""
    k, shape = cell_mean.ndim, cell_mean.shape
    effect = np.zeros(shape)
    for r in range(len(subset) + 1):
        for t in itertools.combinations(subset, r):
            other = tuple(i for i in range(k) if i not in t)
            marginal = np.broadcast_to(cell_mean.mean(axis=other, keepdims=True), shape)
            effect += (-1) ** (len(subset) - r) * marginal
    return effect


def _contrast(cell_mean: np.ndarray, subset: tuple[int, ...], levels: Sequence[Sequence[object]]
              ) -> tuple[float, str]:
    """The signed contrast of a two-level effect: ``2^|S| / cells * sum(sign * mean)``."""
    if any(len(levels[i]) != 2 for i in subset):
        return math.nan, ""
    sign = np.ones(cell_mean.shape)
    for i in subset:
        shape = [1] * cell_mean.ndim
        shape[i] = 2
        sign = sign * np.array([1.0, -1.0]).reshape(shape)
    value = float((sign * cell_mean).sum() * 2 ** len(subset) / cell_mean.size)
    parts = [f"{levels[i][0]} - {levels[i][1]}" for i in subset]
    return value, parts[0] if len(parts) == 1 else " x ".join(f"({q})" for q in parts)


def factorial_anova(
    cells: Mapping[tuple[object, ...], Sequence[float]], factors: Sequence[str], title: str = ""
) -> AnovaTable:
    """Between-subjects ANOVA of a balanced full factorial design.

    ``cells`` maps each combination of levels (one per factor, in ``factors`` order) to its
    observations; every combination of the levels seen must be present with the same
    number (at least 2) of observations. Interactions are named ``A x B``.
    """
    k = len(factors)
    if k == 0 or not cells:
        raise StatsError("an ANOVA needs at least one factor and one cell")
    levels, Y = _grid(cells, k)
    shape, n = list(Y.shape[:-1]), Y.shape[-1]
    cell_mean = Y.mean(axis=-1)
    ss_error = float(((Y - cell_mean[..., None]) ** 2).sum())
    df_error = int(np.prod(shape)) * (n - 1)
    ms_error = ss_error / df_error
    ss_total = float(((Y - Y.mean()) ** 2).sum())
    rows = []
    for size in range(1, k + 1):
        for subset in itertools.combinations(range(k), size):
            ss = float(n * (_effect_grid(cell_mean, subset) ** 2).sum())
            df = int(np.prod([shape[i] - 1 for i in subset]))
            f, p = _f_test(ss, df, ms_error, df_error)
            contrast, label = _contrast(cell_mean, subset, levels)
            rows.append(AnovaRow(" x ".join(factors[i] for i in subset), df, ss, ss / df, f, p,
                                 _eta(ss, ss_error), contrast, label))
    rows.append(AnovaRow("Error", df_error, ss_error, ms_error))
    rows.append(AnovaRow("Total", int(np.prod(shape)) * n - 1, ss_total, ss_total / (Y.size - 1)))
    means = tuple(
        (tuple(str(levels[i][j]) for i, j in enumerate(idx)), float(cell_mean[idx]))
        for idx in itertools.product(*map(range, shape))
    )
    return AnovaTable(title, tuple(rows), means, tuple(factors))


def _eta(ss: float, ss_error: float) -> float:
    return ss / (ss + ss_error) if ss + ss_error > 0 else math.nan


def one_way_anova(
    groups: Mapping[str, Sequence[float]], factor: str = "Group", title: str = ""
) -> AnovaTable:
    """One-way between-subjects ANOVA (groups may differ in size; each needs one value,
    and at least one group two)."""
    if len(groups) < 2:
        raise StatsError("a one-way ANOVA needs at least two groups")
    ys = {g: np.asarray(v, dtype=float) for g, v in groups.items()}
    if any(len(v) == 0 for v in ys.values()):
        raise StatsError("every group needs at least one observation")
    allv = np.concatenate(list(ys.values()))
    grand = allv.mean()
    ss_between = float(sum(len(v) * (v.mean() - grand) ** 2 for v in ys.values()))
    ss_error = float(sum(((v - v.mean()) ** 2).sum() for v in ys.values()))
    df_b, df_e = len(ys) - 1, len(allv) - len(ys)
    if df_e < 1:
        raise StatsError("a one-way ANOVA needs more observations than groups")
    ms_e = ss_error / df_e
    f, p = _f_test(ss_between, df_b, ms_e, df_e)
    ss_total = float(((allv - grand) ** 2).sum())
    contrast, label = math.nan, ""
    if len(ys) == 2:
        (g0, v0), (g1, v1) = ys.items()
        contrast, label = float(v0.mean() - v1.mean()), f"{g0} - {g1}"
    return AnovaTable(
        title,
        (
            AnovaRow(factor, df_b, ss_between, ss_between / df_b, f, p,
                     _eta(ss_between, ss_error), contrast, label),
            AnovaRow("Error", df_e, ss_error, ms_e),
            AnovaRow("Total", len(allv) - 1, ss_total, ss_total / (len(allv) - 1)),
        ),
        tuple(((g,), float(v.mean())) for g, v in ys.items()),
        (factor,),
    )


def _levels(name: str) -> tuple[str, str, str]:
    from tutoring.conditions import Condition

    c = Condition.parse(name)
    return (
        c.initiative,
        "+UC" if c.uncertainty else "-UC",
        "+CD" if c.context_dependent else "-CD",
    )


def condition_anova(performance: Mapping[str, Sequence[float]]) -> AnovaTable:
    """The paper's 2x2x2 between-subjects ANOVA of overall performance: ``performance``
    maps each of the eight condition names (``L+UC+CD``...) to its folds' values; other
    arms (the adaptive one) are ignored."""
    from tutoring.conditions import CONDITIONS

    names = [c.name for c in CONDITIONS]
    absent = [n for n in names if n not in performance]
    if absent:
        raise StatsError(
            f"the factorial ANOVA needs all eight conditions; missing {', '.join(absent)}"
        )
    cells = {_levels(n): performance[n] for n in names}
    return factorial_anova(
        cells,
        FACTORS,
        "Between-subjects ANOVA of overall performance (Initiative x "
        "Uncertainty x Context-Dependency)",
    )


def threshold_anova(constant: Sequence[float], adaptive: Sequence[float]) -> AnovaTable:
    """One-way ANOVA of overall performance: constant vs adaptive confidence threshold."""
    return one_way_anova(
        {"constant": constant, "adaptive": adaptive},
        "Confidence Threshold",
        "One-way ANOVA of overall performance, L+UC+CD: constant vs adaptive threshold",
    )


def effect_order(table: AnovaTable) -> tuple[str, ...]:
    """The table's effects from the largest partial eta squared to the smallest."""
    rows = [r for r in table.effects if not math.isnan(r.partial_eta_squared)]
    return tuple(r.effect for r in sorted(rows, key=lambda r: -r.partial_eta_squared))


def paper_comparison(table: AnovaTable) -> str:
    """The paper's four reported effects beside the study's: F, p and partial eta squared,
    and the order of their effect sizes in each.

    >>> rows = tuple(AnovaRow(e, 1, 1.0, 1.0, f, 0.0, f / (f + 152))
    ...              for e, f in PAPER_F.items())
    >>> print(paper_comparison(AnovaTable("t", rows)).splitlines()[-1])
    order of effect sizes: paper I > U > I x U > CD; here I > U > I x U > CD
    """
    short = {"Initiative": "I", "Uncertainty": "U", "Context-Dependency": "CD",
             "Initiative x Uncertainty": "I x U"}
    head = (f"{'effect':<26} {'paper F':>9} {'eta_p^2':>8}   {'F here':>10} {'p here':>9} "
            f"{'eta_p^2':>8}")
    lines = [head]
    for effect, f in PAPER_F.items():
        r = table.row(effect)
        lines.append(f"{effect:<26} {f:9.2f} {PAPER_PARTIAL_ETA_SQUARED[effect]:8.3f}   "
                     f"{r.f:10.2f} {r.p:9.2g} {r.partial_eta_squared:8.3f}")
    ours = [e for e in effect_order(table) if e in PAPER_F]
    paper = sorted(PAPER_F, key=lambda e: -PAPER_PARTIAL_ETA_SQUARED[e])
    lines.append("order of effect sizes: paper " + " > ".join(short[e] for e in paper)
                 + "; here " + " > ".join(short[e] for e in ours))
    return "\n".join(lines)


@attrs.frozen
class Analysis:
    """The study's tests: the 2x2x2 ANOVA and the constant-vs-adaptive comparison, each
    absent (``None``) when the result lacks what it needs (``notes`` says why)."""

    factorial: AnovaTable | None
    threshold: AnovaTable | None
    notes: tuple[str, ...] = ()

    def render(self) -> str:
        parts = [t.render() for t in (self.factorial, self.threshold) if t is not None]
        parts.extend(f"note: {n}" for n in self.notes)
        return "\n\n".join(parts)

    def to_json(self) -> dict[str, object]:
        return {
            "factorial": None if self.factorial is None else self.factorial.to_json(),
            "threshold": None if self.threshold is None else self.threshold.to_json(),
            "notes": list(self.notes),
        }


ADAPTIVE_ARM = "L+UC(adaptive)+CD"


def analyse(result: object) -> Analysis:
    """The ANOVAs a :class:`tutoring.experiment.StudyResult` supports: the factorial one
    over the eight conditions' folds (all eight with the same number, at least 2, of
    folds), and constant vs adaptive threshold (``L+UC+CD`` and ``L+UC(adaptive)+CD``)."""
    names: tuple[str, ...] = result.arm_names  # type: ignore[attr-defined]
    perf = {a: list(result.performance(a)) for a in names}  # type: ignore[attr-defined]
    notes: list[str] = []
    factorial = threshold = None
    try:
        factorial = condition_anova(perf)
    except StatsError as exc:
        notes.append(f"no factorial ANOVA: {exc}")
    if ADAPTIVE_ARM in perf and "L+UC+CD" in perf:
        try:
            threshold = threshold_anova(perf["L+UC+CD"], perf[ADAPTIVE_ARM])
        except StatsError as exc:
            notes.append(f"no constant-vs-adaptive ANOVA: {exc}")
    return Analysis(factorial, threshold, tuple(notes))
