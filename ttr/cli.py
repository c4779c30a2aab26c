"""``dsttr ttr ...``: the TTR algebra from the shell.

- ``dsttr ttr subtype A B`` prints ``true`` or ``false`` (``--relabel``: up to relabelling);
- ``dsttr ttr meet A B``, ``join A B``, ``merge A B`` (``--symmetric``) print the result;
- ``dsttr ttr relabel A B`` prints a relabelling ``sigma`` with ``A <= sigma(B)`` (one
  ``label -> label`` line each, or ``none``); ``relabel A --map y=x,q=p`` renames ``A``;
- ``dsttr ttr judge RECORD A --model MODEL`` prints ``p(RECORD : A)`` (``--json``: also
  whether it is of the type at the model's threshold);
- ``dsttr ttr check A`` prints ``well-formed`` (exit 0) or the problems, one a line (exit 1);
- ``dsttr ttr show A [--dylan|--cooper|--pretty|--readable|--latex|--json]`` prints ``A``.

A TYPE argument is notation text (DyLan's, the readable or Cooper's, see :mod:`ttr.parse`),
``-`` reads it from standard input and ``@FILE`` from a file (an argument that starts with
``@`` is always a file). Types must be well-formed (every label bound) unless ``--open``
is given. A RECORD is written as ``str`` prints one (``[x=o1|p=e1]``); a MODEL is JSON
(see :meth:`ttr.judgement.Model.from_mapping`), inline or ``@FILE``. No logic here: parse
the arguments, call the library, print. Exit 0 done, 1 the input was rejected (one
message on stderr), 2 usage. The library is imported inside the command functions, so
``dsttr --help`` stays fast.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import Any

__all__ = ["MAX_INPUT_BYTES", "register"]

MAX_INPUT_BYTES = 1 << 20
"""The most a ``@FILE`` or ``-`` argument may hold."""

_FORMS = ("dylan", "cooper", "pretty", "readable", "latex", "json")


class _Rejected(Exception):
    """The input was rejected: the message is printed on stderr and the exit code is 1."""


def register(subparsers: Any) -> None:
    """Add ``dsttr ttr`` and its sub-commands."""
    ttr = subparsers.add_parser(
        "ttr",
        help="TTR types: subtype, meet, join, merge, relabel, judge, check, show",
        description="Type Theory with Records on the command line. A TYPE is DyLan notation "
        "('[x==john : e|p==man(x) : t]'), the readable notation or Cooper's; '-' reads stdin, "
        "'@FILE' a file.",
    )
    ttr.set_defaults(func=lambda args: _usage(ttr))
    sub = ttr.add_subparsers(dest="ttr_command", metavar="COMMAND")
    p = _command(sub, "subtype", "is A a subtype of B? prints true or false", _subtype, 2)
    p.add_argument("--relabel", action="store_true", help="up to a relabelling of fields")
    _command(sub, "meet", "the meet (greatest lower bound) of A and B", _meet, 2)
    _command(sub, "join", "the join (least upper bound) of A and B", _join, 2)
    p = _command(sub, "merge", "DyLan's asymmetric merge A ++ B", _merge, 2)
    p.add_argument("--symmetric", action="store_true", help="the symmetric merge instead")
    p = _command(sub, "relabel", "a relabelling of B's labels under which A <= B", _relabel, 1)
    p.add_argument("right", metavar="B", nargs="?", help="find a relabelling of B into A")
    p.add_argument("--map", metavar="OLD=NEW,...", help="rename A's top-level labels instead")
    p = _command(sub, "judge", "the probability that RECORD is of type A", _judge, 0)
    p.add_argument("record", metavar="RECORD")
    p.add_argument("left", metavar="A")
    p.add_argument("--model", default="{}", help="the model, JSON inline or @FILE")
    p.add_argument("--json", action="store_true", help="print a JSON object")
    p = sub.add_parser("check", help="is A well-formed? prints the problems")
    p.add_argument("left", metavar="A")
    p.set_defaults(func=_checked(_check))
    p = _command(
        sub, "show", "print A as DyLan notation, Cooper's, pretty, LaTeX or JSON", _show, 1
    )
    forms = p.add_mutually_exclusive_group()
    for form in _FORMS:
        forms.add_argument(f"--{form}", dest="form", action="store_const", const=form)
    p.add_argument(
        "--no-macros",
        action="store_true",
        help="with --latex: plain arrays instead of the paper's \\ttrnode",
    )
    p.set_defaults(form="dylan")


def _command(
    sub: Any, name: str, help_text: str, run: Callable[[argparse.Namespace], str], types: int
) -> argparse.ArgumentParser:
    p: argparse.ArgumentParser = sub.add_parser(name, help=help_text)
    if types >= 1:
        p.add_argument("left", metavar="A")
    if types >= 2:
        p.add_argument("right", metavar="B")
    p.add_argument(
        "--open",
        action="store_true",
        help="accept paths bound by no record type (references to a context)",
    )
    p.set_defaults(func=_checked(run))
    return p


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return 2


def _checked(run: Callable[[argparse.Namespace], str]) -> Callable[[argparse.Namespace], int]:
    """Run a command: print what it returns; a rejected input is one message and exit 1."""

    def func(args: argparse.Namespace) -> int:
        from ttr.errors import TTRError

        try:
            out = run(args)
        except (TTRError, _Rejected) as exc:
            print(f"dsttr ttr {args.ttr_command}: {_advice(exc)}", file=sys.stderr)
            return 1
        if out:
            print(out)
        return 0 if not getattr(args, "failed", False) else 1

    return func


def _advice(exc: Exception) -> str:
    from ttr.errors import TTRSyntaxError

    text = str(exc)
    if isinstance(exc, TTRSyntaxError) and "bound by no record type" in exc.message:
        text += "\n(pass --open to read unbound labels as references to a context)"
    return text


def _text(arg: str) -> tuple[str, str]:
    """The text an argument stands for, and its source name."""
    if arg == "-":
        stream = getattr(sys.stdin, "buffer", None)
        data = (
            stream.read(MAX_INPUT_BYTES + 1)
            if stream is not None
            else (sys.stdin.read(MAX_INPUT_BYTES + 1).encode("utf-8"))
        )
        return _decoded(data, "<stdin>"), "<stdin>"
    if arg.startswith("@"):
        path = arg[1:]
        if not path:
            raise _Rejected("'@' must be followed by a file name")
        try:
            with open(path, "rb") as fh:
                data = fh.read(MAX_INPUT_BYTES + 1)
        except OSError as exc:
            raise _Rejected(f"cannot read {path}: {exc.strerror or exc}") from None
        return _decoded(data, path), path
    return arg, "<argument>"


def _decoded(data: bytes, source: str) -> str:
    if len(data) > MAX_INPUT_BYTES:
        raise _Rejected(f"{source}: more than {MAX_INPUT_BYTES} bytes")
    if b"\0" in data:
        raise _Rejected(f"{source}: not a text file (it holds NUL bytes)")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise _Rejected(f"{source}: not UTF-8 text (byte {exc.start + 1})") from None


def _types(args: argparse.Namespace, *names: str) -> list[Any]:
    from ttr.parse import parse

    out = []
    for name in names:
        text, source = _text(getattr(args, name))
        out.append(parse(text, source=source, strict=not getattr(args, "open", False)))
    return out


def _subtype(args: argparse.Namespace) -> str:
    from ttr.subtype import is_subtype

    left, right = _types(args, "left", "right")
    return "true" if is_subtype(left, right, relabel=args.relabel) else "false"


def _meet(args: argparse.Namespace) -> str:
    from ttr.meet import meet

    return str(meet(*_types(args, "left", "right")))


def _join(args: argparse.Namespace) -> str:
    from ttr.join import join

    return str(join(*_types(args, "left", "right")))


def _merge(args: argparse.Namespace) -> str:
    from ttr.meet import symmetric_merge
    from ttr.merge import merge

    left, right = _types(args, "left", "right")
    return str(symmetric_merge(left, right) if args.symmetric else merge(left, right))


def _relabel(args: argparse.Namespace) -> str:
    from ttr.relabel import relabel
    from ttr.relabelling import find_relabelling
    from ttr.types import RecordType

    if (args.right is None) == (args.map is None):
        raise _Rejected("give either B (to find a relabelling) or --map (to rename A)")
    if args.map is not None:
        pairs = [item.split("=") for item in args.map.split(",") if item.strip()]
        if any(len(p) != 2 or not p[0].strip() or not p[1].strip() for p in pairs):
            raise _Rejected("--map is OLD=NEW,OLD=NEW,...")
        (t,) = _types(args, "left")
        return str(relabel(t, {old.strip(): new.strip() for old, new in pairs}))
    left, right = _types(args, "left", "right")
    if not (isinstance(left, RecordType) and isinstance(right, RecordType)):
        raise _Rejected("a relabelling is searched between two record types")
    sigma = find_relabelling(left, right)
    if sigma is None:
        return "none"
    return "\n".join(f"{k} -> {v}" for k, v in sorted(sigma.items())) or "(the empty relabelling)"


def _judge(args: argparse.Namespace) -> str:
    import json

    from ttr.judgement import Model
    from ttr.of_type import of_type
    from ttr.probability import probability
    from ttr.records import parse_record

    record = parse_record(_text(args.record)[0])
    (t,) = _types(args, "left")
    model_text, source = _text(args.model)
    try:
        data = json.loads(model_text)
    except json.JSONDecodeError as exc:
        raise _Rejected(f"the model ({source}) is not JSON: {exc}") from None
    if not isinstance(data, dict):
        raise _Rejected(f"the model ({source}) must be a JSON object")
    model = Model.from_mapping(data)
    p = probability(record, t, model)
    if args.json:
        return json.dumps({"probability": p, "of_type": of_type(record, t, model)})
    return f"{p:.6g}"


def _check(args: argparse.Namespace) -> str:
    from ttr.parse import parse
    from ttr.wellformed import check

    text, source = _text(args.left)
    problems = check(parse(text, source=source))
    if not problems:
        return "well-formed"
    args.failed = True
    return "\n".join(str(p) for p in problems)


def _show(args: argparse.Namespace) -> str:
    (t,) = _types(args, "left")
    if args.form == "pretty":
        from ttr.pretty import to_pretty

        return to_pretty(t)
    if args.form == "readable":
        from ttr.pretty import to_readable

        return to_readable(t)
    if args.form == "cooper":
        from ttr.cooper import to_cooper

        return to_cooper(t)
    if args.form == "latex":
        from ttr.latex import to_latex

        return to_latex(t, macros=not args.no_macros)
    if args.form == "json":
        from ttr.json_form import dumps

        return dumps(t, indent=2)
    return str(t)
