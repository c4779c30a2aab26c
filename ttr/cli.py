"""``dsttr ttr ...``: the TTR algebra from the shell.

- ``dsttr ttr subtype A B`` prints ``true`` or ``false`` (``--relabel``: up to relabelling);
- ``dsttr ttr meet A B`` prints the meet in DyLan notation;
- ``dsttr ttr show A [--dylan|--pretty|--readable|--latex|--json]`` prints ``A`` in one form.

A type argument is notation text (either notation, see :mod:`ttr.parse`); ``-`` reads it
from standard input, ``@FILE`` from a file. No logic here: parse the arguments, call the
library, print. Exit 0 done, 1 the input was rejected (the error on stderr), 2 usage. The
library is imported inside the command functions, so ``dsttr --help`` stays fast.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["register"]

_FORMS = ("dylan", "pretty", "readable", "latex", "json")


def register(subparsers: Any) -> None:
    """Add ``dsttr ttr`` and its sub-commands."""
    ttr = subparsers.add_parser(
        "ttr",
        help="TTR types: subtype, meet, show",
        description="Type Theory with Records on the command line. A TYPE is DyLan notation "
        "('[x==john : e|p==man(x) : t]') or the readable notation; '-' reads stdin, "
        "'@FILE' a file.",
    )
    ttr.set_defaults(func=lambda args: _usage(ttr))
    sub = ttr.add_subparsers(dest="ttr_command", metavar="COMMAND")

    p = sub.add_parser("subtype", help="is A a subtype of B? prints true or false")
    p.add_argument("left", metavar="A")
    p.add_argument("right", metavar="B")
    p.add_argument("--relabel", action="store_true", help="up to a relabelling of fields")
    p.set_defaults(func=_subtype)

    p = sub.add_parser("meet", help="the meet (greatest lower bound) of A and B")
    p.add_argument("left", metavar="A")
    p.add_argument("right", metavar="B")
    p.set_defaults(func=_meet)

    p = sub.add_parser("show", help="print a type as DyLan notation, pretty, LaTeX or JSON")
    p.add_argument("type", metavar="A")
    forms = p.add_mutually_exclusive_group()
    for form in _FORMS:
        forms.add_argument(f"--{form}", dest="form", action="store_const", const=form)
    p.add_argument("--no-macros", action="store_true",
                   help="with --latex: plain arrays instead of the paper's \\ttrnode")
    p.set_defaults(func=_show, form="dylan")


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return 2


def _text(arg: str) -> tuple[str, str]:
    """The notation text an argument stands for, and its source name."""
    if arg == "-":
        return sys.stdin.read(), "<stdin>"
    if arg.startswith("@") and len(arg) > 1 and not arg[1:2].isspace():
        path = arg[1:]
        try:
            with open(path, encoding="utf-8") as fh:
                return fh.read(), path
        except OSError:
            pass  # not a file: `@x` is also notation (a path)
    return arg, "<argument>"


def _read(*args: str) -> list[Any] | None:
    from ttr.errors import TTRError
    from ttr.parse import parse

    out = []
    for arg in args:
        text, source = _text(arg)
        try:
            out.append(parse(text, source=source))
        except TTRError as exc:
            print(f"dsttr ttr: {exc}", file=sys.stderr)
            return None
    return out


def _subtype(args: argparse.Namespace) -> int:
    from ttr.errors import TTRError
    from ttr.subtype import is_subtype

    types = _read(args.left, args.right)
    if types is None:
        return 1
    try:
        result = is_subtype(types[0], types[1], relabel=args.relabel)
    except TTRError as exc:
        print(f"dsttr ttr: {exc}", file=sys.stderr)
        return 1
    print("true" if result else "false")
    return 0


def _meet(args: argparse.Namespace) -> int:
    from ttr.errors import TTRError
    from ttr.meet import meet

    types = _read(args.left, args.right)
    if types is None:
        return 1
    try:
        print(meet(types[0], types[1]))
    except TTRError as exc:
        print(f"dsttr ttr: {exc}", file=sys.stderr)
        return 1
    return 0


def _show(args: argparse.Namespace) -> int:
    types = _read(args.type)
    if types is None:
        return 1
    t = types[0]
    if args.form == "pretty":
        from ttr.pretty import to_pretty

        print(to_pretty(t))
    elif args.form == "readable":
        from ttr.pretty import to_readable

        print(to_readable(t))
    elif args.form == "latex":
        from ttr.latex import to_latex

        print(to_latex(t, macros=not args.no_macros))
    elif args.form == "json":
        from ttr.json_form import dumps

        print(dumps(t, indent=2))
    else:
        print(t)
    return 0
