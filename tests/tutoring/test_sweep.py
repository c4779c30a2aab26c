"""Sweeps: the grid, its points' studies run together, resumable, equal to single studies."""

from __future__ import annotations

from pathlib import Path

import pytest

from tutoring.conditions import Thresholds
from tutoring.configure import agents_for, data_for
from tutoring.experiment import arms_for, run_study
from tutoring.results import ExperimentError
from tutoring.settings import StudyConfig
from tutoring.sweep import Grid, run_sweep, sweep_rows, write_sweep

BASE = StudyConfig(n_train=10, step=5)


def test_grid_points_are_the_product_first_axis_slowest() -> None:
    g = Grid.parse(["seed=0,1", "positive=0.8,0.9,0.95"])
    points = g.points()
    assert len(points) == 6 and points[1] == (("seed", "0"), ("positive", "0.9"))
    configs = g.configs(BASE)
    assert [c.seed for c in configs] == [0, 0, 0, 1, 1, 1]
    assert configs[2].positive == 0.95


@pytest.mark.parametrize("items, message", [
    (["colour=red,blue"], "unknown setting 'colour'"),
    (["eta0"], "is not NAME=V1,V2"),
    (["eta0="], "has no values"),
    (["eta0=1,1"], "repeats a value"),
    (["eta0=1,2", "eta0=3,4"], "swept twice"),
])
def test_bad_grids_are_rejected(items: list[str], message: str) -> None:
    with pytest.raises(ExperimentError, match=message):
        Grid.parse(items)


def test_a_bad_value_fails_before_any_fold() -> None:
    with pytest.raises(ExperimentError, match="setting eta0: 'fast'"):
        Grid.parse(["eta0=1,fast"]).configs(BASE)


def test_sweep_points_equal_single_studies_and_resume(tmp_path: Path) -> None:
    grid = Grid.parse(["eta0=0.5,2", "negatives=dialogue,category"])
    journal = tmp_path / "folds.jsonl"
    conditions = ["L+UC+CD"]
    sweep = run_sweep(grid, BASE, conditions, folds=2, journal=journal)
    assert len(sweep.results) == 4
    c = sweep.configs[3]
    alone = run_study(arms_for(conditions), data_for(c), folds=2, n_train=10, step=5,
                      agents=agents_for(c), classifiers=c.classifiers,
                      thresholds=Thresholds(c.base), n_jobs=1)
    assert sweep.results[3] == alone
    assert sweep.results[0] != sweep.results[3]
    calls: list[int] = []
    again = run_sweep(grid, BASE, conditions, folds=2, journal=journal,
                      progress=lambda f, d, t: calls.append(d))
    assert calls == [] and again == sweep
    rows = sweep_rows(sweep)
    assert len(rows) == 4 and rows[3][:3] == ["2", "category", "L+UC+CD"]
    files = write_sweep(sweep, tmp_path)
    head = (tmp_path / "sweep.csv").read_text().splitlines()[0]
    assert head == ("eta0,negatives,condition,folds,accuracy,accuracy_sd,cost,cost_sd,"
                    "performance,performance_sd")
    assert files[1].name == "sweep.json"


def test_a_positive_threshold_sweep_keeps_condition_names() -> None:
    sweep = run_sweep(Grid.parse(["positive=0.7,0.9"]), BASE, ["L+UC+CD"], folds=1)
    assert [r.arm_names for r in sweep.results] == [("L+UC+CD",), ("L+UC+CD",)]
    assert [r.arms[0].threshold for r in sweep.results] == ["0.7", "0.9"]
