"""The ``dsttr`` command: one thin CLI module per layer, dispatched from here.

Each layer's ``cli`` module has ``register(subparsers)``, adding its sub-commands with a
``func`` default that takes the parsed arguments and returns the exit code: 0 done, 1 the
input was rejected (message on stderr), 2 usage. No logic lives in the CLI modules.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from ds_grammar.cli.common import os_failure

# Layer CLI modules, imported in this order; a layer whose module is absent is skipped.
_LAYERS = ("ttr.cli", "ds_grammar.cli.parse_cli", "ds_grammar.cli.lint_cli",
           "ds_grammar.cli.dialogue_cli", "ds_grammar.cli.grammar_test_cli",
           "grounding.cli", "tutoring.experiment_cli",
           "tutoring.sweep_cli",
           "tutoring.app.cli")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="dsttr",
        description="DS-TTR toolkit: TTR algebra, Dynamic Syntax parsing/generation, grounding",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in _LAYERS:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise
            continue
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.func(args))
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    except OSError as exc:  # a file or folder the command could not use: one line, exit 1
        print(f"dsttr {args.command}: {os_failure(exc)}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
