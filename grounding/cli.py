"""``dsttr dataset render`` and ``dsttr grounding eval``: argument parsing and printing only.

Exit codes: 0 done; 1 the input was rejected (a :class:`GroundingError`, message on
stderr); 2 usage (argparse).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def register(subparsers: Any) -> None:
    """Add the ``dataset`` and ``grounding`` commands to the ``dsttr`` parser."""
    dataset = subparsers.add_parser("dataset", help="the built-in image set")
    dsub = dataset.add_subparsers(dest="dataset_command", metavar="ACTION")
    render = dsub.add_parser("render", help="render the built-in images and labels.csv into a folder")
    render.add_argument("--out", required=True, help="output folder")
    render.add_argument("--n", type=int, default=600, help="number of images (default 600)")
    render.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    render.add_argument("--size", type=int, default=128, help="image side in px (default 128)")
    render.add_argument("--contact-sheet", default=None, metavar="PNG",
                        help="also write a contact sheet of the first 36 images")
    render.set_defaults(func=_render)

    grounding = subparsers.add_parser("grounding", help="visual features and classifiers")
    gsub = grounding.add_subparsers(dest="grounding_command", metavar="ACTION")
    ev = gsub.add_parser(
        "eval", help="fully supervised upper bound: accuracy per attribute group on a split"
    )
    ev.add_argument("--images", default=None, help="folder with images and labels.csv "
                    "(default: the built-in rendered set)")
    ev.add_argument("--train", type=int, default=500, help="training images (default 500)")
    ev.add_argument("--seed", type=int, default=0, help="split seed (default 0)")
    ev.add_argument("--json", action="store_true", help="print one JSON object")
    ev.add_argument("--cache", default=None, help="cache folder (default: see grounding.dataset)")
    ev.add_argument("--jobs", type=int, default=-1, help="worker processes (default: all cores)")
    ev.add_argument("--preset", default="default", metavar="NAME",
                    help="classifier settings: a preset of grounding.classifiers.PRESETS "
                    "(default, calibrated)")
    ev.set_defaults(func=_eval)


def _fail(exc: Exception) -> int:
    print(f"error: {exc}", file=sys.stderr)
    return 1


def _render(args: argparse.Namespace) -> int:
    from grounding.errors import GroundingError
    from grounding.render import render_dataset, write_contact_sheet

    try:
        labels = render_dataset(args.out, n=args.n, seed=args.seed, size=args.size)
        if args.contact_sheet:
            sheet = write_contact_sheet(args.contact_sheet, n=min(36, args.n), seed=args.seed,
                                        size=args.size)
    except GroundingError as exc:
        return _fail(exc)
    print(f"wrote {args.n} images and {labels}")
    if args.contact_sheet:
        print(f"wrote {sheet}")
    return 0


def _eval(args: argparse.Namespace) -> int:
    from grounding.classifiers import PRESETS
    from grounding.errors import DatasetError, GroundingError
    from grounding.evaluate import evaluate

    if args.preset not in PRESETS:
        print(f"error: --preset {args.preset!r} is not one of {', '.join(PRESETS)}",
              file=sys.stderr)
        return 1
    try:
        result = evaluate(
            args.images, n_train=args.train, seed=args.seed, cache_dir=args.cache,
            n_jobs=args.jobs, settings=PRESETS[args.preset],
        )
    except DatasetError as exc:
        if exc.where == "split":  # the training size is the --train flag
            print(f"error: {exc.problems[0]}: choose a smaller --train {args.train}",
                  file=sys.stderr)
            return 1
        return _fail(exc)
    except GroundingError as exc:
        return _fail(exc)
    if args.json:
        print(json.dumps(result.to_json()))
        return 0
    print(f"{result.images} images: {result.n_train} train, {result.n_test} test "
          f"(features {result.feature_seconds:.1f} s)")
    for group, acc in result.accuracy.items():
        print(f"  {group:<12} {acc:6.1%}")
    return 0
