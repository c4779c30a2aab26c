"""ds_grammar/grammar/compile.py: the checked loader's AST, compiled for the engine."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar import Parser
from ds_grammar.dialogue import golden
from ds_grammar.engine import actions as A
from ds_grammar.engine.computational import dylan_order
from ds_grammar.grammar.compile import compile_action, compile_grammar
from ds_grammar.grammar.loader import load_grammar, parse_actions

G2016 = "2016-english-ttr-attribute-learning"



def test_compile_action_sequences_top_level_ifs() -> None:
    body = parse_actions("IF ?ty(e)\nTHEN put(ty(e))\nIF +Q\nTHEN abort\nELSE do_nothing")
    ite = compile_action(body)
    assert ite.conditions == () and len(ite.then) == 2
    assert all(isinstance(x, A.IfThenElse) for x in ite.then)


def test_compiled_grammar_keeps_every_entry_in_dylan_order(shared_dir: Path) -> None:
    ast = load_grammar(shared_dir / "dylan-grammars" / G2016, check_formulas=False)
    ours = compile_grammar(ast)
    assert ours.name == G2016
    assert sorted((w, la.name, la.left_adjust) for w, las in ours.lexicon.items() for la in las) == \
        sorted((la.word, la.name, la.left_adjustment) for la in ast.lexical_actions)
    optional = [c.name for c in ast.computational_actions if c.optional]
    nonoptional = [c.name for c in ast.computational_actions if not c.optional]
    order = dylan_order([c.name for c in ast.computational_actions])
    assert [c.name for c in ours.optional] == [n for n in order if n in optional]
    assert [c.name for c in ours.nonoptional] == [n for n in order if n in nonoptional]
    # macros without placeholders are keyed by their whole head (DyLan): 'can' gets
    # aux_content(can), not aux_content(be)
    (can,) = ours.lexicon["can"]
    assert "put(+BE)" not in str(can.action) and "put(ty(e>t))" in str(can.action)


@pytest.mark.parametrize("rec_id", ["utt-150-0", "ext-002", "utt-197-0"])
def test_compiled_grammar_parses_as_dylan(shared_dir: Path, rec_id: str) -> None:
    """The compiled route against DyLan's golden output ('this is red .', 'what color is
    this ?', and the rejected 'what color ?')."""
    (rec,) = [r for r in golden.load_golden(str(shared_dir), "2016") if r["id"] == rec_id]
    grammar = compile_grammar(load_grammar(shared_dir / "dylan-grammars" / G2016, check_formulas=False))
    result = golden.compare_input(Parser(grammar, order="dylan"), rec)
    assert result["input_pass"] and result["word_ok"] == result["n_words"], result["first_bad"]
