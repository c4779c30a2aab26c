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


def test_word_after_repair_marker_at_the_start_is_dylans(shared_dir: Path) -> None:
    """Golden utt-256-0, "sorry i do n't know this": after the marker ``sorry`` DyLan parses
    ``i`` only as a repair, and there is nothing before it to repair, so ``i`` fails and
    leaves DyLan's parse graph exhausted: ``do`` fails too (its repair finds nothing
    either); ``n't`` then parses with a subject never seen, ``know`` fails, ``this``
    parses."""
    parser = Parser(golden.grammar_dir(str(shared_dir), "2017"), order="dylan")
    rec = next(r for r in golden.load_golden(str(shared_dir), "2017") if r["id"] == "utt-256-0")
    s = parser.start()
    for w in rec["words"]:
        s = s.advance(w["word"], speaker="sys", unknown="fail")
        assert s.last_ok == w["ok"], w["word"]
        assert golden.same_semantics(s.semantics(), w["semantics"]), w["word"]
