"""Parity with Java DyLan: our parser against the golden outputs in ../shared/golden/.

For every golden input (utterances and extras; dialogues with --dialogues), feed the
recorded tokens word by word (a failed word is skipped, as DyLan does) and compare:

- per word: the ok flag, and the maximal semantics up to relabelling and field order;
- per input: ok, completeness, and the final semantics (when ok) up to relabelling.

Run: ``.venv/bin/python bench/parity.py [--grammar 2016|2017|2017al] [--limit N] [-v]``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections import Counter
from collections.abc import Iterable, Iterator
from typing import Any

from ds_grammar import Parser
from ttr.errors import TTRError
from ttr.parse import parse as parse_formula
from ttr.alpha import alpha_equivalent

SHARED = os.environ.get("DSTTR_SHARED", os.path.join(os.path.dirname(__file__), "..", "..", "shared"))

GOLDEN = {
    "2016": ("golden_2016.jsonl", "2016-english-ttr-attribute-learning"),
    "2017": ("golden_2017.jsonl", "2017-english-ttr"),
    "2017al": ("golden_2017_attribute_learning.jsonl", "2017-english-ttr-attribute-learning"),
}


def load_golden(shared: str, key: str) -> list[dict[str, Any]]:
    fname, _ = GOLDEN[key]
    with open(os.path.join(shared, "golden", fname), encoding="utf-8") as fh:
        return [json.loads(line) for line in fh if line.strip()]


def grammar_dir(shared: str, key: str) -> str:
    return os.path.join(shared, "dylan-grammars", GOLDEN[key][1])


def same_semantics(ours: Any, theirs: str | None) -> bool:
    if theirs is None or ours is None:
        return (theirs is None) == (ours is None)
    try:
        return alpha_equivalent(ours, parse_formula(theirs))
    except (ValueError, TTRError):
        return False


def compare(parser: Parser, rec: dict[str, Any]) -> dict[str, Any]:
    state = parser.start()
    word_ok = word_sem = 0
    first_bad: str | None = None
    ours_ok = True
    t0 = time.perf_counter()
    for w in rec["words"]:
        state = state.advance(w["word"], speaker=w.get("speaker") or "usr", unknown="fail")
        ours_ok = ours_ok and state.last_ok
        ok_match = state.last_ok == w["ok"]
        sem_match = same_semantics(state.semantics(), w["semantics"])
        word_ok += ok_match
        word_sem += ok_match and sem_match
        if first_bad is None and not (ok_match and sem_match):
            first_bad = (f"{w['word']!r}: ok {state.last_ok} vs {w['ok']}; ours "
                         f"{state.semantics()} vs {w['semantics']}")
    ms = (time.perf_counter() - t0) * 1000
    ok = rec["ok"]
    final_match = ours_ok == rec["ok"] and (
        not rec["ok"] or same_semantics(state.semantics(), rec["final_semantics"]))
    complete_match = state.complete == rec["complete"]
    return {
        "id": rec["id"], "kind": rec["kind"], "n_words": len(rec["words"]),
        "word_ok": word_ok, "word_sem": word_sem,
        "input_pass": final_match and complete_match,
        "ok_match": ours_ok == ok, "final_match": final_match, "complete_match": complete_match,
        "first_bad": first_bad, "ms": ms,
    }


def run(shared: str, key: str, kinds: Iterable[str] = ("utterance", "extra"),
        limit: int | None = None, order: str = "dylan") -> Iterator[dict[str, Any]]:
    parser = Parser(grammar_dir(shared, key), order=order)
    n = 0
    for rec in load_golden(shared, key):
        if rec["kind"] not in kinds:
            continue
        yield compare(parser, rec)
        n += 1
        if limit is not None and n >= limit:
            return


def summary(results: list[dict[str, Any]]) -> dict[str, Any]:
    by_kind: Counter[str] = Counter()
    pass_kind: Counter[str] = Counter()
    words = sum(r["n_words"] for r in results)
    for r in results:
        by_kind[r["kind"]] += 1
        pass_kind[r["kind"]] += r["input_pass"]
    return {
        "inputs": len(results),
        "input_pass": sum(r["input_pass"] for r in results),
        "ok_match": sum(r["ok_match"] for r in results),
        "final_match": sum(r["final_match"] for r in results),
        "complete_match": sum(r["complete_match"] for r in results),
        "words": words,
        "word_ok": sum(r["word_ok"] for r in results),
        "word_sem": sum(r["word_sem"] for r in results),
        "by_kind": {k: f"{pass_kind[k]}/{by_kind[k]}" for k in by_kind},
    }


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
