"""Coverage of our English grammar (lexicon/english/) on the BURCHAK utterance templates.

Reads ``../shared/corpora/burchak/dialogues.txt`` (or ``--corpus DIR``), collects the
distinct utterance templates with their dialogue-act labels, fills the ``%colorvalue`` /
``%shapevalue`` slots with the values of ``slot-values.txt``, tokenises each filled
utterance as the golden README says (``ds_grammar.engine.tokenize``), parses it with our grammar
and prints:

- the share of templates parsed (every filling parsed, every word ok; target >= 90%), and
  the share of filled utterances parsed, with the peer figure of the same run: the shared
  2017 DyLan grammar parsed by the same engine (``--peer none`` to skip it);
- the failures, each with the first word that failed and its position;
- once the engine reports speech acts, the share of templates whose inferred acts match
  the corpus label (target >= 90%), and the mismatches.

Run: ``.venv/bin/python bench/burchak_coverage.py [--grammar DIR] [--corpus DIR]
[--peer DIR|none] [--max-fills N] [--failures N]``.

The corpus reading is :mod:`tutoring.burchak`.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import attrs

from tutoring.burchak import (
    Act,
    Filled,
    Template,
    acts_match,
    fill,
    label_acts,
    read_slot_values,
    read_templates,
)

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_CORPUS = ROOT.parent / "shared" / "corpora" / "burchak"
DEFAULT_GRAMMAR = ROOT / "lexicon" / "english"
DEFAULT_PEER = ROOT.parent / "shared" / "dylan-grammars" / "2017-english-ttr"
# ------------------------------------------------------------------ the engine side


def _engine() -> tuple[Any, Any]:
    from ds_grammar import Parser
    from ds_grammar.engine.tokenize import tokenize

    return Parser, tokenize


def _acts_of(result: Any) -> list[Act]:
    """The speech acts the grammar's rules infer for a parse, as this benchmark's acts."""
    from ds_grammar.dialogue.speech_acts import acts_of_state

    out = []
    for a in acts_of_state(result.state):
        slots = tuple(sorted((v, None) if k is None else (k, v) for k, v in a.slots))
        out.append(Act(a.name, slots))
    return out


@attrs.frozen
class Outcome:
    filled: Filled
    tokens: tuple[str, ...]
    ok: bool
    complete: bool
    failed_at: int | None
    acts: tuple[Act, ...] | None
    seconds: float


def run(parser: Any, tokenize: Any, filled: Filled, speaker: str) -> Outcome:
    tokens = tuple(tokenize(filled.text))
    t0 = time.perf_counter()
    try:
        result = parser.parse(list(tokens), speaker=speaker, unknown="fail")
    except TypeError:
        result = parser.parse(list(tokens))
    dt = time.perf_counter() - t0
    oks = [w.ok for w in result.words]
    failed = next((i for i, o in enumerate(oks) if not o), None)
    acts = _acts_of(result)
    return Outcome(filled, tokens, all(oks), bool(result.complete), failed,
                   None if acts is None else tuple(acts), dt)


def measure(grammar: Path, templates: Sequence[Template], values: Mapping[str, Sequence[str]],
            max_fills: int | None) -> dict[Template, list[Outcome]]:
    Parser, tokenize = _engine()
    parser = Parser(str(grammar))
    out: dict[Template, list[Outcome]] = {}
    for t in templates:
        out[t] = [run(parser, tokenize, f, t.speaker) for f in fill(t, values, max_fills)]
    return out


def summary(name: str, results: Mapping[Template, list[Outcome]]) -> tuple[float, float]:
    n_t = len(results)
    ok_t = sum(all(o.ok for o in outs) for outs in results.values())
    outs = [o for os_ in results.values() for o in os_]
    ok_u = sum(o.ok for o in outs)
    comp = sum(o.complete for o in outs)
    secs = sorted(o.seconds for o in outs)
    med = secs[len(secs) // 2] * 1000 if secs else 0.0
    print(f"{name}: templates parsed {ok_t}/{n_t} = {ok_t / n_t:.1%}; filled utterances parsed "
          f"{ok_u}/{len(outs)} = {ok_u / len(outs):.1%}; complete at the end {comp}/{len(outs)}; "
          f"median {med:.1f} ms/utterance")
    return ok_t / n_t, ok_u / len(outs)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--grammar", type=Path, default=DEFAULT_GRAMMAR)
    ap.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    ap.add_argument("--peer", default=str(DEFAULT_PEER), help="grammar folder to compare with, or 'none'")
    ap.add_argument("--max-fills", type=int, default=None, help="at most N fillings per template")
    ap.add_argument("--failures", type=int, default=200, help="list at most N failures")
    args = ap.parse_args(argv)
    if not (args.corpus / "dialogues.txt").is_file():
        print(f"corpus not found: {args.corpus}", file=sys.stderr)
        return 1
    values = read_slot_values(args.corpus / "slot-values.txt")
    templates = read_templates(args.corpus / "dialogues.txt")
    try:
        _engine()
    except ImportError as e:
        print(f"{len(templates)} templates read; the parser is not available ({e})", file=sys.stderr)
        return 1
    ours = measure(args.grammar, templates, values, args.max_fills)
    summary(f"ours ({args.grammar})", ours)
    if args.peer != "none" and Path(args.peer).is_dir():
        peer = measure(Path(args.peer), templates, values, args.max_fills)
        summary(f"peer ({args.peer})", peer)
    failures = [(t, o) for t, outs in ours.items() for o in outs if not o.ok]
    seen: set[Template] = set()
    print("\nfailures (first filling that fails, per template):")
    shown = 0
    for t, o in failures:
        if t in seen or shown >= args.failures:
            continue
        seen.add(t)
        shown += 1
        i = o.failed_at if o.failed_at is not None else -1
        word = o.tokens[i] if 0 <= i < len(o.tokens) else "?"
        print(f"  [{t.label}] {' '.join(o.tokens)!r}: word {i + 1} {word!r} fails")
    have_acts = [o for outs in ours.values() for o in outs if o.acts is not None]
    if not have_acts:
        print("\nspeech acts: the engine reports none yet (no `acts` on the parse result)")
        return 0
    matched = 0
    mismatches = []
    for t, outs in ours.items():
        good = all(o.acts is not None and acts_match(o.acts, label_acts(t.label, o.filled.values))
                   for o in outs)
        matched += good
        if not good:
            o = outs[0]
            mismatches.append((t, o))
    print(f"\nspeech acts matching the label: {matched}/{len(ours)} = {matched / len(ours):.1%} of templates")
    for t, o in mismatches[: args.failures]:
        want = ", ".join(map(str, label_acts(t.label, o.filled.values)))
        got = "none" if o.acts is None else ", ".join(map(str, o.acts))
        print(f"  {' '.join(o.tokens)!r}: label [{want}] inferred [{got}]")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
