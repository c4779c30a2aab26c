"""``dsttr parse``: parse an utterance word by word (no logic here: arguments, call, print).

``dsttr parse "this is a red square" [--grammar DIR] [--order dylan|oldest-first] [--json]
[--pretokenized] [--trace] [--tree] [--svg DIR] [--derivation] [--explain]``; with ``-``
for the sentence, one utterance per standard-input line (batch: the grammar is loaded
once; with ``--json`` one JSON object per line, written as each line is read).

- ``--tree``: the final tree as an indented text tree (with ``--trace``: after every word;
  ``--trace`` alone prints the one-line tree);
- ``--svg DIR``: one SVG picture of the tree after every word, ``DIR/01-this.svg``...
  (``DIR/001-01-this.svg`` for the lines of standard input);
- ``--derivation``: for every word, the computational actions that fired and the lexical
  entry applied, with its place in the grammar files;
- ``--explain``: for every word that fails, each of its lexical entries and where it
  stopped (the first IF condition that failed, at which node).

With ``--json`` the last two add ``derivation`` and ``explain`` lists to each object.
Unknown and unparsable words fail and are skipped (as in DyLan). Exit 0 when every word
parsed, 1 when some word was rejected (or the input, the grammar or the file system
failed: one line on stderr), 2 on usage errors.

Registered by ``tutoring/cli.py`` (``register(subparsers)``).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import time
from typing import Any

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.cli.common import (
    add_grammar_arguments,
    command,
    fail,
    grammar_folder,
    input_lines,
    settle_heap,
    summary,
    write_file,
)

__all__ = ["DEFAULT_GRAMMAR", "register", "run_parse", "svg_name"]


def register(subparsers: Any) -> None:
    """Add ``parse`` to the ``dsttr`` sub-commands."""
    p = subparsers.add_parser(
        "parse",
        help="parse an utterance word by word (DS-TTR semantics after every word)",
        description="Parse with a DyLan-format grammar folder; prints the semantics after "
        "each word, the final tree and timing (or the JSON contract with --json).",
    )
    p.add_argument("sentence", help="the utterance, or - to read one per line from stdin")
    add_grammar_arguments(p, order=True)
    p.add_argument("--json", action="store_true", help="print the JSON contract")
    p.add_argument("--trace", action="store_true", help="print the tree after every word")
    p.add_argument("--tree", action="store_true",
                   help="print the tree as an indented text tree (the final one; after "
                   "every word with --trace)")
    p.add_argument("--svg", metavar="DIR",
                   help="write an SVG picture of the tree after every word into DIR")
    p.add_argument("--derivation", action="store_true",
                   help="for every word, the lexical entry used (file:line) and the "
                   "computational actions that fired")
    p.add_argument("--explain", action="store_true",
                   help="for every word that fails, each lexical entry tried and the first "
                   "IF condition that failed")
    p.add_argument("--pretokenized", action="store_true",
                   help="the input is whitespace-separated tokens, fed as they are")
    p.add_argument("--speaker", default="usr", help="speaker of the utterance (default usr)")
    p.set_defaults(func=run_parse)


def svg_name(index: int, word: str, width: int, line: int | None = None) -> str:
    """The file name of the picture after the ``index``-th word.

    >>> svg_name(3, "red", 1), svg_name(4, "?", 1, line=7)
    ('03-red.svg', '007-04-_.svg')
    """
    safe = re.sub(r"[^\w-]", "_", word, flags=re.ASCII)[:40] or "_"
    head = "" if line is None else f"{line:03d}-"
    return f"{head}{index:0{max(width, 2)}d}-{safe}.svg"


class _Run:
    """One invocation: the parser, where its actions come from, and the outputs asked for."""

    def __init__(self, args: argparse.Namespace, folder: str) -> None:
        from ds_grammar.grammar.folder import Parser
        from ds_grammar.grammar.loader import load_grammar
        from ds_grammar.grammar.sources import Sources

        self.args = args
        wants_sources = args.derivation or args.explain
        grammar = load_grammar(folder) if wants_sources else None
        self.sources = Sources.of(grammar) if grammar is not None else None
        self.parser = Parser(grammar if grammar is not None else folder, order=args.order)
        settle_heap()

    def picture(self, tree: Any, name: str, caption: str) -> None:
        from ds_grammar.engine.display.svg import tree_svg

        write_file(os.path.join(self.args.svg, name), tree_svg(tree, caption))

    def derivation(self, tokens: list[str]) -> list[str]:
        from ds_grammar.engine.derivation import derivation_lines, derive

        return derivation_lines(derive(self.parser, tokens, self.args.speaker), self.sources)

    def explanation(self, state: Any, word: str) -> Any:
        from ds_grammar.engine.explain import explain

        return explain(self.parser, state, word, self.args.speaker)


@command("parse")
def run_parse(args: argparse.Namespace) -> int:
    # the library is imported here, not at the top, so that ``dsttr --help`` stays fast
    from ds_grammar.engine.tokenize import tokenize

    folder = grammar_folder(args, "parse")
    if folder is None:
        return 2
    if args.svg is not None:
        if os.path.exists(args.svg) and not os.path.isdir(args.svg):
            return fail("parse", f"--svg {args.svg}: not a folder")
        os.makedirs(args.svg, exist_ok=True)
    run = _Run(args, folder)
    batch = args.sentence == "-"
    lines = input_lines("-") if batch else iter([args.sentence])
    status = 0
    for n, text in enumerate(lines, 1):
        if batch and not text.strip():
            continue
        tokens = text.split() if args.pretokenized else tokenize(text)
        line = n if batch else None
        one = _json_utterance if args.json else _text_utterance
        status = max(status, one(run, text, tokens, line))
        sys.stdout.flush()
    return status


def _json_utterance(run: _Run, text: str, tokens: list[str], line: int | None) -> int:
    from ds_grammar.dialogue.speech_acts import acts_of_state
    from ds_grammar.engine.derivation import derive, fired_text

    args, parser = run.args, run.parser
    state = parser.start()
    words: list[dict[str, Any]] = []
    explained: list[dict[str, Any]] = []
    for i, w in enumerate(tokens, 1):
        new = state.advance(w, speaker=args.speaker, unknown="fail")
        words.append({"word": w, "ok": new.last_ok, "semantics": str(new.semantics()),
                      "complete": new.complete})
        if args.svg is not None:
            run.picture(new.tree, svg_name(i, w, len(str(len(tokens))), line), _caption(i, w, new))
        if not new.last_ok and args.explain:
            explained.append(_explanation_json(run, run.explanation(state, w)))
        state = new
    _report_unknown(parser, tokens, [w["ok"] for w in words])
    ok = all(w["ok"] for w in words)
    out: dict[str, Any] = {"text": text, "tokens": list(tokens), "words": words, "ok": ok,
                           "final": str(state.semantics()) if ok else None,
                           "complete": state.complete,
                           "acts": [str(a) for a in acts_of_state(state)]}
    if args.derivation:
        d = derive(parser, tokens, args.speaker)
        out["derivation"] = [
            {"word": s.word, "ok": s.ok, "entry": s.entry.name if s.entry else None,
             "source": run.sources.entry(s.word, s.index) if run.sources and s.index is not None
             else None,
             "actions": fired_text(s.fired) if s.entry else None} for s in d.steps]
    if args.explain:
        out["explain"] = explained
    print(json.dumps(out))
    return 0 if ok else 1


def _explanation_json(run: _Run, why: Any) -> dict[str, Any]:
    from ds_grammar.engine.derivation import fired_text

    return {"word": why.word, "unknown": why.unknown, "close": list(why.close),
            "left_out": list(run.sources.left_out(why.word)) if run.sources else [],
            "entries": [{"entry": a.entry.name,
                         "source": run.sources.entry(why.word, a.index) if run.sources else None,
                         "actions": fired_text(a.fired),
                         "failure": None if a.failure is None else str(a.failure)}
                        for a in why.entries]}


def _report_unknown(parser: Any, tokens: list[str], word_ok: list[bool]) -> None:
    """One line on standard error for the utterance's words the lexicon lacks (each named
    once, however often it occurs)."""
    unknown = [repr(w) for w, ok in zip(tokens, word_ok) if not ok and not parser.knows(w)]
    if unknown:
        many = "s" if len(set(unknown)) > 1 else ""
        fail("parse", f"unknown word{many} {summary(unknown)}")


def _caption(i: int, word: str, state: Any) -> str:
    failed = "" if state.last_ok else " (failed: the tree is unchanged)"
    return f"{i}. after {word!r}{failed}"


def _text_utterance(run: _Run, text: str, tokens: list[str], line: int | None) -> int:
    from ds_grammar.engine.display.text import tree_text
    from ds_grammar.engine.explain import explanation_lines

    args, parser = run.args, run.parser
    status = 0
    t0 = time.perf_counter()
    state = parser.start()
    word_ok = []
    for i, w in enumerate(tokens, 1):
        new = state.advance(w, speaker=args.speaker, unknown="fail")
        print(f"{'ok  ' if new.last_ok else 'FAIL'} {w:12} {new.semantics()}")
        if args.trace:
            shown = tree_text(new.tree) if args.tree else str(new.tree)
            print("\n".join("     " + row for row in shown.split("\n")))
        if args.svg is not None:
            run.picture(new.tree, svg_name(i, w, len(str(len(tokens))), line), _caption(i, w, new))
        word_ok.append(new.last_ok)
        if not new.last_ok:
            status = 1
            if args.explain:
                why = run.explanation(state, w)
                left_out = run.sources.left_out(w) if run.sources is not None else ()
                print("\n".join("     " + row
                                 for row in explanation_lines(why, run.sources, left_out)))
        state = new
    ms = (time.perf_counter() - t0) * 1000
    _report_unknown(parser, tokens, word_ok)
    if args.tree and not args.trace:
        clauses = list(state.first.context) + [state.tree]
        for k, tree in enumerate(clauses, 1):
            print(f"final tree{f' (clause {k} of {len(clauses)})' if len(clauses) > 1 else ''}:")
            print(tree_text(tree))
    else:
        print(f"final tree: {state.tree}")
    print(f"complete: {state.complete}  ({len(tokens)} words, {ms:.1f} ms)")
    if args.derivation:
        print("derivation:")
        print("\n".join(run.derivation(list(tokens))))
    return status
