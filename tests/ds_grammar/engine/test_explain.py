"""Why a word failed (ds_grammar/engine/explain.py)."""

from __future__ import annotations

from ds_grammar import DEFAULT_GRAMMAR, Parser
from ds_grammar.engine.compiled import EngineGrammar
from ds_grammar.engine.explain import explain, explanation_lines
from ds_grammar.engine.parser import Parser as EngineParser
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.loader import load_grammar_texts

NESTED = {
    "lexicon.txt": "john name john\nruns verb run",
    "lexical-actions.txt": (
        "name(NAME)\nIF ?ty(e)\nTHEN put(ty(e))\ndelete(?ty(e))\nttrput([x==NAME:e|head==x:e])\n"
        "ELSE abort\n\n"
        "verb(PRED)\nIF ?ty(t)\nTHEN IF <\\/0>ty(e)\n     THEN make(\\/1)\n          go(\\/1)\n"
        "          go(\\/1)\n     ELSE abort\nELSE abort"),
    "computational-actions.txt": (
        "intro\nIF ?ty(t)\n¬<\\/0>Ex.x\nTHEN make(\\/0)\ngo(\\/0)\nput(?ty(e))\nELSE abort\n\n"
        "completion\nIF ty(X)\n</\\>Ex.x\nTHEN go(/\\)\nELSE abort"),
}


def _grammar() -> EngineGrammar:
    return compile_grammar(load_grammar_texts(NESTED))


def _after(parser: Parser | EngineParser, words: str):  # type: ignore[no-untyped-def]
    state = parser.start()
    for w in words.split():
        state = state.advance(w)
    return state


def test_the_first_failing_condition_and_its_node() -> None:
    p = Parser(DEFAULT_GRAMMAR)
    why = explain(p, _after(p, "this is a"), "is")
    [copula] = why.entries
    f = copula.failure
    assert f is not None and (f.condition, f.what, f.node) == (1, "?ty(e>t)", "0100")
    assert "?ty(cn)" in f.labels and copula.tried == 2 and why.hypotheses == 1
    assert str(f) == "IF condition 1 ?ty(e>t) fails at node 0100 (?ty(cn))"


def test_an_unknown_word_has_close_words() -> None:
    p = Parser(DEFAULT_GRAMMAR)
    why = explain(p, p.start(), "sqaure")
    assert why.unknown and "square" in why.close
    assert explanation_lines(why) == [f"sqaure: not in the lexicon (did you mean {', '.join(why.close)}?)"]


def test_the_furthest_attempt_inside_a_nested_if_after_the_computational_actions() -> None:
    p = EngineParser(_grammar())
    why = explain(p, _after(p, "john"), "runs")
    [verb] = why.entries
    f = verb.failure
    assert f is not None and f.where == ("THEN effect 1", "THEN effect 3")
    assert (f.condition, f.what, f.node) == (0, "go(<\\/1>)", "01")
    assert [a.name for a in verb.fired] == ["completion"]
    text = "\n".join(explanation_lines(why))
    assert "after completion at 00: THEN effect 1: THEN effect 3: go(<\\/1>) aborts at node 01" in text
