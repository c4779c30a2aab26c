"""Benchmark: what one dialogue turn costs as a session grows (turn 5, 500, 5000).

One long tutoring session with our grammar (``lexicon/english``, the default order) in one
:class:`ds_grammar.dialogue.context.DialogueContext`: the same short exchanges (question,
answer, correction, acknowledgement) over and over. Prints, around each of the turns 5,
500 and 5000, the CPU ms per turn (a turn, its acts, and the ``dsttr dialogue --json``
record: semantics, acts, what it added and withdrew), the resident memory, the size of a
JSON record, the resident memory kept per turn between the last two points, and the ratio
of the cost at the late turns to the cost at turn 5 (the peer: the same session measured in
the same run). A session that costs the same per turn at any length gives ratios near 1.

Run: ``.venv/bin/python bench/dialogue_scaling.py [--turns 5000] [--window 10]``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

EXCHANGES = [
    ("T", "what colour is this?"), ("L", "red."), ("T", "no, it is green."), ("L", "ok."),
    ("T", "and what shape is it?"), ("L", "a square."), ("T", "yes."),
    ("L", "is this a circle?"), ("T", "no, it is a triangle."), ("L", "okay."),
]


def rss_mb() -> float:
    """The resident memory of this process (Linux ``/proc``; 0 elsewhere)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as fh:
            return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 1e6
    except (OSError, ValueError):
        return 0.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--turns", type=int, default=5000)
    ap.add_argument("--window", type=int, default=10, help="turns averaged at each point")
    args = ap.parse_args(argv)
    from ds_grammar.dialogue.context import DialogueContext

    points = [p for p in (5, 500, 5000) if p <= args.turns]
    ctx = DialogueContext.new()
    per: dict[int, list[float]] = {p: [] for p in points}
    sizes: dict[int, int] = {}
    mem: dict[int, float] = {}
    t_start = time.process_time()
    for n in range(1, max(points, default=0) + args.window):
        who, text = EXCHANGES[(n - 1) % len(EXCHANGES)]
        c0 = time.process_time()
        ctx = ctx.turn(who, text)
        t = ctx.turns[-1]
        rec = {"speaker": who, "text": text, "ok": t.ok, "semantics": str(t.semantics),
               "acts": [str(a) for a in t.acts], "added": [str(r) for r in t.added],
               "retracted": [str(r) for r in t.retracted]}
        line = json.dumps(rec)
        ms = (time.process_time() - c0) * 1000
        for p in points:
            if p <= n < p + args.window:
                per[p].append(ms)
                sizes[p] = max(sizes.get(p, 0), len(line))
                mem[p] = rss_mb()
    total = time.process_time() - t_start
    base = sum(per[points[0]]) / len(per[points[0]]) if points else 0.0
    out = {"turns": args.turns, "total_cpu_s": round(total, 1),
           "agreed_fields": len(ctx.agreed().fields)}
    if len(points) > 1:  # resident memory kept per turn between the last two points
        a, b = points[-2], points[-1]
        out[f"retained_kb_per_turn_{a}_to_{b}"] = round((mem[b] - mem[a]) * 1000 / (b - a), 1)
    for p in points:
        avg = sum(per[p]) / len(per[p])
        out[f"turn_{p}_cpu_ms"] = round(avg, 2)
        out[f"turn_{p}_ratio_to_turn_{points[0]}"] = round(avg / base, 2) if base else None
        out[f"turn_{p}_rss_mb"] = round(mem[p], 1)
        out[f"turn_{p}_json_record_chars"] = sizes[p]
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
