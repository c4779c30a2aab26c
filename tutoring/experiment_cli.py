"""``dsttr experiment`` and ``dsttr train-policy``: argument parsing and printing only.

``dsttr experiment`` runs the study (:func:`tutoring.experiment.run_study`) and writes into
``--out``: ``results.json`` (every fold's curve, the settings, the versions), ``folds.jsonl``
(the journal a rerun resumes from), ``anova.txt`` and ``fig6.png``/``fig6.pdf``; it prints
the summary table and the ANOVAs. ``dsttr train-policy`` trains the adaptive threshold
(:func:`tutoring.experiment.train_adaptive`) and saves it; ``dsttr experiment --policy
FILE`` adds the ``L+UC(adaptive)+CD`` arm. ``--eta0 RATE`` on both sets the classifiers'
learning rate (the policy file records it; ``--policy`` warns on stderr when a policy was
trained with another). Exit codes: 0 done; 1 input rejected (one line on stderr); 2 usage.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

QUICK = {"folds": 2, "train": 50, "step": 10}
FULL = {"folds": 20, "train": 500, "step": 10}


def _add_eta0(parser: Any) -> None:
    # default None: grounding's DEFAULT_SETTINGS.eta0, resolved when the command runs (so
    # that `dsttr --help` need not import numpy).
    parser.add_argument(
        "--eta0",
        type=float,
        default=None,
        metavar="RATE",
        help="the classifiers' constant learning rate, > 0 (default: grounding's "
        "DEFAULT_SETTINGS.eta0)",
    )


def register(subparsers: Any) -> None:
    """Add the ``experiment`` and ``train-policy`` commands to the ``dsttr`` parser."""
    ex = subparsers.add_parser(
        "experiment",
        help="the 2x2x2 tutoring study: learning curves, ANOVA, Fig. 6",
        description="Run the tutoring study (paper: Yu, Eshghi & Lemon 2016) and write "
        "results.json, anova.txt and fig6.png/.pdf into --out. Finished folds are "
        "kept in --out/folds.jsonl; rerunning the same command resumes.",
    )
    ex.add_argument(
        "--conditions",
        default="all",
        help="'all' or a comma-separated list such as L+UC+CD,T-UC-CD (default all)",
    )
    ex.add_argument(
        "--folds", type=int, default=None, help="folds per condition (default 20; --quick 2)"
    )
    ex.add_argument(
        "--train",
        type=int,
        default=None,
        help="training images per fold, the rest are tested (default 500; --quick 50)",
    )
    ex.add_argument(
        "--step", type=int, default=None, help="dialogues per learning step (default 10)"
    )
    ex.add_argument("--jobs", type=int, default=-1, help="worker processes (default: all cores)")
    ex.add_argument("--seed", type=int, default=0, help="study seed (default 0)")
    ex.add_argument("--out", default="experiment", help="output folder (default ./experiment)")
    ex.add_argument(
        "--policy",
        default=None,
        metavar="POLICY.json",
        help="a trained adaptive threshold (dsttr train-policy): adds L+UC(adaptive)+CD",
    )
    ex.add_argument(
        "--quick",
        action="store_true",
        help="a small study: 2 folds of 50 training images (explicit options win)",
    )
    _add_eta0(ex)
    ex.add_argument("--no-figures", action="store_true", help="do not draw Fig. 6")
    ex.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    ex.set_defaults(func=_experiment)

    tp = subparsers.add_parser(
        "train-policy",
        help="train the adaptive confidence threshold (SARSA) on L+UC+CD",
        description="Train the adaptive positive-threshold policy by SARSA, one episode being "
        "one fold of L+UC+CD; the greedy policy is saved to --out (also every "
        "10 episodes while training).",
    )
    tp.add_argument("--episodes", type=int, default=100, help="training episodes (default 100)")
    tp.add_argument(
        "--train", type=int, default=500, help="training images per episode (default 500)"
    )
    tp.add_argument("--step", type=int, default=10, help="dialogues per learning step (default 10)")
    tp.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    _add_eta0(tp)
    tp.add_argument(
        "--out", default="policy.json", help="policy file to write (default policy.json)"
    )
    tp.add_argument("--json", action="store_true", help="print one JSON object")
    tp.set_defaults(func=_train_policy)


def _fail(exc: BaseException) -> int:
    print(f"error: {exc}", file=sys.stderr)
    return 1


def _errors() -> tuple[type[BaseException], ...]:
    from grounding.errors import GroundingError
    from tutoring.experiment import ExperimentError
    from tutoring.policy import PolicyError
    from tutoring.stats import StatsError

    return (ExperimentError, StatsError, PolicyError, GroundingError, ValueError, OSError)


def _progress(quiet: bool) -> Any:
    """A progress bar over the folds on stderr (tqdm), showing the last fold's result."""
    bar: list[Any] = []

    def report(fold: Any, done: int, total: int) -> None:
        if quiet:
            return
        if not bar:
            from tqdm import tqdm

            bar.append(tqdm(total=total, initial=done - 1, unit="fold", file=sys.stderr,
                            dynamic_ncols=True))
        c = fold.curve
        bar[0].set_postfix_str(f"{fold.arm} fold {fold.fold}: accuracy {c.final_accuracy:.3f}, "
                               f"cost {c.total_cost:.1f}", refresh=False)
        bar[0].update(1)
        if done >= total:
            bar[0].close()

    return report


def _experiment(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tutoring.conditions import CONDITIONS
    from tutoring.experiment import (
        arms_for,
        classifier_settings,
        policy_mismatch,
        run_study,
        summary_table,
    )
    from tutoring.policy import AdaptiveThreshold
    from tutoring.stats import analyse

    preset = QUICK if args.quick else FULL
    folds = preset["folds"] if args.folds is None else args.folds
    n_train = preset["train"] if args.train is None else args.train
    step = preset["step"] if args.step is None else args.step
    out = Path(args.out)
    try:
        names = (
            CONDITIONS
            if args.conditions.strip().lower() == "all"
            else [n for n in args.conditions.split(",") if n.strip()]
        )
        classifiers = classifier_settings(args.eta0)
        adaptive = AdaptiveThreshold.load(args.policy) if args.policy else None
        warning = policy_mismatch(args.policy, classifiers) if args.policy else None
        if warning is not None:
            print(f"warning: {warning}", file=sys.stderr, flush=True)
        arms = arms_for(names, adaptive)
        result = run_study(
            arms,
            None,
            folds=folds,
            n_train=n_train,
            step=step,
            seed=args.seed,
            n_jobs=args.jobs,
            journal=out / "folds.jsonl",
            progress=_progress(args.json),
            classifiers=classifiers,
        )
        files = [result.save(out / "results.json")]
        analysis = analyse(result)
        anova = out / "anova.txt"
        anova.write_text(analysis.render() + "\n", encoding="utf-8")
        files.append(anova)
        if not args.no_figures:
            from tutoring.figures import write_figures

            files.extend(write_figures(result, out))
    except _errors() as exc:
        return _fail(exc)
    if args.json:
        print(
            json.dumps(
                {
                    "summary": result.summary(),
                    "anova": analysis.to_json(),
                    "files": [str(f) for f in files],
                }
            )
        )
        return 0
    print(summary_table(result))
    print()
    print(analysis.render())
    print()
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


def _train_policy(args: argparse.Namespace) -> int:
    from tutoring.experiment import classifier_settings, load_study_data, train_adaptive

    def report(e: Any, learner: Any) -> None:
        if not args.json:
            print(
                f"episode {e.index}: reward {e.reward:.3f}, accuracy {e.accuracy:.3f}, "
                f"cost {e.cost:.1f}, epsilon {e.epsilon:.3f}",
                file=sys.stderr,
                flush=True,
            )

    try:
        classifiers = classifier_settings(args.eta0)
        trained = train_adaptive(
            load_study_data(),
            episodes=args.episodes,
            n_train=args.train,
            step=args.step,
            seed=args.seed,
            checkpoint=args.out,
            on_episode=report,
            classifiers=classifiers,
        )
    except _errors() as exc:
        return _fail(exc)
    schedule = list(trained.policy.schedule(args.step))
    if args.json:
        print(
            json.dumps(
                {
                    "policy": args.out,
                    "episodes": len(trained.episodes),
                    "rewards": list(trained.rewards),
                    "schedule": schedule,
                    "eta0": classifiers.eta0,
                }
            )
        )
        return 0
    last = trained.episodes[-1]
    print(
        f"trained {len(trained.episodes)} episodes; last: accuracy {last.accuracy:.3f}, "
        f"cost {last.cost:.1f}"
    )
    print("greedy threshold schedule: " + " ".join(f"{t:.2f}" for t in schedule))
    print(f"wrote {args.out}")
    return 0
