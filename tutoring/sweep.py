"""Parameter sweeps: a grid of study settings, every point a study, all their folds run
together on one executor and journaled in one journal, and ``sweep.csv``.

A :class:`Grid` is a list of axes, each a setting of :data:`tutoring.settings.SETTINGS`
with its values (``eta0=0.5,1,2``); its points are the Cartesian product, the first axis
varying slowest. Each point is the base :class:`~tutoring.settings.StudyConfig` with the
point's settings; its arms are the conditions asked for, with the point's positive
threshold. Rerunning a sweep resumes it (the journal keys every point's settings), and a
point's results are those of ``dsttr experiment`` with the same settings.

``sweep.csv`` has one row per grid point and arm: the point's settings (one column per
axis), then ``condition``, ``folds``, ``accuracy``, ``accuracy_sd``, ``cost``,
``cost_sd``, ``performance``, ``performance_sd``.

>>> g = Grid.parse(["eta0=0.5,1", "negatives=dialogue,category"])
>>> [dict(p) for p in g.points()][:2]
[{'eta0': '0.5', 'negatives': 'dialogue'}, {'eta0': '0.5', 'negatives': 'category'}]
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import attrs

from tutoring.atomic import write_text_atomic
from tutoring.configure import plan_for
from tutoring.experiment import Progress, arms_for, run_plans
from tutoring.outputs import write_csv
from tutoring.parallel import Executor
from tutoring.results import ExperimentError, StudyResult
from tutoring.settings import SETTINGS, StudyConfig

__all__ = ["Grid", "SweepResult", "run_sweep", "sweep_rows"]

Point = tuple[tuple[str, str], ...]
RESULT_COLUMNS = ("condition", "folds", "accuracy", "accuracy_sd", "cost", "cost_sd",
                  "performance", "performance_sd")


@attrs.frozen
class Grid:
    """Axes of a sweep: ``(setting, values)`` pairs, values as given (text)."""

    axes: tuple[tuple[str, tuple[str, ...]], ...]

    def __attrs_post_init__(self) -> None:
        names = [n for n, _ in self.axes]
        for name, values in self.axes:
            if name not in SETTINGS:
                raise ExperimentError(f"unknown setting {name!r}; the settings are "
                                      f"{', '.join(SETTINGS)}", setting="set")
            if not values:
                raise ExperimentError(f"setting {name} has no values", setting="set")
            if len(set(values)) != len(values):
                raise ExperimentError(f"setting {name} repeats a value", setting="set")
        if len(set(names)) != len(names):
            raise ExperimentError("a setting is swept twice: " + ", ".join(names),
                                  setting="set")

    @classmethod
    def parse(cls, items: Sequence[str]) -> Grid:
        """From ``NAME=V1,V2`` texts."""
        axes = []
        for item in items:
            name, sep, values = item.partition("=")
            if not sep or not name.strip():
                raise ExperimentError(f"{item!r} is not NAME=V1,V2,...", setting="set")
            axes.append((name.strip(), tuple(v.strip() for v in values.split(",") if v.strip())))
        return cls(tuple(axes))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(n for n, _ in self.axes)

    def points(self) -> list[Point]:
        """Every point of the grid, the first axis varying slowest."""
        return [tuple(zip(self.names, values, strict=True))
                for values in itertools.product(*(v for _, v in self.axes))]

    def configs(self, base: StudyConfig) -> list[StudyConfig]:
        """``base`` with each point's settings (checked: a bad value fails before any
        fold runs)."""
        out = []
        for point in self.points():
            c = base
            for name, value in point:
                c = c.with_setting(name, value)
            out.append(c)
        return out


@attrs.frozen
class SweepResult:
    """Every grid point with its configuration and its study result."""

    grid: Grid
    points: tuple[Point, ...]
    configs: tuple[StudyConfig, ...] = attrs.field(eq=False)
    results: tuple[StudyResult, ...]


def run_sweep(grid: Grid, base: StudyConfig, conditions: Sequence[str], *, folds: int,
              adaptive: Any = None, runner: Executor | None = None,
              journal: Path | str | None = None, progress: Progress | None = None,
              notice: Callable[[str], None] | None = None, n_jobs: int = -1) -> SweepResult:
    """Run the study of ``conditions`` (names; plus the adaptive arm with an ``adaptive``
    policy) at every point of ``grid`` over ``base``, ``folds`` folds each."""
    configs = grid.configs(base)
    plans = [plan_for(c, arms_for(conditions, adaptive, positives=(c.positive,)), folds=folds,
                      journal=journal, n_jobs=n_jobs) for c in configs]
    damaged = max((p.damaged for p in plans), default=0)
    if damaged and notice is not None:
        notice(f"{journal}: {damaged} line{'s' if damaged != 1 else ''} cut short or "
               "damaged; their folds run again")
    results = run_plans(plans, runner=runner, journal=journal, progress=progress)
    return SweepResult(grid, tuple(grid.points()), tuple(configs), tuple(results))


def sweep_rows(sweep: SweepResult) -> list[list[Any]]:
    """The rows of ``sweep.csv``: one per grid point and arm."""
    rows = []
    for point, result in zip(sweep.points, sweep.results, strict=True):
        for r in result.summary():
            rows.append([v for _, v in point] + [r["arm"]] + [r[k] for k in RESULT_COLUMNS[1:]])
    return rows


def write_sweep(sweep: SweepResult, out: Path | str) -> list[Path]:
    """Write ``sweep.csv`` and ``sweep.json`` (the grid, and every point's settings and
    summary) into ``out``."""
    out = Path(out)
    csv_path = write_csv(out / "sweep.csv", [*sweep.grid.names, *RESULT_COLUMNS],
                         sweep_rows(sweep))
    doc = {
        "format": "dsttr-sweep/1",
        "grid": [[n, list(v)] for n, v in sweep.grid.axes],
        "points": [{"settings": dict(p), "study": attrs.asdict(r.settings),
                    "summary": r.summary()}
                   for p, r in zip(sweep.points, sweep.results, strict=True)],
    }
    return [csv_path, write_text_atomic(out / "sweep.json", json.dumps(doc, indent=1) + "\n")]
