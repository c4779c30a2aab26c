"""``dsttr experiment`` and ``dsttr train-policy``: argument parsing and printing only.

``dsttr experiment`` runs the study (:mod:`tutoring.experiment`) and writes into
``--out``: ``results.json``, ``steps.csv``, ``summary.csv``, ``anova.csv``, ``anova.txt``,
``dialogues.txt`` and ``fig6.png``/``fig6.pdf`` (:mod:`tutoring.outputs`), and
``folds.jsonl``, the journal a rerun resumes from; it prints the summary table and the
ANOVAs. ``dsttr train-policy`` trains the adaptive threshold and saves it; ``dsttr
experiment --policy FILE`` adds the ``L+UC(adaptive)+CD`` arm. Both take the study's
settings (``--train``, ``--step``, ``--seed``, ``--eta0``, ``--set NAME=VALUE``), the
data (``--images DIR``, ``--grammar DIR``) and the components (``--learner``/``--tutor``
``module:Class``); ``experiment`` also runs on a Dask cluster (``--scheduler``,
``--dask-local``). Exit codes: 0 done; 1 input rejected (one line on stderr); 2 usage.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

QUICK = {"folds": 2, "train": 50, "step": 10}
FULL = {"folds": 20, "train": 500, "step": 10}

FLAGS = {"train": "--train", "folds": "--folds", "step": "--step", "seed": "--seed",
         "eta0": "--eta0", "positive": "--positive-thresholds", "images": "--images",
         "grammar": "--grammar", "learner": "--learner", "tutor": "--tutor",
         "policy": "--policy", "conditions": "--conditions", "episodes": "--episodes",
         "set": "--set", "out": "--out", "scheduler": "--scheduler",
         "dask_local": "--dask-local", "jobs": "--jobs"}


# ------------------------------------------------------------------------------ options
def add_study_options(p: Any, *, train_default: str = "500") -> None:
    """The options every study command shares: sizes, seed, classifier and threshold
    settings, data and components."""
    p.add_argument("--train", type=int, default=None,
                   help=f"training images per fold, the rest are tested (default {train_default})")
    p.add_argument("--step", type=int, default=None, help="dialogues per learning step (default 10)")
    p.add_argument("--seed", type=int, default=0, help="study seed (default 0)")
    # default None: grounding's DEFAULT_SETTINGS.eta0, resolved when the command runs (so
    # that `dsttr --help` need not import numpy).
    p.add_argument("--eta0", type=float, default=None, metavar="RATE",
                   help="the classifiers' constant learning rate, > 0 (default: grounding's "
                   "DEFAULT_SETTINGS.eta0)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", dest="settings",
                   help="any study setting (repeatable): a classifier setting (alpha, eta0, "
                   "negatives, class_weighting, learning_rate, ...), base, positive, seed")
    p.add_argument("--images", default=None, metavar="DIR",
                   help="an image folder with labels.csv (file, then one column per "
                   "attribute); default: the built-in rendered set")
    p.add_argument("--grammar", default=None, metavar="DIR",
                   help="the grammar folder (default: lexicon/english)")
    p.add_argument("--learner", default=None, metavar="MODULE:CLASS",
                   help="a learner class (module:Class or path/file.py:Class; see "
                   "docs/extending.md)")
    p.add_argument("--tutor", default=None, metavar="MODULE:CLASS",
                   help="a tutor class (module:Class or path/file.py:Class)")


def add_cluster_options(p: Any) -> None:
    p.add_argument("--jobs", type=int, default=-1, help="local worker processes (default: all "
                   "cores)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="run the folds on the Dask cluster of this scheduler (needs the "
                   "'cluster' extra: pip install 'dsttr[cluster]')")
    g.add_argument("--dask-local", type=int, default=None, metavar="N",
                   help="run the folds on a local Dask cluster of N worker processes")


def register(subparsers: Any) -> None:
    """Add the ``experiment`` and ``train-policy`` commands to the ``dsttr`` parser."""
    ex = subparsers.add_parser(
        "experiment",
        help="the 2x2x2 tutoring study: learning curves, ANOVA, Fig. 6",
        description="Run the tutoring study (paper: Yu, Eshghi & Lemon 2016) and write "
        "results.json, steps.csv, summary.csv, anova.csv, anova.txt, dialogues.txt and "
        "fig6.png/.pdf into --out. Finished folds are kept in --out/folds.jsonl; rerunning "
        "the same command resumes.",
    )
    ex.add_argument("--conditions", default=None,
                    help="'all', a comma-separated list such as L+UC+CD,T-UC-CD, or a mix "
                    "such as all,L+UC(adaptive)+CD (that arm needs --policy); default all "
                    "(with --positive-thresholds: L+UC+CD)")
    ex.add_argument("--folds", type=int, default=None,
                    help="folds per condition (default 20; --quick 2)")
    add_study_options(ex, train_default="500; --quick 50")
    ex.add_argument("--positive-thresholds", default=None, metavar="P1,P2,...",
                    help="the threshold experiment: one arm per constant positive threshold "
                    "for each +UC condition, e.g. 0.7,0.8,0.9,0.95")
    add_cluster_options(ex)
    ex.add_argument("--out", default="experiment", help="output folder (default ./experiment)")
    ex.add_argument("--policy", default=None, metavar="POLICY.json",
                    help="a trained adaptive threshold (dsttr train-policy): adds "
                    "L+UC(adaptive)+CD")
    ex.add_argument("--quick", action="store_true",
                    help="a small study: 2 folds of 50 training images (explicit options win)")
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
    add_study_options(tp)
    tp.add_argument("--out", default="policy.json", help="policy file to write (default policy.json)")
    tp.add_argument("--json", action="store_true", help="print one JSON object")
    tp.set_defaults(func=_train_policy)


# ------------------------------------------------------------------------------ errors
def errors() -> tuple[type[BaseException], ...]:
    """The exceptions a study command reports as rejected input."""
    from grounding.errors import GroundingError
    from tutoring.errors import TutoringError

    return (TutoringError, GroundingError, ValueError, OSError)


def fail(exc: BaseException, flags: dict[str, str] = FLAGS) -> int:
    """Print ``exc`` as one line on stderr, with the option to change when it names a
    setting; exit code 1."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()] or [type(exc).__name__]
    text = lines[0] + ("" if len(lines) == 1 else " " + "; ".join(lines[1:]))
    setting = getattr(exc, "setting", None)
    if setting:
        flag = flags.get(setting, f"--set {setting}=...")
        text += f" (see {flag})"
    print(f"error: {text}", file=sys.stderr)
    return 1


def check_out(out: Path, *, folder: bool = True) -> None:
    """Reject an output path that is not a writable folder (or, ``folder=False``, whose
    folder is not writable) before any work starts."""
    from tutoring.results import ExperimentError

    target = out if folder else out.parent
    if folder and out.exists() and not out.is_dir():
        raise ExperimentError(f"{out} exists and is not a folder", setting="out")
    if not folder and out.is_dir():
        raise ExperimentError(f"{out} is a folder, not a file", setting="out")
    try:
        target.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=target, prefix=".dsttr-write-test-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ExperimentError(f"cannot write to {target}: {exc.strerror or exc}",
                              setting="out") from None


# ------------------------------------------------------------------------------ settings
def study_config(args: argparse.Namespace, preset: dict[str, int]) -> Any:
    """The :class:`tutoring.settings.StudyConfig` of the parsed options."""
    from tutoring.settings import StudyConfig, classifier_settings

    config = StudyConfig(
        n_train=preset["train"] if args.train is None else args.train,
        step=preset["step"] if args.step is None else args.step,
        seed=args.seed,
        classifiers=classifier_settings(args.eta0),
        learner=args.learner,
        tutor=args.tutor,
        images=args.images,
        grammar=args.grammar,
    )
    for item in args.settings:
        name, sep, value = item.partition("=")
        if not sep:
            from tutoring.results import ExperimentError

            raise ExperimentError(f"{item!r} is not NAME=VALUE", setting="set")
        config = config.with_setting(name.strip(), value)
    return config


def progress_bar(quiet: bool) -> Any:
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


def warn(text: str) -> None:
    print(f"warning: {text}", file=sys.stderr, flush=True)


def runner_for(args: argparse.Namespace) -> Any:
    from tutoring.parallel import executor, workers_for

    return executor(workers_for(args.jobs), scheduler=args.scheduler, dask_local=args.dask_local)


def _floats(text: str) -> list[float]:
    from tutoring.settings import parse_value

    return [parse_value("positive", t, float) for t in text.split(",") if t.strip()]


# ------------------------------------------------------------------------------ commands
def _experiment(args: argparse.Namespace) -> int:
    try:
        result, files, analysis, thresholds = _run_experiment(args)
    except errors() as exc:
        return fail(exc)
    from tutoring.results import summary_table

    if args.json:
        print(json.dumps({"summary": result.summary(), "anova": analysis.to_json(),
                          "thresholds": [t.to_json() for t in thresholds],
                          "files": [str(f) for f in files]}))
        return 0
    print(summary_table(result))
    for text in (analysis.render(), *(t.render() for t in thresholds)):
        if text:
            print()
            print(text)
    print()
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


def _run_experiment(args: argparse.Namespace) -> tuple[Any, list[Path], Any, list[Any]]:
    from tutoring.configure import plan_for
    from tutoring.experiment import arms_for, conditions_from, policy_mismatch, run_plans
    from tutoring.outputs import write_outputs
    from tutoring.policy import AdaptiveThreshold

    preset = QUICK if args.quick else FULL
    folds = preset["folds"] if args.folds is None else args.folds
    out = Path(args.out)
    config = study_config(args, preset)
    positives = _floats(args.positive_thresholds) if args.positive_thresholds else [config.positive]
    adaptive = AdaptiveThreshold.load(args.policy) if args.policy else None
    if args.policy:
        warning = policy_mismatch(args.policy, config.classifiers)
        if warning is not None:
            warn(warning)
    default = "L+UC+CD" if args.positive_thresholds else "all"
    names, with_adaptive = conditions_from(args.conditions or default, adaptive)
    arms = arms_for(names, adaptive if with_adaptive else None, positives)
    check_out(out)
    journal = out / "folds.jsonl"
    plan = plan_for(config, arms, folds=folds, journal=journal, n_jobs=args.jobs)
    if plan.damaged:
        warn(f"{journal}: {plan.damaged} line{'s' if plan.damaged != 1 else ''} cut short or "
             "damaged; their folds run again")
    runner = runner_for(args)
    try:
        result = run_plans([plan], runner=runner, journal=journal,
                           progress=progress_bar(args.json))[0]
    finally:
        close = getattr(runner, "close", None)
        if close is not None:
            close()
    files, analysis, thresholds = write_outputs(result, out, figures=not args.no_figures)
    return result, [*files, journal], analysis, thresholds


def _train_policy(args: argparse.Namespace) -> int:
    def report(e: Any, learner: Any) -> None:
        if not args.json:
            print(f"episode {e.index}: reward {e.reward:.3f}, accuracy {e.accuracy:.3f}, "
                  f"cost {e.cost:.1f}, epsilon {e.epsilon:.3f}", file=sys.stderr, flush=True)

    try:
        from tutoring.conditions import Thresholds
        from tutoring.configure import agents_for, data_for
        from tutoring.training import train_adaptive

        config = study_config(args, FULL)
        check_out(Path(args.out), folder=False)
        trained = train_adaptive(
            data_for(config), episodes=args.episodes, n_train=config.n_train,
            step=config.step, seed=config.seed, agents=agents_for(config),
            checkpoint=args.out, on_episode=report, classifiers=config.classifiers,
            thresholds=Thresholds(config.base, config.positive),
        )
    except errors() as exc:
        return fail(exc)
    schedule = list(trained.policy.schedule(config.step))
    if args.json:
        print(json.dumps({"policy": args.out, "episodes": len(trained.episodes),
                          "rewards": list(trained.rewards), "schedule": schedule,
                          "eta0": config.classifiers.eta0}))
        return 0
    last = trained.episodes[-1]
    print(f"trained {len(trained.episodes)} episodes; last: accuracy {last.accuracy:.3f}, "
          f"cost {last.cost:.1f}")
    print("greedy threshold schedule: " + " ".join(f"{t:.2f}" for t in schedule))
    print(f"wrote {args.out}")
    return 0
