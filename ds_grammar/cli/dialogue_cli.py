"""``dsttr generate`` and ``dsttr dialogue`` (no logic here: arguments, call, print).

``dsttr generate "<record type>" [--grammar DIR] [--corpus FILE ...] [--minus-cd]`` prints
the generated words, worded as the example utterances of the grammar folder (or of the
``--corpus`` files, one utterance a line) prefer; ``dsttr generate --json -`` reads one
record type (DyLan notation) per line and writes ``{"goal", "ok", "words", "text",
"semantics"}`` per line. Exit 1 when some goal has
no sentence (the reason on stderr).

``dsttr dialogue [--grammar DIR] [--order dylan|oldest-first] [--pretokenized]
[--minus-cd] [--json | --pretty] [--words] [- | FILE]`` reads turns ``SPEAKER: utterance``
(a blank line starts a new dialogue) from standard input or a file. With ``--json`` it
writes one object per turn as soon as its line is read: ``{"dialogue", "speaker", "text",
"ok", "failed", "semantics", "acts", "added", "retracted"}`` (``failed``: the words that
did not parse, each ``{"word", "position", "unknown"}``; ``added``, ``retracted``: what the
turn established and withdrew, in labels that stay the same from turn to turn), with
``--context`` also ``"context"``, the whole agreed record type, and with ``--words``
``"words"``, each word's semantics; without, turns are shown for people, turn by turn, and at a
terminal it is an interactive loop with ``:undo``, ``:reset``, ``:tree``, ``:agreed`` and
``:help`` (:mod:`~ds_grammar.cli.dialogue_loop`). The participants of a dialogue are its
first two speakers (``T``/``L`` until they are known). Exit 1 when some turn did not parse
or some line is not a turn.

Register with ``register(subparsers)``.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING, Any

from ds_grammar.cli.common import add_grammar_arguments, command, fail, grammar_folder, input_lines
from ds_grammar.cli.dialogue_loop import participants, split_turn

if TYPE_CHECKING:
    from ds_grammar.engine.compiled import Order

__all__ = ["dialogue_records", "register", "run_dialogue", "run_generate", "split_turn"]


def register(subparsers: Any) -> None:
    """Add ``generate`` and ``dialogue`` to the ``dsttr`` sub-commands."""
    g = subparsers.add_parser(
        "generate",
        help="generate words from a goal record type (DS-TTR, same grammar as parse)",
        description="Search the grammar's lexicon for the shortest word sequence whose "
        "semantics is equivalent to the goal (subtype both ways, up to relabelling).",
    )
    g.add_argument("goal", help="the goal record type in DyLan notation, or - for stdin lines")
    add_grammar_arguments(g)
    g.add_argument("--json", action="store_true", help="one JSON object per goal")
    g.add_argument("--corpus", metavar="FILE", action="append",
                   help="example utterances, one a line, to prefer the wording by (default: "
                   "the grammar folder's example-utterances.txt; repeat for several files)")
    g.add_argument("--minus-cd", action="store_true", help="-CD: full sentences only")
    g.add_argument("--max-states", type=int, default=8000, help="parser steps at most")
    g.set_defaults(func=run_generate)

    d = subparsers.add_parser(
        "dialogue",
        help="parse dialogue turns 'SPEAKER: utterance' in one context",
        description="Parse turns word by word in one dialogue context; show each word's "
        "semantics, the jointly established record type and the speech acts.",
    )
    d.add_argument("input", nargs="?", default="-",
                   help="a file of turns, or - for standard input (the default)")
    add_grammar_arguments(d, order=True)
    shown = d.add_mutually_exclusive_group()
    shown.add_argument("--json", action="store_true",
                       help="one JSON object per turn, written as soon as the turn is read")
    d.add_argument("--context", action="store_true",
                   help="with --json: each record also carries the whole agreed record type")
    shown.add_argument("--pretty", action="store_true",
                       help="record types as boxes (for people)")
    d.add_argument("--words", action="store_true",
                   help="show each word's semantics (with --json: a \"words\" list)")
    d.add_argument("--pretokenized", action="store_true",
                   help="utterances are whitespace-separated tokens, fed as they are")
    d.add_argument("--minus-cd", action="store_true",
                   help="-CD: only full sentences are accepted")
    d.add_argument("--no-release", action="store_true",
                   help="do not parse the release-turn word <rt> after each turn")
    d.set_defaults(func=run_dialogue)


# ------------------------------------------------------------------ generate


@command("generate")
def run_generate(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.dialogue.context import parser_for
    from ds_grammar.errors import GrammarError
    from ds_grammar.generation.generator import NoSentence, generate
    from ds_grammar.grammar.corpus import read_corpus
    from ttr.errors import TTRError

    folder = grammar_folder(args, "generate")
    if folder is None:
        return 2
    try:
        parser_for(folder, ("usr", "sys"))
        corpus = read_corpus(args.corpus) if args.corpus else None
    except GrammarError as e:
        advice = " (--corpus FILE: a file of example utterances)" if args.corpus else ""
        print(f"{e}{advice}", file=sys.stderr)
        return 1
    goals = [ln for ln in sys.stdin.read().splitlines() if ln.strip()] if args.goal == "-" \
        else [args.goal]
    status = 0
    for text in goals:
        out: dict[str, Any] = {"goal": text, "ok": False, "words": [], "text": None,
                               "semantics": None}
        try:
            r = generate(text, None, grammar=folder, speaker="usr", corpus=corpus,
                         max_states=args.max_states, full_sentences=args.minus_cd)
            out.update(ok=True, words=list(r.words), text=r.text, semantics=str(r.semantics))
        except (NoSentence, TTRError, ValueError) as e:
            print(f"dsttr generate: {e}", file=sys.stderr)
            status = 1
        if args.json:
            print(json.dumps(out))
        elif out["ok"]:
            print(out["text"])
    return status


# ------------------------------------------------------------------ dialogue


def dialogue_records(lines: Iterable[str], grammar: str, pretokenized: bool = False,
                     cd: bool = True, release: bool = True, order: Order = "oldest-first",
                     context: bool = False, words: bool = False) -> Iterator[dict[str, Any]]:
    """The ``--json`` records of ``dsttr dialogue`` for the input lines, each yielded as soon
    as its line is read (a client may wait for the answer to each turn). A record carries
    what the turn changed in the agreed record type (``added``, ``retracted``: record types
    in the labels :meth:`~ds_grammar.dialogue.context.DialogueContext.agreed` uses, which
    stay the same from turn to turn); with ``context`` also the whole agreed record type
    (``"context"``, which grows with the dialogue); with ``words`` also ``"words"``, each
    word's ``{"word", "ok", "semantics"}`` (as ``dsttr parse --json``). Until a dialogue's
    second speaker has
    spoken the other participant is ``T`` or ``L``; when the second speaker first speaks
    the turns so far are read again with the real participants."""
    from ds_grammar.dialogue.context import DialogueContext

    def fresh(turns: list[tuple[str, str]]) -> DialogueContext:
        c = DialogueContext.new(grammar, participants([who for who, _ in turns]), cd=cd,
                                release_turns=release, order=order)
        for who, text in turns[:-1]:
            c = c.turn(who, text.split() if pretokenized else text)
        return c

    n, turns, ctx = 0, [], None
    for i, line in enumerate(lines, 1):
        if not line.strip():
            if turns:
                n, turns, ctx = n + 1, [], None
            continue
        t = split_turn(line.rstrip("\n"))
        if t is None:
            got = line.strip()
            got = got if len(got) <= 60 else got[:57] + "..."
            raise ValueError(f"line {i}: expected 'SPEAKER: utterance', got {got!r}")
        who, text = t
        turns.append((who, text))
        if ctx is None or participants([w for w, _ in turns]) != ctx.participants:
            ctx = fresh(turns)
        ctx = ctx.turn(who, text.split() if pretokenized else text)
        last = ctx.turns[-1]
        rec: dict[str, Any] = {"dialogue": n, "speaker": who, "text": text, "ok": last.ok,
                               "failed": _failed(ctx.parser, last),
                               "semantics": str(last.semantics),
                               "acts": [str(a) for a in last.acts],
                               "added": [str(r) for r in last.added],
                               "retracted": [str(r) for r in last.retracted]}
        if context:
            rec["context"] = str(ctx.agreed())
        if words:
            rec["words"] = [{"word": w, "ok": ok, "semantics": str(sem)} for w, ok, sem
                            in zip(last.tokens, last.word_ok, last.word_semantics())]
        yield rec


def _failed(parser: Any, turn: Any) -> list[dict[str, Any]]:
    """The words of ``turn`` that failed: ``{"word", "position" (1-based), "unknown"}``."""
    return [{"word": w, "position": i, "unknown": not parser.knows(w)}
            for i, (w, ok) in enumerate(zip(turn.tokens, turn.word_ok), 1) if not ok]


@command("dialogue")
def run_dialogue(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.cli.dialogue_loop import run_loop, terminal_lines

    folder = grammar_folder(args, "dialogue")
    if folder is None:
        return 2
    if not args.json:
        interactive = args.input == "-" and sys.stdin.isatty()
        lines = terminal_lines(sys.stdout) if interactive else input_lines(args.input)
        return run_loop(lines, sys.stdout, sys.stderr, folder, args, interactive)
    status = 0
    try:
        for rec in dialogue_records(input_lines(args.input), folder, args.pretokenized,
                                    not args.minus_cd, not args.no_release, args.order,
                                    args.context, args.words):
            print(json.dumps(rec), flush=True)
            status = max(status, 0 if rec["ok"] else 1)
    except UnicodeDecodeError:
        raise  # worded by the command wrapper, as for every command
    except ValueError as e:  # a line that is not a turn: bad input, not a usage error
        return fail("dialogue", str(e))
    return status
