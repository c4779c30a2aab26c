"""Parity with Java DyLan on the golden files (../shared/golden), on a sample of inputs.

The full figures come from ``bench/parity.py`` (every utterance and extra); this test runs
every 5th input of each grammar so that it stays fast, and fails if agreement drops.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

import pytest

from ds_grammar import Parser

ROOT = Path(__file__).resolve().parents[3]


def _harness() -> ModuleType:
    spec = importlib.util.spec_from_file_location("parity", ROOT / "bench" / "parity.py")
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# (grammar key, minimal input agreement on the sample)
TARGETS = [("2016", 0.95), ("2017", 0.85), ("2017al", 0.95)]


@pytest.mark.parametrize("key, target", TARGETS)
def test_golden_parity_sample(shared_dir: Path, key: str, target: float) -> None:
    h = _harness()
    parser = Parser(h.grammar_dir(str(shared_dir), key), order="dylan")
    recs = [r for r in h.load_golden(str(shared_dir), key) if r["kind"] in ("utterance", "extra")]
    results = [h.compare(parser, r) for r in recs[::5]]
    s = h.summary(results)
    rate = s["input_pass"] / s["inputs"]
    bad = [r["id"] + ": " + str(r["first_bad"]) for r in results if not r["input_pass"]][:5]
    assert rate >= target, f"{key}: {rate:.2%} < {target:.0%}; e.g. {bad}"
    assert s["word_ok"] / s["words"] >= 0.98


def test_alpha_equivalence_is_used_for_comparison(shared_dir: Path) -> None:
    h = _harness()
    assert h.same_semantics(h.parse_formula("[x1:e|head==x1:e]"), "[x9 : e|head==x9 : e]")
    assert not h.same_semantics(h.parse_formula("[x1:e|head==x1:e]"), "[e9 : es|head==e9 : es]")


def test_deliberate_difference_word_after_repair_marker(shared_dir: Path) -> None:
    """Java DyLan rejects ``i`` and ``do`` right after the repair marker ``sorry``
    (golden utt-256-0: "sorry i don't know this"), then accepts ``n't`` with a subject it
    never saw. We treat ``sorry`` as leaving the state unchanged, so ``i do n't know this``
    parses as it would without it. Pinned: we differ on purpose."""
    h = _harness()
    parser = Parser(h.grammar_dir(str(shared_dir), "2017"), order="dylan")
    s = parser.start().advance("sorry", speaker="sys")
    assert s.last_ok
    s = s.advance("i", speaker="sys")
    assert s.last_ok  # DyLan: False
    assert "sys" in str(s.semantics())
