"""Where the engine's actions are written (ds_grammar/grammar/sources.py)."""

from __future__ import annotations

from ds_grammar import DEFAULT_GRAMMAR, load_grammar
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.sources import Sources


def test_entries_follow_the_compiled_lexicon() -> None:
    """The i-th compiled entry of every word is the i-th lexical action the sources hold."""
    g = load_grammar(DEFAULT_GRAMMAR)
    engine, sources = compile_grammar(g), Sources.of(g)
    for word, entries in engine.lexicon.items():
        assert [la.name for la in sources.by_word[word]] == [e.name for e in entries]
        for i, la in enumerate(sources.by_word[word]):
            place = sources.entry(word, i)
            assert place is not None and f"lexicon.txt:{la.entry_location.line} " in place
    assert sources.entry("red", 99) is None and sources.entry("blorf", 0) is None


def test_computational_actions_by_name() -> None:
    sources = Sources.of(load_grammar(DEFAULT_GRAMMAR))
    assert "computational-actions.txt:" in (sources.action("thinning") or "")
    assert sources.action("no-such-action") is None
