"""Parity with Java DyLan: our parser against the golden outputs in ../shared/golden/.

For every golden input (utterances and extras; dialogues with --dialogues), feed the
recorded tokens word by word (a failed word is skipped, as DyLan does) and compare:

- per word: the ok flag, and the maximal semantics up to relabelling and field order;
- per input: ok, completeness, and the final semantics (when ok) up to relabelling.

Run: ``.venv/bin/python bench/parity.py [--grammar 2016|2017|2017al] [--limit N] [-v]``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Iterable, Iterator
from typing import Any

from ds_grammar import Parser
from ds_grammar.dialogue.golden import GOLDEN, compare_input, grammar_dir, load_golden, summary

SHARED = os.environ.get("DSTTR_SHARED", os.path.join(os.path.dirname(__file__), "..", "..", "shared"))


def run(shared: str, key: str, kinds: Iterable[str] = ("utterance", "extra"),
        limit: int | None = None, order: str = "dylan") -> Iterator[dict[str, Any]]:
    parser = Parser(grammar_dir(shared, key), order=order)
    n = 0
    for rec in load_golden(shared, key):
        if rec["kind"] not in kinds:
            continue
        yield compare_input(parser, rec)
        n += 1
        if limit is not None and n >= limit:
            return


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grammar", choices=sorted(GOLDEN), action="append")
    ap.add_argument("--shared", default=SHARED)
    ap.add_argument("--limit", type=int)
    ap.add_argument("--dialogues", action="store_true")
    ap.add_argument("-v", "--verbose", action="store_true")
    ap.add_argument("--order", choices=["dylan", "oldest-first"], default="dylan",
                    help="the parser's search order (dylan is DyLan's)")
    args = ap.parse_args(argv)
    if not os.path.isdir(os.path.join(args.shared, "golden")):
        print(f"no golden folder under {args.shared}", file=sys.stderr)
        return 2
    kinds = ("utterance", "extra", "dialogue") if args.dialogues else ("utterance", "extra")
    for key in args.grammar or sorted(GOLDEN):
        t0 = time.perf_counter()
        results = list(run(args.shared, key, kinds, args.limit, args.order))
        s = summary(results)
        dt = time.perf_counter() - t0
        print(f"{key} [{args.order}]: inputs {s['input_pass']}/{s['inputs']} "
              f"({100 * s['input_pass'] / max(1, s['inputs']):.1f}%) "
              f"[ok {s['ok_match']}, final {s['final_match']}, complete {s['complete_match']}] "
              f"words ok {s['word_ok']}/{s['words']} sem {s['word_sem']}/{s['words']} "
              f"({100 * s['word_sem'] / max(1, s['words']):.1f}%) by kind {s['by_kind']} "
              f"in {dt:.1f}s")
        if args.verbose:
            for r in results:
                if not r["input_pass"] or r["word_sem"] < r["n_words"]:
                    print(f"  {r['id']}: pass={r['input_pass']} ok={r['ok_match']} "
                          f"final={r['final_match']} complete={r['complete_match']} :: {r['first_bad']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
