"""ds_grammar/compile.py: the checked loader's AST, compiled for the engine."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar import actions as A
from ds_grammar.compile import compile_action, compile_grammar
from ds_grammar.computational import dylan_order
from ds_grammar.loader import load_grammar, parse_actions
from ds_grammar.parser import Parser, read_folder

G2016 = "2016-english-ttr-attribute-learning"


def test_compile_action_sequences_top_level_ifs() -> None:
    body = parse_actions("IF ?ty(e)\nTHEN put(ty(e))\nIF +Q\nTHEN abort\nELSE do_nothing")
    ite = compile_action(body)
    assert ite.conditions == () and len(ite.then) == 2
    assert all(isinstance(x, A.IfThenElse) for x in ite.then)


def test_compiled_grammar_matches_the_engine_reader(shared_dir: Path) -> None:
    folder = shared_dir / "dylan-grammars" / G2016
    ours = compile_grammar(load_grammar(folder, check_formulas=False))
    theirs = read_folder(str(folder))
    assert set(ours.lexicon) == set(theirs.lexicon)
    assert {c.name for c in ours.optional} == {c.name for c in theirs.optional}
    assert {c.name for c in ours.nonoptional} == {c.name for c in theirs.nonoptional}
    names = [c.name for c in ours.optional + ours.nonoptional]
    order = dylan_order(names)
    assert [c.name for c in ours.optional] == [n for n in order if n in {c.name for c in ours.optional}]
    # macros without placeholders are keyed by their whole head (DyLan): 'can' gets
    # aux_content(can), not aux_content(be)
    (can,) = ours.lexicon["can"]
    assert "put(+BE)" not in str(can.action) and "put(ty(e>t))" in str(can.action)


@pytest.mark.parametrize("words", [["this", "is", "red", "."], ["what", "color", "is", "this", "?"]])
def test_parses_agree_with_the_engine_reader(shared_dir: Path, words: list[str]) -> None:
    folder = shared_dir / "dylan-grammars" / G2016
    ours = Parser(compile_grammar(load_grammar(folder, check_formulas=False))).parse(words)
    theirs = Parser(read_folder(str(folder))).parse(words)
    assert (ours.ok, ours.complete, str(ours.final)) == (theirs.ok, theirs.complete, str(theirs.final))
