"""``dsttr sweep``: a grid of study settings, argument parsing and printing only.

``dsttr sweep --set NAME=V1,V2 [--set ...] --out DIR`` runs the study at every point of
the grid (:mod:`tutoring.sweep`) and writes ``sweep.csv`` and ``sweep.json`` into
``--out``, with ``folds.jsonl``, the journal a rerun resumes from. The folds run in local
processes (``--jobs``) or on a Dask cluster (``--scheduler``, ``--dask-local``). Exit
codes: 0 done; 1 input rejected (one line on stderr); 2 usage. (Imports are inside the
functions, so that ``dsttr --help`` stays fast.)
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from tutoring.experiment_cli import (
    FLAGS,
    FULL,
    add_cluster_options,
    add_study_options,
    check_out,
    errors,
    fail,
    progress_bar,
    runner_for,
    study_config,
    warn,
)


def register(subparsers: Any) -> None:
    """Add the ``sweep`` command to the ``dsttr`` parser."""
    sw = subparsers.add_parser(
        "sweep",
        help="a grid of study settings: one study per point, sweep.csv",
        description="Run the tutoring study at every point of a grid of settings "
        "(--set NAME=V1,V2, repeatable: the grid is their product) and write sweep.csv and "
        "sweep.json into --out; finished folds are kept in --out/folds.jsonl, so rerunning "
        "resumes. A setting swept here is any of: seed, train, step, base, positive, "
        "learner, tutor, images, grammar, and the classifier settings (eta0, alpha, "
        "negatives, class_weighting, learning_rate, average, engine).",
    )
    sw.add_argument("--conditions", default="all",
                    help="'all' or a comma-separated list (default all); "
                    "L+UC(adaptive)+CD needs --policy")
    sw.add_argument("--folds", type=int, default=20, help="folds per condition (default 20)")
    add_study_options(sw)
    add_cluster_options(sw)
    sw.add_argument("--policy", default=None, metavar="POLICY.json",
                    help="a trained adaptive threshold: adds L+UC(adaptive)+CD")
    sw.add_argument("--out", required=True, help="output folder")
    sw.add_argument("--json", action="store_true", help="print one JSON object")
    sw.set_defaults(func=_sweep)


def _split(args: argparse.Namespace) -> tuple[list[str], list[str]]:
    """The ``--set`` items: swept ones (several values) and fixed ones (one value)."""
    swept: list[str] = []
    fixed: list[str] = []
    for item in args.settings:
        values = item.partition("=")[2]
        (swept if "," in values else fixed).append(item)
    return swept, fixed


def _sweep(args: argparse.Namespace) -> int:
    try:
        sweep, files = _run(args)
    except errors() as exc:
        swept = getattr(args, "swept_names", ())
        return fail(exc, {**FLAGS, **{n: f"--set {n}=..." for n in swept}})
    from tutoring.sweep import sweep_rows

    rows = sweep_rows(sweep)
    if args.json:
        print(json.dumps({"grid": [[n, list(v)] for n, v in sweep.grid.axes],
                          "rows": rows, "files": [str(f) for f in files]}))
        return 0
    head = [*sweep.grid.names, "condition", "folds", "accuracy", "cost", "performance"]
    widths = [max(len(h), 10) for h in head]
    print("  ".join(f"{h:>{w}}" for h, w in zip(head, widths, strict=True)))
    n = len(sweep.grid.names)
    for r in rows:
        cells = [*r[:n + 2], f"{r[n + 2]:.3f}\u00b1{r[n + 3]:.3f}",
                 f"{r[n + 4]:.1f}\u00b1{r[n + 5]:.1f}", f"{r[n + 6]:.3e}"]
        print("  ".join(f"{c!s:>{w}}" for c, w in zip(cells, widths, strict=True)))
    print()
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


def _run(args: argparse.Namespace) -> tuple[Any, list[Path]]:
    from tutoring.experiment import conditions_from, policy_mismatch
    from tutoring.policy import AdaptiveThreshold
    from tutoring.results import ExperimentError
    from tutoring.sweep import Grid, run_sweep, write_sweep

    swept, fixed = _split(args)
    if not swept:
        raise ExperimentError("nothing to sweep: give a setting with several values, "
                              "NAME=V1,V2", setting="set")
    args.swept_names = [item.partition("=")[0].strip() for item in swept]
    grid = Grid.parse(swept)
    args.settings = fixed
    base = study_config(args, FULL)
    grid.configs(base)  # every point checked before any work
    adaptive = AdaptiveThreshold.load(args.policy) if args.policy else None
    if args.policy:
        warning = policy_mismatch(args.policy, base.classifiers)
        if warning is not None:
            warn(warning)
    names, with_adaptive = conditions_from(args.conditions, adaptive)
    out = Path(args.out)
    check_out(out)
    runner = runner_for(args)
    try:
        sweep = run_sweep(grid, base, names, folds=args.folds,
                          adaptive=adaptive if with_adaptive else None, runner=runner,
                          journal=out / "folds.jsonl", progress=progress_bar(args.json),
                          notice=warn, n_jobs=args.jobs)
    finally:
        close = getattr(runner, "close", None)
        if close is not None:
            close()
    return sweep, [*write_sweep(sweep, out), out / "folds.jsonl"]
