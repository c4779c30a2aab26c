"""``dsttr parse``: parse an utterance word by word (no logic here: arguments, call, print).

``dsttr parse "this is a red square" [--grammar DIR] [--trace] [--json] [--pretokenized]``;
with ``-`` for the sentence, one utterance per standard-input line (batch: the grammar is
loaded once; with ``--json`` one JSON object per line). Exit 0 when every word parsed,
1 when some word was rejected (or is unknown), 2 on usage errors.

Registered by ``tutoring/cli.py`` (``register(subparsers)``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any

from ds_grammar import DEFAULT_GRAMMAR

__all__ = ["DEFAULT_GRAMMAR", "register", "run_parse"]



def register(subparsers: Any) -> None:
    """Add ``parse`` to the ``dsttr`` sub-commands."""
    p = subparsers.add_parser(
        "parse",
        help="parse an utterance word by word (DS-TTR semantics after every word)",
        description="Parse with a DyLan-format grammar folder; prints the semantics after "
        "each word, the final tree and timing (or the JSON contract with --json).",
    )
    p.add_argument("sentence", help="the utterance, or - to read one per line from stdin")
    p.add_argument("--grammar", metavar="DIR", help="grammar folder (default: lexicon/english)")
    p.add_argument("--json", action="store_true", help="print the JSON contract")
    p.add_argument("--trace", action="store_true", help="print the tree after every word")
    p.add_argument("--pretokenized", action="store_true",
                   help="the input is whitespace-separated tokens, fed as they are")
    p.add_argument("--speaker", default="usr", help="speaker of the utterance (default usr)")
    p.set_defaults(func=run_parse)


def run_parse(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.dialogue.speech_acts import acts_of_state
    from ds_grammar.engine.parser import UnknownWord
    from ds_grammar.engine.tokenize import tokenize
    from ds_grammar.errors import GrammarError
    from ds_grammar.grammar.folder import Parser

    folder = args.grammar or DEFAULT_GRAMMAR
    if not os.path.isdir(folder):
        print(f"dsttr parse: no grammar folder {folder!r} (use --grammar DIR)", file=sys.stderr)
        return 2
    try:
        parser = Parser(folder)
    except GrammarError as e:
        print(e, file=sys.stderr)
        return 1
    lines = sys.stdin.read().splitlines() if args.sentence == "-" else [args.sentence]
    status = 0
    for text in lines:
        if args.sentence == "-" and not text.strip():
            continue
        tokens = text.split() if args.pretokenized else tokenize(text)
        unknown = [w for w in tokens if w not in parser.grammar.lexicon and not parser.knows(w)]
        t0 = time.perf_counter()
        if args.json:
            result = parser.parse(tokens, speaker=args.speaker, unknown="fail")
            out = result.to_json(text)
            out["acts"] = [str(a) for a in acts_of_state(result.state)]
            print(json.dumps(out))
            for w in unknown:
                print(f"dsttr parse: unknown word {w!r}", file=sys.stderr)
            status = max(status, 0 if result.ok else 1)
            continue
        try:
            state = parser.start()
            for w in tokens:
                state = state.advance(w, speaker=args.speaker)
                mark = "ok  " if state.last_ok else "FAIL"
                print(f"{mark} {w:12} {state.semantics()}")
                if args.trace:
                    print(f"     {state.tree}")
                if not state.last_ok:
                    status = 1
        except UnknownWord as e:
            print(e, file=sys.stderr)
            status = 1
            continue
        ms = (time.perf_counter() - t0) * 1000
        print(f"final tree: {state.tree}")
        print(f"complete: {state.complete}  ({len(tokens)} words, {ms:.1f} ms)")
    return status
