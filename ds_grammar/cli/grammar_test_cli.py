"""``dsttr grammar test FILE [--grammar DIR] [--order dylan|oldest-first]``: run a grammar
test file (the format: docs/grammar-tests.md); no logic here: arguments, call, print.

Each failed check is printed on standard output with its ``file:line:col`` and what went
wrong (the words that failed, or the record type's difference: missing, extra and
different fields), then a summary line. Without ``--grammar`` the grammar is the folder
the test file is in when it is a grammar folder, else ``lexicon/english``. Exit 0 when
every check holds, 1 when one does not or the test file or the grammar has a problem
(printed on standard error with its place), 2 on usage errors (a ``--grammar`` that is no
folder among them, as for ``dsttr parse``).

Registered by ``tutoring/cli.py`` (``register(subparsers)``).
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from ds_grammar.cli.common import command

__all__ = ["register"]


def register(subparsers: Any) -> None:
    """Add ``grammar`` (with its sub-command ``test``) to the ``dsttr`` sub-commands."""
    p = subparsers.add_parser(
        "grammar", help="work with a grammar folder: run its test file",
        description="Commands for grammar authors.",
    )
    sub = p.add_subparsers(dest="grammar_command", metavar="COMMAND")
    t = sub.add_parser(
        "test", help="run a grammar test file (utterances, failures, dialogues)",
        description="Run a grammar test file: every utterance's record type (up to "
        "relabelling), the utterances that must fail, and the dialogues' agreed record "
        "types and acts. Prints each failure with file:line:col and a field-level diff.",
    )
    t.add_argument("file", metavar="FILE", help="the test file (docs/grammar-tests.md)")
    t.add_argument("--grammar", metavar="DIR",
                   help="grammar folder (default: the test file's folder when it is one, "
                   "else lexicon/english)")
    t.add_argument("--order", choices=("dylan", "oldest-first"), default="oldest-first",
                   help="search order among the parses of a word: DyLan's, or the oldest "
                   "edge first (default)")
    t.set_defaults(func=_test)
    p.set_defaults(func=lambda args: _usage(p))


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return 2


@command("grammar test")
def _test(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.errors import GrammarErrors
    from ds_grammar.testing.runner import grammar_of, run_tests
    from ds_grammar.testing.testfile import read_test_file

    try:
        tests = read_test_file(args.file)
    except GrammarErrors as many:
        for problem in many.errors:
            print(problem, file=sys.stderr)
        return 1
    grammar = args.grammar or grammar_of(args.file)
    if not os.path.isdir(grammar):  # as for every command that takes --grammar: usage
        print(f"dsttr grammar test: no grammar folder {grammar!r} (use --grammar DIR)",
              file=sys.stderr)
        return 2
    try:
        report = run_tests(tests, grammar, args.order)
    except GrammarErrors as problems:
        print(problems, file=sys.stderr)
        print(f"dsttr grammar test: the grammar {grammar} does not load; `dsttr lint "
              f"{grammar}` lists every problem", file=sys.stderr)
        return 1
    for failure in report.failures:
        print(failure)
    total = report.passed + len(report.failures)
    print(f"{args.file}: {report.passed}/{total} checks passed"
          + (f", {len(report.failures)} failed" if report.failures else ""))
    return 0 if report.ok else 1
