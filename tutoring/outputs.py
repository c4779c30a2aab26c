"""A study's files beside ``results.json``: tidy tables, the ANOVAs, sampled dialogues
and Fig. 6, each written atomically (a reader or a crash never sees half a file).

- ``steps.csv``: one row per arm, fold and learning step (step 0 is the starting point);
- ``summary.csv``: one row per arm, the mean and sd over folds;
- ``anova.csv``: one row per effect of every ANOVA the result supports (the 2x2x2 one,
  constant vs adaptive threshold, and one per condition run at several positive
  thresholds);
- ``anova.txt``: the same tables as text;
- ``dialogues.txt``: the sampled dialogues of fold 0 of every arm, turn by turn with the
  acts and the tutor's cost;
- ``fig6.png`` / ``fig6.pdf``.

The columns are listed in :data:`STEPS_COLUMNS`, :data:`SUMMARY_COLUMNS` and
:data:`ANOVA_COLUMNS` and explained in the README.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from tutoring.atomic import atomic_path, write_text_atomic
from tutoring.conditions import Condition
from tutoring.figures import figure6
from tutoring.results import ArmInfo, StudyResult
from tutoring.stats import Analysis, AnovaTable, StatsError, analyse, one_way_anova

__all__ = [
    "ANOVA_COLUMNS",
    "STEPS_COLUMNS",
    "SUMMARY_COLUMNS",
    "anova_rows",
    "dialogues_text",
    "step_rows",
    "study_analysis",
    "summary_rows",
    "threshold_experiment",
    "write_csv",
    "write_figures",
    "write_outputs",
]

ARM_COLUMNS = ("condition", "initiative", "uncertainty", "context", "threshold_policy")
STEPS_COLUMNS = (*ARM_COLUMNS, "fold", "step", "instances", "accuracy", "cost", "threshold",
                 "updates")
SUMMARY_COLUMNS = (*ARM_COLUMNS, "folds", "accuracy", "accuracy_sd", "cost", "cost_sd",
                   "performance", "performance_sd")
ANOVA_COLUMNS = ("test", "effect", "df", "ss", "ms", "F", "p", "partial_eta_squared",
                 "contrast", "contrast_label")


def _arm_cells(arm: ArmInfo) -> list[Any]:
    c = Condition.parse(arm.condition)
    policy = "adaptive" if arm.threshold == "adaptive" else f"constant {arm.threshold}"
    return [arm.name, c.initiative, "+UC" if c.uncertainty else "-UC",
            "+CD" if c.context_dependent else "-CD", policy]


def step_rows(result: StudyResult) -> list[list[Any]]:
    """The rows of ``steps.csv`` (:data:`STEPS_COLUMNS`)."""
    rows = []
    for arm in result.arms:
        cells = _arm_cells(arm)
        for f in result.fold_results(arm.name):
            c = f.curve
            for k in range(len(c.seen)):
                rows.append([*cells, f.fold, k, c.seen[k], c.accuracy[k], c.cost[k],
                             c.threshold[k], c.updates[k]])
    return rows


def summary_rows(result: StudyResult) -> list[list[Any]]:
    """The rows of ``summary.csv`` (:data:`SUMMARY_COLUMNS`)."""
    by_name = {a.name: a for a in result.arms}
    return [[*_arm_cells(by_name[r["arm"]]), *(r[k] for k in SUMMARY_COLUMNS[5:])]
            for r in result.summary()]


def threshold_experiment(result: StudyResult) -> list[AnovaTable]:
    """For every condition run with several constant positive thresholds: the one-way
    ANOVA of overall performance over the thresholds (the paper's auxiliary experiment
    that chose 0.9)."""
    by_condition: dict[str, dict[str, list[float]]] = {}
    for arm in result.arms:
        if arm.threshold not in ("", "adaptive"):
            perf = list(result.performance(arm.name))
            if perf:
                by_condition.setdefault(arm.condition, {})[arm.threshold] = perf
    tables = []
    for condition, groups in by_condition.items():
        if len(groups) < 2:
            continue
        try:
            tables.append(one_way_anova(
                groups, "Positive threshold",
                f"One-way ANOVA of overall performance, {condition}: positive thresholds "
                + ", ".join(groups)))
        except StatsError:
            continue
    return tables


def study_analysis(result: StudyResult) -> tuple[Analysis, list[AnovaTable]]:
    """The ANOVAs of :func:`tutoring.stats.analyse` and of :func:`threshold_experiment`."""
    return analyse(result), threshold_experiment(result)


def _partial_eta(row: Any, error_ss: float) -> float:
    given = getattr(row, "partial_eta_squared", None)
    if given is not None:
        return float(given)
    denom = row.ss + error_ss
    return row.ss / denom if denom > 0 else math.nan


def _num(x: float) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else repr(float(x))


def anova_rows(tables: Iterable[AnovaTable]) -> list[list[Any]]:
    """The rows of ``anova.csv`` (:data:`ANOVA_COLUMNS`): every effect, Error and Total
    line of every table; partial eta squared ``SS_effect / (SS_effect + SS_error)`` on
    the effect lines, and the signed contrast where the table gives one (a factor of
    two levels: the difference of the level means, named by ``contrast_label``)."""
    rows = []
    for t in tables:
        errors = [r.ss for r in t.rows if r.effect == "Error"]
        error_ss = errors[0] if errors else math.nan
        for r in t.rows:
            eta = _partial_eta(r, error_ss) if r.effect not in ("Error", "Total") else math.nan
            rows.append([t.title, r.effect, r.df, _num(r.ss), _num(r.ms), _num(r.f),
                         _num(r.p), _num(eta), _num(getattr(r, "contrast", math.nan)),
                         getattr(r, "contrast_label", "")])
    return rows


def write_csv(path: Path | str, columns: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    """Write a CSV file atomically: a header, then the rows."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    w.writerows(rows)
    return write_text_atomic(path, buf.getvalue())


def dialogues_text(result: StudyResult) -> str:
    """The sampled dialogues of every arm (fold 0), with each turn's acts and cost."""
    out: list[str] = []
    n = result.settings.n_train
    for arm in result.arm_names:
        for f in result.fold_results(arm)[:1]:
            for t in f.transcripts:
                out.append(f"== {arm}, fold {f.fold}, dialogue {t.index + 1} of {n}: "
                           f"tutoring cost {t.cost:g}")
                if not t.turns:
                    out.append("   (no words: the learner needed nothing from the tutor)")
                width = max([len(text) for _, text, _, _ in t.turns] + [0])
                for speaker, text, acts, cost in t.turns:
                    out.append(f"   {speaker}: {text:<{width}}  [{', '.join(acts)}]  "
                               f"cost {cost:g}")
                out.append("")
    return "\n".join(out) + ("\n" if out else "")


def write_figures(result: StudyResult, out: Path | str, *, stem: str = "fig6",
                  formats: Sequence[str] = ("png", "pdf")) -> list[Path]:
    """Fig. 6 (:func:`tutoring.figures.figure6`) as ``out/<stem>.<format>``, each file
    written atomically."""
    fig = figure6(result)
    paths = []
    for fmt in formats:
        p = Path(out) / f"{stem}.{fmt}"
        with atomic_path(p) as tmp:
            fig.savefig(tmp, dpi=120, format=fmt)
        paths.append(p)
    return paths


def write_outputs(result: StudyResult, out: Path | str, *, figures: bool = True
                  ) -> tuple[list[Path], Analysis, list[AnovaTable]]:
    """Write ``results.json`` and every file of the module docstring into ``out``; the
    paths written and the analyses."""
    out = Path(out)
    analysis, thresholds = study_analysis(result)
    tables = [t for t in (analysis.factorial, analysis.threshold) if t is not None] + thresholds
    text = "\n\n".join([analysis.render(), *(t.render() for t in thresholds)]).strip()
    files = [
        result.save(out / "results.json"),
        write_csv(out / "steps.csv", STEPS_COLUMNS, step_rows(result)),
        write_csv(out / "summary.csv", SUMMARY_COLUMNS, summary_rows(result)),
        write_csv(out / "anova.csv", ANOVA_COLUMNS, anova_rows(tables)),
        write_text_atomic(out / "anova.txt", text + "\n"),
        write_text_atomic(out / "dialogues.txt", dialogues_text(result)),
    ]
    if figures:
        files.extend(write_figures(result, out))
    return files, analysis, thresholds
