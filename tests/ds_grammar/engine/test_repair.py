"""DyLan's repair processing in ``Parser(order="dylan")`` (ds_grammar.engine.repair), on a
small grammar of its own (no shared data needed)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.parser import Parser, ParseState
from ds_grammar.engine.repair import FORCED_REPAIR, NON_REPAIRING, REPAIRANDA
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.loader import load_grammar_texts
from ttr.alpha import alpha_equivalent

NAMES = ["john", "mary", "sue"]
VERBS = ["snores", "runs", "sings"]

GRAMMAR = {
    "lexicon.txt": "\n".join([f"{n} proper {n}" for n in NAMES] + [f"{v} v {v}" for v in VERBS]
                             + ["yes accept yes"]),
    "lexical-actions.txt": (
        "proper(NAME)\nIF ?ty(e)\nTHEN put(ty(e))\ndelete(?ty(e))\n"
        "ttrput([x==NAME:e|head==x:e])\nELSE abort\n\n"
        "v(PRED)\nIF ?ty(e>t)\nTHEN put(ty(e>t))\ndelete(?ty(e>t))\n"
        "ttrput(R^(R ++ [e==PRED:es|head==e:es|p==subj(e, R.head):t]))\nELSE abort\n\n"
        "accept(W)\nIF ?ty(e)\nTHEN abort\nELSE abort"),
    "computational-actions.txt": (
        "intro\nIF ?ty(t)\n¬<\\/0>Ex.x\nTHEN make(\\/1)\ngo(\\/1)\n"
        "put(?ty(e>t))\ngo(/\\1)\nmake(\\/0)\ngo(\\/0)\nput(?ty(e))\nELSE abort\n\n"
        "completion\nIF ty(X)\n</\\>Ex.x\nTHEN go(/\\)\nELSE abort\n\n"
        "anticipation\nIF <\\/1>Ex.?x\nTHEN go(\\/1)\nELSE abort\n\n"
        "*thinning\nIF ?X\nX\nTHEN delete(?X)\nELSE abort\n\n"
        "*elimination\nIF ?ty(X)\n¬Ex.fo(x)\n<\\/1>ty(Y>X)\n<\\/0>ty(Y)\n"
        "¬<\\/1>Ex.?x\n¬<\\/0>Ex.?x\nTHEN beta-reduce\nELSE abort"),
}
PARSER = Parser(compile_grammar(load_grammar_texts(GRAMMAR)), order="dylan")


def _parse(words: list[str]) -> ParseState:
    s = PARSER.start()
    for w in words:
        s = s.advance(w, unknown="fail")
    return s


def _same(a: ParseState, b: ParseState) -> bool:
    return bool(alpha_equivalent(a.semantics(), b.semantics()))


@given(st.sampled_from(NAMES), st.sampled_from(VERBS), st.sampled_from(VERBS),
       st.sampled_from(sorted(FORCED_REPAIR | REPAIRANDA)))
def test_a_repair_replaces_the_last_repairable_word(name: str, verb: str, new: str,
                                                    marker: str) -> None:
    """Law: "N V1 <marker> V2" reads as "N V2" (the marker a repair marker, or a disfluency
    after which V2 cannot follow V1, so it is tried as a repair); related inputs: the same
    words without the repair."""
    repaired = _parse([name, verb, marker, new])
    assert repaired.last_ok
    assert _same(repaired, _parse([name, new]))


@given(st.sampled_from(NAMES), st.sampled_from(NAMES), st.sampled_from(VERBS))
def test_a_repaired_subject(first: str, second: str, verb: str) -> None:
    """Law (independent inputs): "N1 sorry N2 V" reads as "N2 V"."""
    assert _same(_parse([first, "sorry", second, verb]), _parse([second, verb]))


def test_without_a_marker_the_word_fails() -> None:
    s = _parse(["john", "runs", "snores"])
    assert not s.last_ok
    assert _same(s, _parse(["john", "runs"]))


def test_nothing_to_repair_at_the_start_leaves_the_parse_exhausted() -> None:
    # DyLan: the word after the marker fails as a repair; its parse graph is left
    # exhausted, so the next word fails too, then parses as usual after that
    s = _parse(["sorry", "john"])
    assert not s.last_ok and s.exhausted
    s = s.advance("snores")
    assert not s.last_ok and not s.exhausted
    assert s.advance("mary").last_ok


def test_a_non_repairing_entry_repairs_nothing() -> None:
    assert "accept" in NON_REPAIRING
    s = _parse(["john", "runs", "sorry", "yes"])
    assert not s.last_ok
    assert _same(s, _parse(["john", "runs"]))


def test_repair_processing_stays_on_until_a_word_parses() -> None:
    s = _parse(["john", "runs", "uh"])
    assert s.repairing
    s = s.advance("yes")  # fails, and repairs nothing
    assert not s.last_ok and s.repairing
    s = s.advance("snores")  # still read as a repair
    assert s.last_ok and not s.repairing
    assert _same(s, _parse(["john", "snores"]))


def test_other_orders_pass_disfluencies_through() -> None:
    plain = Parser(compile_grammar(load_grammar_texts(GRAMMAR)))
    s = plain.start()
    for w in ["john", "runs", "sorry", "snores"]:
        s = s.advance(w, unknown="fail")
    assert not s.last_ok  # "snores" does not follow "runs"; "sorry" changed nothing
