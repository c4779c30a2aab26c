"""Parity with Java DyLan on the golden files (../shared/golden), on a sample of inputs.

The full figures come from ``bench/parity.py`` (every utterance and extra); this test runs
every 5th input of each grammar so that it stays fast, and fails if agreement drops.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar import Parser
from ds_grammar.dialogue import golden
from ttr.parse import parse as parse_formula




# (grammar key, minimal input agreement on the sample)
TARGETS = [("2016", 0.95), ("2017", 0.85), ("2017al", 0.95)]


@pytest.mark.parametrize("key, target", TARGETS)
def test_golden_parity_sample(shared_dir: Path, key: str, target: float) -> None:
    parser = Parser(golden.grammar_dir(str(shared_dir), key), order="dylan")
    recs = [r for r in golden.load_golden(str(shared_dir), key) if r["kind"] in ("utterance", "extra")]
    results = [golden.compare_input(parser, r) for r in recs[::5]]
    s = golden.summary(results)
    rate = s["input_pass"] / s["inputs"]
    bad = [r["id"] + ": " + str(r["first_bad"]) for r in results if not r["input_pass"]][:5]
    assert rate >= target, f"{key}: {rate:.2%} < {target:.0%}; e.g. {bad}"
    assert s["word_ok"] / s["words"] >= 0.98


def test_alpha_equivalence_is_used_for_comparison(shared_dir: Path) -> None:
    assert golden.same_semantics(parse_formula("[x1:e|head==x1:e]"), "[x9 : e|head==x9 : e]")
    assert not golden.same_semantics(parse_formula("[x1:e|head==x1:e]"), "[e9 : es|head==e9 : es]")


def test_deliberate_difference_word_after_repair_marker(shared_dir: Path) -> None:
    """Java DyLan rejects ``i`` and ``do`` right after the repair marker ``sorry``
    (golden utt-256-0: "sorry i don't know this"), then accepts ``n't`` with a subject it
    never saw. We treat ``sorry`` as leaving the state unchanged, so ``i do n't know this``
    parses as it would without it. Pinned: we differ on purpose."""
    parser = Parser(golden.grammar_dir(str(shared_dir), "2017"), order="dylan")
    s = parser.start().advance("sorry", speaker="sys")
    assert s.last_ok
    s = s.advance("i", speaker="sys")
    assert s.last_ok  # DyLan: False
    assert "sys" in str(s.semantics())
