"""``dsttr generate`` and ``dsttr dialogue`` (no logic here: arguments, call, print).

``dsttr generate "<record type>" [--grammar DIR] [--minus-cd]`` prints the generated
words; ``dsttr generate --json -`` reads one record type (DyLan notation) per line and
writes ``{"goal", "ok", "words", "text", "semantics"}`` per line. Exit 1 when some goal has
no sentence (the reason on stderr).

``dsttr dialogue [--grammar DIR] [--pretokenized] [--minus-cd] [--json] -`` reads turns
``SPEAKER: utterance`` (a blank line starts a new dialogue). With ``--json`` it writes one
object per turn: ``{"dialogue", "speaker", "text", "ok", "semantics", "context", "acts"}``;
without, it is an interactive loop printing each word's semantics, the context record
type and the inferred acts. The participants of a dialogue are its first two speakers
(``T``/``L`` until they are known).

Register with ``register(subparsers)``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Iterable, Iterator
from typing import Any, TextIO

from ds_grammar import DEFAULT_GRAMMAR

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
    g.add_argument("--grammar", metavar="DIR", help="grammar folder (default: lexicon/english)")
    g.add_argument("--json", action="store_true", help="one JSON object per goal")
    g.add_argument("--minus-cd", action="store_true", help="-CD: full sentences only")
    g.add_argument("--max-states", type=int, default=8000, help="parser steps at most")
    g.set_defaults(func=run_generate)

    d = subparsers.add_parser(
        "dialogue",
        help="parse dialogue turns 'SPEAKER: utterance' in one context",
        description="Parse turns word by word in one dialogue context; show each word's "
        "semantics, the jointly established record type and the speech acts.",
    )
    d.add_argument("input", nargs="?", default="-", help="- (standard input, the default)")
    d.add_argument("--grammar", metavar="DIR", help="grammar folder (default: lexicon/english)")
    d.add_argument("--json", action="store_true", help="one JSON object per turn")
    d.add_argument("--pretokenized", action="store_true",
                   help="utterances are whitespace-separated tokens, fed as they are")
    d.add_argument("--minus-cd", action="store_true",
                   help="-CD: only full sentences are accepted")
    d.add_argument("--no-release", action="store_true",
                   help="do not parse the release-turn word <rt> after each turn")
    d.set_defaults(func=run_dialogue)


def _folder(args: argparse.Namespace, cmd: str) -> str | None:
    folder = args.grammar or DEFAULT_GRAMMAR
    if not os.path.isdir(folder):
        print(f"dsttr {cmd}: no grammar folder {folder!r} (use --grammar DIR)", file=sys.stderr)
        return None
    return folder


# ------------------------------------------------------------------ generate


def run_generate(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.dialogue.context import parser_for
    from ds_grammar.errors import GrammarError
    from ds_grammar.generation.generator import NoSentence, generate
    from ttr.errors import TTRError

    folder = _folder(args, "generate")
    if folder is None:
        return 2
    try:
        parser_for(folder, ("usr", "sys"))
    except GrammarError as e:
        print(e, file=sys.stderr)
        return 1
    goals = [ln for ln in sys.stdin.read().splitlines() if ln.strip()] if args.goal == "-" \
        else [args.goal]
    status = 0
    for text in goals:
        out: dict[str, Any] = {"goal": text, "ok": False, "words": [], "text": None,
                               "semantics": None}
        try:
            r = generate(text, None, grammar=folder, speaker="usr", max_states=args.max_states,
                         full_sentences=args.minus_cd)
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


def split_turn(line: str) -> tuple[str, str] | None:
    """``"T: what is this?"`` -> ``("T", "what is this?")``; None if there is no speaker.

    >>> split_turn("L:  a square")
    ('L', 'a square')
    >>> split_turn("no speaker here") is None
    True
    """
    head, sep, rest = line.partition(":")
    if not sep or not head.strip() or " " in head.strip():
        return None
    return head.strip(), rest.strip()


def _dialogues(lines: Iterable[str]) -> Iterator[list[tuple[int, str, str]]]:
    block: list[tuple[int, str, str]] = []
    for i, line in enumerate(lines, 1):
        if not line.strip():
            if block:
                yield block
            block = []
            continue
        t = split_turn(line.rstrip("\n"))
        if t is None:
            raise ValueError(f"line {i}: expected 'SPEAKER: utterance', got {line.strip()!r}")
        block.append((i, t[0], t[1]))
    if block:
        yield block


def _participants(block: list[tuple[int, str, str]]) -> tuple[str, ...]:
    seen: list[str] = []
    for _, who, _ in block:
        if who not in seen:
            seen.append(who)
    if len(seen) == 2:
        return tuple(seen)
    if len(seen) < 2:
        return tuple(seen + [p for p in ("T", "L") if p not in seen][: 2 - len(seen)])
    return tuple(seen)


def dialogue_records(lines: Iterable[str], grammar: str, pretokenized: bool = False,
                     cd: bool = True, release: bool = True) -> Iterator[dict[str, Any]]:
    """The ``--json`` records of ``dsttr dialogue`` for the input lines."""
    from ds_grammar.dialogue.context import DialogueContext

    for n, block in enumerate(_dialogues(lines)):
        ctx = DialogueContext.new(grammar, _participants(block), cd=cd, release_turns=release)
        for _, who, text in block:
            ctx = ctx.turn(who, text.split() if pretokenized else text)
            t = ctx.turns[-1]
            yield {"dialogue": n, "speaker": who, "text": text, "ok": t.ok,
                   "semantics": str(t.semantics), "context": str(ctx.agreed()),
                   "acts": list(t.acts)}


def run_dialogue(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.errors import GrammarError

    folder = _folder(args, "dialogue")
    if folder is None:
        return 2
    if args.input != "-":
        print("dsttr dialogue: read turns from standard input (-)", file=sys.stderr)
        return 2
    try:
        if args.json:
            status = 0
            for rec in dialogue_records(sys.stdin, folder, args.pretokenized,
                                        not args.minus_cd, not args.no_release):
                print(json.dumps(rec), flush=True)
                status = max(status, 0 if rec["ok"] else 1)
            return status
        return _interactive(sys.stdin, sys.stdout, folder, args)
    except GrammarError as e:
        print(e, file=sys.stderr)
        return 1
    except ValueError as e:
        print(f"dsttr dialogue: {e}", file=sys.stderr)
        return 2


def _interactive(inp: TextIO, out: TextIO, folder: str, args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.dialogue.context import DialogueContext

    tty = inp.isatty()
    ctx = DialogueContext.new(folder, ("T", "L"), cd=not args.minus_cd,
                              release_turns=not args.no_release)
    status = 0
    if tty:
        print("turns as 'T: what is this?' / 'L: a square'; a blank line starts a new "
              "dialogue; Ctrl-D ends", file=out)
    while True:
        if tty:
            out.write("> ")
            out.flush()
        line = inp.readline()
        if not line:
            return status
        if not line.strip():
            ctx = DialogueContext.new(folder, ("T", "L"), cd=not args.minus_cd,
                                      release_turns=not args.no_release)
            print("-- new dialogue", file=out)
            continue
        t = split_turn(line)
        if t is None:
            print("expected 'SPEAKER: utterance'", file=sys.stderr)
            status = 1
            continue
        who, text = t
        if who not in ctx.participants:
            print(f"(speaker {who!r} is neither of {ctx.participants}: no addressee)", file=out)
        ctx = ctx.turn(who, text.split() if args.pretokenized else text)
        turn = ctx.turns[-1]
        for w, ok, sem in zip(turn.tokens, turn.word_ok, turn.word_semantics()):
            print(f"  {'ok  ' if ok else 'FAIL'} {w:12} {sem}", file=out)
        if not turn.accepted:
            print("  (-CD: not a full sentence; not accepted)", file=out)
        print(f"  context: {ctx.agreed()}", file=out)
        print(f"  acts:    {', '.join(turn.acts) if turn.acts else '-'}", file=out)
        if not turn.ok:
            status = 1
