"""The tidy files beside results.json: their rows and columns, written atomically."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.tutoring.fakes import FAKE, FakeCosts, synthetic
from tutoring.conditions import CONDITIONS, Condition
from tutoring.experiment import arms_for, run_study
from tutoring.outputs import (
    ANOVA_COLUMNS,
    STEPS_COLUMNS,
    SUMMARY_COLUMNS,
    anova_rows,
    dialogues_text,
    step_rows,
    threshold_experiment,
    write_outputs,
)
from tutoring.results import Curve, FoldResult, StudyResult, Transcript

DATA = synthetic()


def study(arms: Any, folds: int = 2) -> StudyResult:
    return run_study(arms, DATA, folds=folds, n_train=40, step=10, costs=FakeCosts(),
                     agents=FAKE, n_jobs=1)


def read(path: Path) -> list[dict[str, str]]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_steps_have_one_row_per_arm_fold_and_step() -> None:
    r = study([Condition.parse("L+UC+CD"), Condition.parse("T-UC-CD")])
    rows = step_rows(r)
    assert len(rows) == 2 * 2 * 5 and len(rows[0]) == len(STEPS_COLUMNS)
    first = dict(zip(STEPS_COLUMNS, rows[0], strict=True))
    assert first["condition"] == "L+UC+CD" and first["initiative"] == "learner"
    assert (first["uncertainty"], first["context"]) == ("+UC", "+CD")
    assert first["threshold_policy"] == "constant 0.9"
    assert (first["step"], first["instances"], first["accuracy"], first["cost"]) == (0, 0, 0, 0)
    last = dict(zip(STEPS_COLUMNS, rows[9], strict=True))
    c = r.curves("L+UC+CD")[1]
    assert (last["fold"], last["instances"], last["cost"]) == (1, 40, c.total_cost)


def test_the_full_design_gives_anova_rows_with_effect_sizes(tmp_path: Path) -> None:
    files, analysis, _ = write_outputs(study(CONDITIONS), tmp_path, figures=False)
    names = {p.name for p in files}
    assert {"results.json", "steps.csv", "summary.csv", "anova.csv", "anova.txt",
            "dialogues.txt"} <= names
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    rows = read(tmp_path / "anova.csv")
    assert list(rows[0]) == list(ANOVA_COLUMNS)
    effects = [r for r in rows if r["effect"] not in ("Error", "Total")]
    assert len(effects) == 7  # three main effects, four interactions
    table = analysis.factorial
    assert table is not None
    error = table.row("Error").ss
    for r in effects:
        ss = float(r["ss"])
        assert float(r["partial_eta_squared"]) == pytest.approx(ss / (ss + error))
        assert float(r["F"]) == pytest.approx(table.row(r["effect"]).f)
    summary = read(tmp_path / "summary.csv")
    assert [s["condition"] for s in summary] == [c.name for c in CONDITIONS]
    assert list(summary[0]) == list(SUMMARY_COLUMNS)


def test_the_threshold_experiment_has_a_one_way_anova() -> None:
    r = study(arms_for(["L+UC+CD"], positives=(0.6, 0.9, 0.99)), folds=3)
    (t,) = threshold_experiment(r)
    assert t.rows[0].effect == "Positive threshold" and t.rows[0].df == 2
    assert "0.6, 0.9, 0.99" in t.title
    assert anova_rows([t])[0][:3] == [t.title, "Positive threshold", 2]


def test_dialogues_show_turns_acts_and_costs() -> None:
    c = Curve((0, 2), (0.0, 0.5), (0.0, 3.0), (0.9, 0.9), (0, 2))
    turns = [("L", "what colour is this ?", ("ask(colour)",), 2.0),
             ("T", "red", ("info(colour=red)",), 2.0)]
    f = FoldResult("L+UC+CD", 0, 1, c, transcripts=(Transcript(0, turns, 4.0),
                                                      Transcript(1, [], 0.0)))
    r = study([Condition.parse("L+UC+CD")], folds=1)
    r = StudyResult(r.settings, r.arms, (f,))
    text = dialogues_text(r)
    assert "== L+UC+CD, fold 0, dialogue 1 of 40: tutoring cost 4" in text
    assert "L: what colour is this ?  [ask(colour)]  cost 2" in text
    assert "T: red" in text and "[info(colour=red)]" in text
    assert "no words" in text  # a dialogue of no turns


def test_figures_are_written(tmp_path: Path) -> None:
    files, _, _ = write_outputs(study([Condition.parse("L+UC+CD")]), tmp_path)
    png = tmp_path / "fig6.png"
    assert png in files and png.read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "fig6.pdf").read_bytes()[:4] == b"%PDF"
    assert np.isfinite(float(read(tmp_path / "steps.csv")[-1]["accuracy"]))
