"""Benchmark: milliseconds per word, our DS parser against the ``dynamicsyntax`` peer.

Both parse the same golden inputs (utterances and extras of ../shared/golden) with the same
DyLan grammar folder, word by word; ours computes the maximal semantics after every word,
the peer only parses. One warm-up pass each, then a timed pass (ours starts it cold: a new
parser and its memos cleared, so nothing learnt in the warm-up is reused). Prints median,
p90, p99, worst and total ms/word for each (wall clock; ours also in CPU time, steadier on a
loaded machine) and the ratios (peer / ours) over the words both timed; and, over every
golden utterance and extra, our total time against Java DyLan's recorded per-word times on
the same words (``ratio_java_total``: wall clock, ``ratio_java_cpu_total``: CPU; Java's
were recorded on an idle 2-core machine, ours share theirs with other work). An input on which
the peer raises (``RecursionError`` on one 2017 input) counts its words up to the error
and is reported in ``peer_errors``.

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
    toks = [[w for w, _ in r] for r in golden_words(key)]
    step = max(1, len(toks) // n)
    return toks[::step][:n]


def golden_words(key: str) -> list[list[tuple[str, float]]]:
    """Every golden utterance and extra of ``key``: its words with Java DyLan's recorded ms."""
    with open(os.path.join(SHARED, "golden", GOLDEN[key][0]), encoding="utf-8") as fh:
        recs = [json.loads(line) for line in fh if line.strip()]
    return [[(w["word"], float(w.get("ms") or 0.0)) for w in r["words"]]
            for r in recs if r["kind"] in ("utterance", "extra")]


def against_java(folder: str, key: str) -> dict[str, Any]:
    """Our total time over every golden utterance and extra (a timed pass after a warm-up,
    cold memos) against Java DyLan's recorded per-word times on the same words."""
    recs = golden_words(key)
    sents = [[w for w, _ in r] for r in recs]
    java = sum(ms for r in recs for _, ms in r)
    wall, cpu = ours(folder, sents)
    return {"java_words": sum(len(r) for r in recs), "java_recorded_total_ms": round(java, 1),
            "ours_all_total_ms": round(sum(wall.values()), 1),
            "ours_all_cpu_total_ms": round(sum(cpu.values()), 1),
            "ratio_java_total": round(java / max(1e-9, sum(wall.values())), 1),
            "ratio_java_cpu_total": round(java / max(1e-9, sum(cpu.values())), 1)}


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))]


Key = tuple[int, int]  # (input, word)


def clear_memos() -> None:
    """Forget what every module-level memo learnt (:func:`ttr.memo.clear_caches`)."""
    from ttr.memo import clear_caches

    clear_caches()


def ours(folder: str, sents: list[list[str]]) -> tuple[dict[Key, float], dict[Key, float]]:
    """Wall and CPU ms per word of the timed pass."""
    from ds_grammar import Parser
    from ds_grammar.cli.common import settle_heap

    wall: dict[Key, float] = {}
    cpu: dict[Key, float] = {}
    for rep in range(2):
        parser = Parser(folder, order=ORDER)  # grammar cached after the first load
        settle_heap()  # as `dsttr parse` does once its grammar is loaded
        parser._closures.clear()
        parser._runs.clear()
        clear_memos()
        for i, toks in enumerate(sents):
            state = parser.start()
            for j, w in enumerate(toks):
                t0, c0 = time.perf_counter(), time.process_time()
                state = state.advance(w, unknown="fail")
                state.semantics()
                if rep:
                    wall[i, j] = (time.perf_counter() - t0) * 1000
                    cpu[i, j] = (time.process_time() - c0) * 1000
    return wall, cpu


def peer(folder: str, sents: list[list[str]],
         budget_s: float) -> tuple[dict[Key, float], dict[Key, float], int]:
    """Wall and CPU ms per word of the timed pass, and the inputs on which the peer raised."""
    from dylan.nlp.types import utterance_from_text
    from dylan.parser.interactive_context_parser import InteractiveContextParser

    parser = InteractiveContextParser(folder, log_level="off")
    times: dict[Key, float] = {}
    cpu: dict[Key, float] = {}
    errors = 0
    for rep in range(2):
        for i, toks in enumerate(sents):
            parser.init()
            parser.new_sentence()
            utt = utterance_from_text("usr", " ".join(toks))
            start = time.perf_counter()
            for j, uw in enumerate(utt.words):
                t0, c0 = time.perf_counter(), time.process_time()
                try:
                    parser.parse_word(uw)
                except RecursionError:
                    errors += rep
                    break
                if rep:
                    times[i, j] = (time.perf_counter() - t0) * 1000
                    cpu[i, j] = (time.process_time() - c0) * 1000
                if time.perf_counter() - start > budget_s:
                    break
    return times, cpu, errors


def stats(prefix: str, xs: list[float]) -> dict[str, float]:
    return {
        f"{prefix}_median_ms": round(statistics.median(xs), 3), f"{prefix}_p90_ms": round(pct(xs, 0.9), 3),
        f"{prefix}_p99_ms": round(pct(xs, 0.99), 3), f"{prefix}_worst_ms": round(max(xs), 1),
        f"{prefix}_total_ms": round(sum(xs), 1),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grammar", choices=sorted(GOLDEN), action="append")
    ap.add_argument("--n", type=int, default=60, help="inputs for our parser")
    ap.add_argument("--peer-n", type=int, default=20, help="inputs for the peer (slow)")
    ap.add_argument("--budget", type=float, default=15.0, help="peer seconds per input")
    ap.add_argument("--order", choices=["dylan", "oldest-first"], default="oldest-first")
    args = ap.parse_args(argv)
    global ORDER
    ORDER = args.order
    if not os.path.isdir(os.path.join(SHARED, "golden")):
        print(f"no golden folder under {SHARED}", file=sys.stderr)
        return 2
    for key in args.grammar or ["2016", "2017"]:
        folder = os.path.join(SHARED, "dylan-grammars", GOLDEN[key][1])
        sents = inputs(key, args.n)
        wall, cpu = ours(folder, sents)
        worst = max(wall, key=wall.__getitem__)
        line: dict[str, Any] = {
            "grammar": key, "order": ORDER, "words": len(wall),
            **stats("ours", list(wall.values())), **stats("ours_cpu", list(cpu.values())),
            "ours_worst_word": f"{' '.join(sents[worst[0]])!r} word {worst[1]}",
            **against_java(folder, key),
        }
        try:
            if args.peer_n <= 0:
                raise ImportError("skipped (--peer-n 0)")
            psents = sents[: args.peer_n]
            b, b_cpu, errors = peer(folder, psents, args.budget)
            a_same, a_cpu = ours(folder, psents)
            common = [k for k in b if k in a_same]
            pb, pa = [b[k] for k in common], [a_same[k] for k in common]
            cb, ca = [b_cpu[k] for k in common], [a_cpu[k] for k in common]
            line.update({
                "peer_words": len(b), "peer_errors": errors,
                **stats("peer", list(b.values())), **stats("peer_cpu", list(b_cpu.values())),
                "ours_median_ms_same_inputs": round(statistics.median(pa), 3),
                "ours_total_ms_same_inputs": round(sum(pa), 1),
                "ratio_median": round(statistics.median(pb) / statistics.median(pa), 1),
                "ratio_total": round(sum(pb) / max(1e-9, sum(pa)), 1),
                "ratio_cpu_median": round(statistics.median(cb) / max(1e-9, statistics.median(ca)), 1),
                "ratio_cpu_total": round(sum(cb) / max(1e-9, sum(ca)), 1),
            })
        except ImportError as e:  # peer not installed
            line["peer"] = f"unavailable: {e}"
        print(json.dumps(line))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
