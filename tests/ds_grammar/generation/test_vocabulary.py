"""The vocabulary of a grammar: what each word can contribute, read once per action."""

from __future__ import annotations

import shutil
from pathlib import Path

from ds_grammar.dialogue.speech_acts import DEFAULT_GRAMMAR
from ds_grammar.grammar.folder import engine_grammar, extended_grammar
from ds_grammar.generation.vocabulary import grammar_tests, template_names, word_vocabulary
from ttr.memo import clear_caches


def _cost(word: str) -> float:
    return float(len(word))


def _extended(tmp_path: Path, line: str) -> object:
    folder = tmp_path / "g"
    shutil.copytree(DEFAULT_GRAMMAR, folder)
    with open(folder / "lexicon.txt", "a", encoding="utf-8") as f:
        f.write(f"\n{line}\n")
    return extended_grammar(folder, DEFAULT_GRAMMAR)


def test_an_extended_grammars_vocabulary_is_what_reading_it_afresh_gives(tmp_path: Path) -> None:
    """The per-action memo never changes a result: the vocabulary of an extended grammar
    built over the memo filled by its base equals the one read with every memo empty."""
    base = engine_grammar(DEFAULT_GRAMMAR)
    word_vocabulary(base, _cost)  # fills the memo with the base's actions
    g = _extended(tmp_path, "pink attr_adj pink color")
    memoised = (word_vocabulary(g, _cost), grammar_tests(g), template_names(g.lexicon))
    clear_caches()
    fresh = (word_vocabulary(g, _cost), grammar_tests(g), template_names(g.lexicon))
    assert memoised[0].entries == fresh[0].entries
    assert (memoised[0].order, memoised[0].particle_order) == (fresh[0].order, fresh[0].particle_order)
    assert memoised[1:] == fresh[1:]
    assert "pink" in memoised[0].entries


def test_a_new_word_is_grouped_with_the_words_that_do_the_same(tmp_path: Path) -> None:
    """An adjective that does what "red" does except for its own name is its own word in
    the order (its name is what it says), not dropped as a variant of "red"."""
    g = _extended(tmp_path, "pink attr_adj pink color")
    v = word_vocabulary(g, _cost)
    assert "pink" in v.order and "red" in v.order
    assert {e.content for e in v.entries["pink"]} != {e.content for e in v.entries["red"]}
