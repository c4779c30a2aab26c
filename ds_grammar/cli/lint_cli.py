"""``dsttr lint``: check grammar folders (every problem, file:line:col).

No logic here: parse the arguments, call the library, print. Exit 0 clean, 1 problems
(listed on stderr), 2 usage. Imports of the library happen inside the command functions,
so ``dsttr --help`` stays fast.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["register"]


def register(subparsers: Any) -> None:
    """Add ``lint`` to the ``dsttr`` sub-commands."""
    p = subparsers.add_parser(
        "lint",
        help="check a DyLan-format grammar folder (all problems, file:line:col)",
        description="Read a grammar folder (lexicon.txt, lexical-actions.txt, "
        "lexical-macros.txt, computational-actions.txt) and list every problem.",
    )
    p.add_argument("folder", metavar="DIR", nargs="+", help="grammar folder(s)")
    p.add_argument(
        "--strict", action="store_true", help="count warnings as problems (exit 1 on any)"
    )
    p.add_argument("--quiet", "-q", action="store_true", help="no summary line on stdout")
    p.set_defaults(func=_lint)


def _lint(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.grammar.lint import has_errors, lint

    status = 0
    for folder in args.folder:
        problems = lint(folder)
        for p in problems:
            print(p, file=sys.stderr)
        errors = sum(p.severity == "error" for p in problems)
        warnings = len(problems) - errors
        if has_errors(problems) or (args.strict and problems):
            status = 1
        if not args.quiet:
            print(f"{folder}: {errors} error(s), {warnings} warning(s)")
    return status
