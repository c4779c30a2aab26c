"""Benchmark: milliseconds per word, our DS parser against the ``dynamicsyntax`` peer.

Both parse the same golden inputs (utterances and extras of ../shared/golden) with the same
DyLan grammar folder, word by word; ours computes the maximal semantics after every word,
the peer only parses. One warm-up pass each, then a timed pass. Prints median and p90
ms/word for each and the ratio (peer / ours).

Run: ``.venv/bin/python bench/ds_parse.py [--grammar 2017] [--n 60] [--peer-n 20]``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from typing import Any

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("DSTTR_SHARED", os.path.join(HERE, "..", "..", "shared"))
ORDER = "oldest-first"
GOLDEN = {
    "2016": ("golden_2016.jsonl", "2016-english-ttr-attribute-learning"),
    "2017": ("golden_2017.jsonl", "2017-english-ttr"),
    "2017al": ("golden_2017_attribute_learning.jsonl", "2017-english-ttr-attribute-learning"),
}


def inputs(key: str, n: int) -> list[list[str]]:
    with open(os.path.join(SHARED, "golden", GOLDEN[key][0]), encoding="utf-8") as fh:
        recs = [json.loads(line) for line in fh if line.strip()]
    toks = [[w["word"] for w in r["words"]] for r in recs if r["kind"] in ("utterance", "extra")]
    step = max(1, len(toks) // n)
    return toks[::step][:n]


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))]


def ours(folder: str, sents: list[list[str]]) -> list[float]:
    from ds_grammar.parser import Parser

    times: list[float] = []
    for rep in range(2):
        parser = Parser(folder, order=ORDER)  # grammar cached after the first load
        parser._closures.clear()
        parser._runs.clear()
        for toks in sents:
            state = parser.start()
            for w in toks:
                t0 = time.perf_counter()
                state = state.advance(w, unknown="fail")
                state.semantics()
                if rep:
                    times.append((time.perf_counter() - t0) * 1000)
    return times


def peer(folder: str, sents: list[list[str]], budget_s: float) -> list[float]:
    from dylan.nlp.types import utterance_from_text
    from dylan.parser.interactive_context_parser import InteractiveContextParser

    parser = InteractiveContextParser(folder, log_level="off")
    times: list[float] = []
    for rep in range(2):
        for toks in sents:
            parser.init()
            parser.new_sentence()
            utt = utterance_from_text("usr", " ".join(toks))
            start = time.perf_counter()
            for uw in utt.words:
                t0 = time.perf_counter()
                parser.parse_word(uw)
                if rep:
                    times.append((time.perf_counter() - t0) * 1000)
                if time.perf_counter() - start > budget_s:
                    break
    return times


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grammar", choices=sorted(GOLDEN), action="append")
    ap.add_argument("--n", type=int, default=60, help="inputs for our parser")
    ap.add_argument("--peer-n", type=int, default=20, help="inputs for the peer (slow)")
    ap.add_argument("--budget", type=float, default=15.0, help="peer seconds per input")
    ap.add_argument("--order", choices=["newest-first", "oldest-first"], default="oldest-first")
    args = ap.parse_args(argv)
    global ORDER
    ORDER = args.order
    if not os.path.isdir(os.path.join(SHARED, "golden")):
        print(f"no golden folder under {SHARED}", file=sys.stderr)
        return 2
    for key in args.grammar or ["2016", "2017"]:
        folder = os.path.join(SHARED, "dylan-grammars", GOLDEN[key][1])
        sents = inputs(key, args.n)
        a = ours(folder, sents)
        line: dict[str, Any] = {
            "grammar": key, "order": ORDER, "words": len(a),
            "ours_median_ms": round(statistics.median(a), 3), "ours_p90_ms": round(pct(a, 0.9), 3),
        }
        try:
            if args.peer_n <= 0:
                raise ImportError("skipped (--peer-n 0)")
            psents = sents[: args.peer_n]
            b = peer(folder, psents, args.budget)
            a_same = ours(folder, psents)
            line.update({
                "peer_words": len(b),
                "peer_median_ms": round(statistics.median(b), 3), "peer_p90_ms": round(pct(b, 0.9), 3),
                "ours_median_ms_same_inputs": round(statistics.median(a_same), 3),
                "ratio_median": round(statistics.median(b) / statistics.median(a_same), 1),
                "ratio_total": round(sum(b) / max(1e-9, sum(a_same[: len(b)])), 1),
            })
        except ImportError as e:  # peer not installed
            line["peer"] = f"unavailable: {e}"
        print(json.dumps(line))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
