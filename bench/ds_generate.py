"""Generation benchmark: round trip and speed of ``ds_grammar.generation.generator`` on our grammar.

Utterances: every utterance our grammar (lexicon/english/) parses among those its tests
parse (lexicon/english/test-utterances.txt) and the BURCHAK templates (one filling per
template, filled as bench/burchak_coverage.py does). For each: the goal is the final semantics of its parse;
generate from a fresh state, worded as lexicon/english's example utterances prefer; the
round trip holds when the generated words parse back to a record type equivalent to the
goal (subtype both ways up to relabelling). Prints the round-trip rate (target 100%), how
often the sentence is no longer than the original (the others are longer by the article
or the conventional question the wording prefers: "this is red square" becomes "this is a
red square"), median / p90 generation ms per utterance (targets: median <= 10 ms, p90 <=
50 ms) and, as the peer measured in the same run, the median ms to parse the original
utterance (the ratio says how many parses one generation costs). Times are CPU time
(``time.process_time``: the machine is shared); the wall-clock median is printed beside it.

``--context`` also times generating study moves in a dialogue context (+CD and -CD), cold
and from the cache (``ds_grammar.generation.generator.generate`` keys its results by the context's
turns, so a new dialogue reaching the same point pays nothing).

``--dylan`` also generates with DyLan's 2017 grammar (``../shared/dylan-grammars``), worded
by the BURCHAK utterances (``--corpus``: its dialogues and slot values), for the same
utterances where that grammar parses them: the generator knows no particular grammar.

Run: ``.venv/bin/python bench/ds_generate.py [--limit N] [--failures N] [--corpus DIR]
[--warm] [--context] [--dylan]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from ds_grammar.dialogue.context import parser_for
from ds_grammar.dialogue.speech_acts import DEFAULT_GRAMMAR
from ds_grammar.engine.tokenize import tokenize
from ds_grammar.generation.generator import NoSentence, equivalent, generator_for
from tutoring.burchak import fill, read_slot_values, read_templates

ROOT = Path(__file__).resolve().parent.parent


def test_utterances() -> list[str]:
    """The utterances our grammar's tests parse (``lexicon/english/test-utterances.txt``)."""
    text = (ROOT / "lexicon" / "english" / "test-utterances.txt").read_text(encoding="utf-8")
    return [line for line in text.splitlines() if line.strip() and not line.startswith("#")]


def burchak_utterances(corpus: Path) -> list[str]:
    values = read_slot_values(corpus / "slot-values.txt")
    return [f.text for t in read_templates(corpus / "dialogues.txt") for f in fill(t, values, 1)]


def _context_moves() -> None:
    """Study-shaped moves in +CD and -CD (an answer to a colour / shape question, a
    correction, "yes"): CPU ms per move cold, then again in fresh contexts built from the
    same turns (the cache the study hits), against parsing the move as the peer."""
    from ds_grammar.dialogue.context import DialogueContext
    from ds_grammar.generation.generator import generate

    moves = []
    for cd in (True, False):
        for v in ("black", "blue", "green", "orange", "purple", "red"):
            moves.append((cd, "what colour is this ?", f"it is {v}" if not cd else v))
            moves.append((cd, f"is this {v} ?", "no , it is blue" if v != "blue" else "no , it is red"))
            if cd:
                moves.append((cd, f"is this {v} ?", "yes"))
        for s in ("circle", "square", "triangle"):
            moves.append((cd, "what shape is this ?", f"it is a {s}" if not cd else f"a {s}"))

    def run() -> tuple[list[float], list[float], int]:
        gen_ms, parse_ms, ok = [], [], 0
        for cd, question, answer in moves:
            ctx = DialogueContext.new(cd=cd).turn("T", question)
            c0 = time.process_time()
            goal = ctx.turn("L", answer).agreed()
            parse_ms.append((time.process_time() - c0) * 1000)
            c0 = time.process_time()
            try:
                r = generate(goal, ctx, speaker="L")
            except NoSentence:
                gen_ms.append((time.process_time() - c0) * 1000)
                continue
            gen_ms.append((time.process_time() - c0) * 1000)
            ok += equivalent(ctx.turn("L", list(r.words)).agreed(), goal)
        return gen_ms, parse_ms, ok

    cold, peer, ok = run()
    warm, _, _ = run()
    print(f"\nin context: {len(moves)} study moves, {ok} realised; generation median "
          f"{statistics.median(cold):.1f} ms cold, {statistics.median(warm):.3f} ms cached "
          f"(a new context from the same turns); peer (the move's own turn + agreed): median "
          f"{statistics.median(peer):.2f} ms; cached / peer "
          f"{statistics.median(warm) / statistics.median(peer):.3f}")


def _percentile(xs: list[float], q: float) -> float:
    return sorted(xs)[int(q * (len(xs) - 1))] if xs else 0.0


def _dylan(corpus: Path, utts: list[tuple[str, ...]]) -> None:
    """Round trip and speed with DyLan's 2017 grammar and the BURCHAK utterances."""
    folder = ROOT.parent / "shared" / "dylan-grammars" / "2017-english-ttr"
    if not folder.is_dir() or not (corpus / "dialogues.txt").is_file():
        print(f"\n(DyLan's 2017 grammar or the BURCHAK corpus not found: {folder}, {corpus})")
        return
    parser = parser_for(folder, ("usr", "sys"))
    gen = generator_for(parser, [corpus / "dialogues.txt", corpus / "slot-values.txt"])
    gen_ms, parse_ms, good, short, n = [], [], 0, 0, 0
    for toks in utts:
        c0 = time.process_time()
        r = parser.parse(list(toks), unknown="fail")
        parse_ms.append((time.process_time() - c0) * 1000)
        if not r.ok:
            continue
        n += 1
        goal = r.state.semantics()
        c0 = time.process_time()
        try:
            words: tuple[str, ...] | None = gen.generate(goal).words
        except NoSentence:
            words = None
        gen_ms.append((time.process_time() - c0) * 1000)
        if words is not None and equivalent(parser.parse(list(words)).state.semantics(), goal):
            good += 1
            short += len(words) <= len(toks)
    goal = parser.parse(tokenize("this is a red square")).state.semantics()
    print(f"\nDyLan 2017 + BURCHAK wording: {n} of the utterances parsed; round trip {good}/{n}"
          f", no longer than the original {short}/{n}; generation median "
          f"{statistics.median(gen_ms) if gen_ms else 0:.1f} ms, p90 {_percentile(gen_ms, 0.9):.1f}"
          f" ms; peer (parsing): median {statistics.median(parse_ms):.2f} ms; \"this is a red "
          f"square\" -> {' '.join(gen.generate(goal).words)!r}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", type=Path, default=ROOT.parent / "shared" / "corpora" / "burchak")
    ap.add_argument("--limit", type=int, default=None)
    ap.add_argument("--failures", type=int, default=20)
    ap.add_argument("--warm", action="store_true", help="time a second pass as well")
    ap.add_argument("--dylan", action="store_true",
                    help="also generate with DyLan's 2017 grammar, worded by the BURCHAK corpus")
    ap.add_argument("--context", action="store_true",
                    help="also time generation of tutoring moves in dialogue context, cold and "
                         "cached")
    args = ap.parse_args(argv)
    texts = test_utterances()
    if (args.corpus / "dialogues.txt").is_file():
        texts += burchak_utterances(args.corpus)
    else:
        print(f"(BURCHAK corpus not found at {args.corpus}: tests only)")
    seen: set[tuple[str, ...]] = set()
    utts: list[tuple[str, ...]] = []
    for t in texts:
        toks = tuple(tokenize(t))
        if toks and toks not in seen:
            seen.add(toks)
            utts.append(toks)
    utts = utts[: args.limit]
    parser = parser_for(DEFAULT_GRAMMAR, ("usr", "sys"))
    gen = generator_for(parser)
    parse_ms: list[float] = []
    gen_ms: list[float] = []  # CPU time: the machine is shared
    wall_ms: list[float] = []
    rows = []
    for toks in utts:
        c0 = time.process_time()
        r = parser.parse(list(toks), unknown="fail")
        goal = r.state.semantics()
        parse_ms.append((time.process_time() - c0) * 1000)
        if not r.ok:
            continue
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            g = gen.generate(goal)
            words: tuple[str, ...] | None = g.words
        except NoSentence:
            words = None
        ms = (time.process_time() - c0) * 1000
        wall_ms.append((time.perf_counter() - t0) * 1000)
        gen_ms.append(ms)
        back = parser.parse(list(words)).state.semantics() if words else None
        ok = back is not None and equivalent(back, goal)
        rows.append((toks, words, ok, ms))
    warm: list[float] = []
    if args.warm:
        for toks, _, _, _ in rows:
            goal = parser.parse(list(toks)).state.semantics()
            c0 = time.process_time()
            try:
                gen.generate(goal)
            except NoSentence:
                pass
            warm.append((time.process_time() - c0) * 1000)
    n = len(rows)
    good = sum(r[2] for r in rows)
    short = sum(1 for r in rows if r[2] and r[1] is not None and len(r[1]) <= len(r[0]))
    med = statistics.median(gen_ms) if gen_ms else 0.0
    p90 = _percentile(gen_ms, 0.9)
    pmed = statistics.median(parse_ms) if parse_ms else 0.0
    print(f"utterances: {len(utts)} distinct; parsed by our grammar: {n}")
    print(f"round trip: {good}/{n} = {good / max(n, 1):.1%}; no longer than the original: "
          f"{short}/{n} = {short / max(n, 1):.1%}")
    wmed = statistics.median(wall_ms) if wall_ms else 0.0
    print(f"generation (CPU time): median {med:.1f} ms, p90 {p90:.1f} ms, mean "
          f"{statistics.fmean(gen_ms):.1f} ms per utterance (wall median {wmed:.1f} ms); peer (parsing the original): median {pmed:.2f} ms; ratio "
          f"{med / pmed if pmed else float('nan'):.1f}")
    if warm:
        print(f"second pass over the same goals (the parser's memo warm, as in a study that "
              f"repeats its goals): median {statistics.median(warm):.1f} ms")
    if args.context:
        _context_moves()
    if args.dylan:
        _dylan(args.corpus, utts)
    bad = [r for r in rows if not r[2]]
    if bad:
        print(f"\nround-trip failures ({len(bad)}):")
        for toks, words, _, ms in bad[: args.failures]:
            got = " ".join(words) if words else "(no sentence)"
            print(f"  {' '.join(toks)!r} -> {got!r} ({ms:.0f} ms)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
