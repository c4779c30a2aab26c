"""Dialogue parity with Java DyLan: the ``dlg-*`` records of golden_2017.jsonl, parsed turn
by turn with their speakers in one :class:`ds_grammar.dialogue.context.DialogueContext`.

For each turn: does our turn succeed exactly when DyLan's does (every token parsed), and
is the maximal semantics after the turn the same up to relabelling and field order? The
turn agrees when both hold. Prints the share (target >= 90%), per-turn cost (ms per turn,
ms per word, with the peer figure: DyLan's own recorded ms for the same words) and the
first disagreements. The context runs as DyLan does: no release-turn word after a turn
(``release_turns=False``), speakers as recorded, DyLan's search order (``"dylan"``);
the semantics compared is ``Turn.semantics`` (DyLan's report, a disjunction when an unfixed
node may or may not be merged: :func:`ds_grammar.engine.semantics.reported_semantics`).

Run: ``.venv/bin/python bench/dialogue_parity.py [--grammar DIR] [--limit N] [-v]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path
from typing import Final

from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.dialogue.golden import compare_dialogue, dialogue_records

SHARED = Path(os.environ.get("DSTTR_SHARED", Path(__file__).resolve().parents[1].parent / "shared"))
GOLDEN = SHARED / "golden" / "golden_2017.jsonl"
GRAMMAR = SHARED / "dylan-grammars" / "2017-english-ttr"
ORDER: Final = "dylan"  # DyLan's search order (ds_grammar.engine.parser.Parser)


COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")


def study_dialogues(n: int, seed: int = 0) -> list[list[tuple[str, str]]]:
    """Tutoring exchanges of the study's shape (tutor T, learner L), values drawn at random."""
    import random

    rnd = random.Random(seed)
    out = []
    for _ in range(n):
        c, s, c2 = rnd.choice(COLOURS), rnd.choice(SHAPES), rnd.choice(COLOURS)
        kind = rnd.randrange(4)
        if kind == 0:
            d = [("T", "what is this?"), ("L", f"a {c} {s}."), ("T", "yes."), ("T", "next.")]
        elif kind == 1:
            d = [("T", "what colour is this?"), ("L", f"{c2}."), ("T", f"no, it is {c}."),
                 ("L", "ok."), ("T", "and the shape?"), ("L", "i don't know."),
                 ("T", f"it is a {s}.")]
        elif kind == 2:
            d = [("L", f"is this {c}?"), ("T", "yes."), ("L", "what shape is it?"),
                 ("T", f"a {s}."), ("L", "ok.")]
        else:
            d = [("T", f"this is a {c} {s}."), ("L", "ok."), ("T", "what is this?"),
                 ("L", f"a {c} {s}."), ("T", "good job.")]
        out.append(d)
    return out


def study_cost(n: int) -> None:
    """ms per turn of our grammar in DialogueContext on study-shaped dialogues, first pass
    (cold memo) and a second pass over the same dialogues (the memo the study would reuse)."""
    from ds_grammar.dialogue.speech_acts import DEFAULT_GRAMMAR

    dls = study_dialogues(n)
    DialogueContext.new(DEFAULT_GRAMMAR)
    for label in ("first pass", "second pass"):
        turns = 0
        t0 = time.perf_counter()
        for d in dls:
            ctx = DialogueContext.new(DEFAULT_GRAMMAR)
            for who, text in d:
                ctx = ctx.turn(who, text)
                ctx.agreed()
                turns += 1
        secs = time.perf_counter() - t0
        per_dialogue = secs / len(dls)
        print(f"study-shaped dialogues, our grammar, {label}: {len(dls)} dialogues, {turns} turns, "
              f"{secs * 1000 / turns:.2f} ms/turn (acts and agreed record type included); "
              f"90,000 dialogues ~ {90000 * per_dialogue / 60:.1f} min on one core")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--golden", type=Path, default=GOLDEN)
    ap.add_argument("--grammar", type=Path, default=GRAMMAR)
    ap.add_argument("--limit", type=int, default=None)
    ap.add_argument("-v", "--verbose", action="store_true")
    ap.add_argument("--study", type=int, default=200,
                    help="also time N study-shaped dialogues with our grammar (0: skip)")
    args = ap.parse_args(argv)
    if not args.golden.is_file() or not args.grammar.is_dir():
        print(f"golden file or grammar not found ({args.golden}, {args.grammar})", file=sys.stderr)
        return 1
    recs = dialogue_records(args.golden)[: args.limit]
    DialogueContext.new(args.grammar, ("usr", "sys"), order=ORDER)  # load the grammar outside the timing
    turns = [t for r in recs for t in compare_dialogue(r, args.grammar, ORDER)]
    n = len(turns)
    agree = sum(t["agree"] for t in turns)
    okm = sum(t["ok_match"] for t in turns)
    lenient = sum(t["agree_lenient"] for t in turns)
    semm = sum(t["sem_match"] for t in turns)
    words = sum(t["words"] for t in turns)
    ours_ms = sum(t["ms"] for t in turns)
    theirs_ms = sum(t["dylan_ms"] for t in turns)
    med = statistics.median(t["ms"] for t in turns) if turns else 0.0
    print(f"dialogues {len(recs)}, turns {n}, words {words}")
    print(f"turns agreeing with DyLan (success and semantics up to relabelling): {agree}/{n} = "
          f"{agree / n:.1%}  (success alone {okm}/{n} = {okm / n:.1%}; semantics alone "
          f"{semm}/{n} = {semm / n:.1%})")
    print(f"counting a match with one disjunct of DyLan's ( A || B ): {lenient}/{n} = "
          f"{lenient / n:.1%}")
    print(f"cost: ours {ours_ms / n:.2f} ms/turn (median {med:.2f}), {ours_ms / max(words, 1):.2f} "
          f"ms/word; DyLan (recorded) {theirs_ms / n:.2f} ms/turn, "
          f"{theirs_ms / max(words, 1):.2f} ms/word; ratio ours/DyLan "
          f"{ours_ms / theirs_ms if theirs_ms else float('nan'):.2f}")
    if args.study:
        study_cost(args.study)
    bad = [t for t in turns if not t["agree"]]
    if bad:
        print(f"\nfirst disagreements ({len(bad)}):")
        for t in bad[: (len(bad) if args.verbose else 10)]:
            print(f"  {t['id']} turn {t['turn']} {t['speaker']}: {' '.join(t['tokens'])!r} ok "
                  f"{t['ours_ok']} vs {t['theirs_ok']}")
            if not t["sem_match"]:
                print(f"      ours   {t['ours']}\n      theirs {t['theirs']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
