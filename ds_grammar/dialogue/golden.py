"""DyLan's golden files (Java DyLan's recorded parses of inputs and whole dialogues) and
the comparison of ours with them: per input (:func:`compare_input`) and per dialogue turn
in one :class:`~ds_grammar.dialogue.context.DialogueContext` (:func:`compare_dialogue`).
Semantics agree up to relabelling and field order. ``bench/parity.py`` and
``bench/dialogue_parity.py`` print the figures; the tests check them.
"""

from __future__ import annotations

import json
import os
import time
from collections import Counter
from pathlib import Path
from typing import Any

from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.engine.compiled import Order
from ds_grammar.engine.parser import Parser
from ttr.alpha import alpha_equivalent
from ttr.errors import TTRError
from ttr.parse import parse as parse_formula
from ttr.types import JoinType

__all__ = ["GOLDEN", "compare_dialogue", "compare_input", "dialogue_records", "grammar_dir",
           "load_golden", "same", "same_or_disjunct", "same_semantics", "summary"]

GOLDEN = {
    "2016": ("golden_2016.jsonl", "2016-english-ttr-attribute-learning"),
    "2017": ("golden_2017.jsonl", "2017-english-ttr"),
    "2017al": ("golden_2017_attribute_learning.jsonl", "2017-english-ttr-attribute-learning"),
}


def load_golden(shared: str, key: str) -> list[dict[str, Any]]:
    """The records of the golden file of grammar ``key`` under the shared folder."""
    fname, _ = GOLDEN[key]
    with open(os.path.join(shared, "golden", fname), encoding="utf-8") as fh:
        return [json.loads(line) for line in fh if line.strip()]


def grammar_dir(shared: str, key: str) -> str:
    """DyLan's grammar folder of ``key`` under the shared folder."""
    return os.path.join(shared, "dylan-grammars", GOLDEN[key][1])


def same_semantics(ours: Any, theirs: str | None) -> bool:
    """Both absent, or equal up to relabelling and field order."""
    if theirs is None or ours is None:
        return (theirs is None) == (ours is None)
    try:
        return alpha_equivalent(ours, parse_formula(theirs))
    except (ValueError, TTRError):
        return False


def compare_input(parser: Parser, rec: dict[str, Any]) -> dict[str, Any]:
    """One golden input fed word by word (a failed word skipped, as DyLan does), compared
    per word (ok, semantics) and as a whole (ok, complete, final semantics)."""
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


def summary(results: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts over :func:`compare_input` results."""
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


def same(ours: Any, theirs: str | None) -> bool:
    """Equal to DyLan's semantics up to relabelling and field order."""
    if theirs is None:
        return False
    try:
        return bool(alpha_equivalent(ours, parse_formula(theirs)))
    except (ValueError, TTRError):
        return False


def _disjuncts(t: Any) -> list[Any]:
    parts, stack = [], [t]
    while stack:
        x = stack.pop()
        if isinstance(x, JoinType):
            stack += [x.left, x.right]
        else:
            parts.append(x)
    return parts


def same_or_disjunct(ours: Any, theirs: str | None) -> bool:
    """Lenient: equal to DyLan's semantics, or one disjunct of a ``( A || B )`` (ours or
    DyLan's) equal to the other side or to one of its disjuncts."""
    if same(ours, theirs):
        return True
    if theirs is None:
        return False
    try:
        t = parse_formula(theirs)
    except (ValueError, TTRError):
        return False
    a, b = _disjuncts(ours), _disjuncts(t)
    return (len(a) > 1 or len(b) > 1) and any(alpha_equivalent(x, y) for x in a for y in b)


def dialogue_records(path: Path) -> list[dict[str, Any]]:
    """The whole-dialogue records of a golden file."""
    with open(path, encoding="utf-8") as fh:
        return [r for r in (json.loads(line) for line in fh if line.strip())
                if r["kind"] == "dialogue"]


def compare_dialogue(rec: dict[str, Any], grammar: Path, order: Order = "dylan") -> list[dict[str, Any]]:
    """Each turn of a golden dialogue parsed in one context, as DyLan runs it (no
    release-turn word, its speakers): does it agree with DyLan on success and semantics?"""
    participants = tuple(rec.get("participants") or ("usr", "sys"))
    ctx = DialogueContext.new(grammar, participants, release_turns=False, order=order)
    out = []
    for i, turn in enumerate(rec["turns"]):
        t0 = time.perf_counter()
        ctx = ctx.turn(turn["speaker"], list(turn["tokens"]))
        ours = ctx.turns[-1]
        sem = ours.semantics
        ms = (time.perf_counter() - t0) * 1000
        ok_match = ours.ok == turn["ok"]
        sem_match = same(sem, turn["semantics"])
        lenient = sem_match or same_or_disjunct(sem, turn["semantics"])
        dylan_ms = sum(w.get("ms", 0.0) for w in rec["words"] if w.get("turn") == i)
        out.append({"id": rec["id"], "turn": i, "speaker": turn["speaker"],
                    "tokens": turn["tokens"], "ok_match": ok_match, "sem_match": sem_match,
                    "agree": ok_match and sem_match,
                    "agree_lenient": ok_match and lenient, "ms": ms, "dylan_ms": dylan_ms,
                    "words": len(turn["tokens"]), "ours": str(sem), "theirs": turn["semantics"],
                    "ours_ok": ours.ok, "theirs_ok": turn["ok"]})
    return out
