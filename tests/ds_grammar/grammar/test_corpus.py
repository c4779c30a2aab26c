"""Example utterances of a grammar folder (ds_grammar/grammar/corpus.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import parser_for
from ds_grammar.errors import GrammarError, GrammarSyntaxError
from ds_grammar.grammar.corpus import (
    CORPUS_FILE,
    Corpus,
    corpus_of_text,
    folder_corpus,
    read_corpus,
)


def test_the_format() -> None:
    c = corpus_of_text("""# a comment
// another

this is red
T: what colour is this?
usr:  it is %colorvalue. <rt> -- Info(color=%colorvalue)
  --> 0:[sa:info(usr, color : red), Ty(t)]
sys:  <none> <rt> -- listen()
%colorvalue: Red, blue
""")
    assert c.utterances == (("this", "is", "red"), ("what", "color", "is", "this", "?"),
                            ("it", "is", "%colorvalue", "."))
    assert c.values("%colorvalue") == ("red", "blue") and c.values("%shape") == ()


def test_slots_declared_in_another_file_and_merged(tmp_path: Path) -> None:
    (tmp_path / "a.txt").write_text("it is %c\n%c: red\n")
    (tmp_path / "b.txt").write_text("%c: blue, red\n")
    c = read_corpus([tmp_path / "a.txt", tmp_path / "b.txt"])
    assert c.utterances == (("it", "is", "%c"),) and c.values("%c") == ("red", "blue")
    assert read_corpus(tmp_path / "a.txt") == corpus_of_text("it is %c\n%c: red")


def test_a_declaration_without_values_is_a_syntax_error() -> None:
    with pytest.raises(GrammarSyntaxError) as e:
        corpus_of_text("this is red\n  %colour:   \n", "ex.txt")
    assert str(e.value).startswith("ex.txt:2:") and "^" in str(e.value)


def test_an_unreadable_file_is_a_grammar_error(tmp_path: Path) -> None:
    with pytest.raises(GrammarError, match="cannot read"):
        read_corpus(tmp_path / "missing.txt")
    (tmp_path / "latin1.txt").write_bytes(b"caf\xe9\n")
    with pytest.raises(GrammarError, match="not UTF-8"):
        read_corpus(tmp_path / "latin1.txt")


def test_a_changed_file_is_read_again(tmp_path: Path) -> None:
    f = tmp_path / "ex.txt"
    f.write_text("this is red\n")
    assert read_corpus(f).utterances == (("this", "is", "red"),)
    f.write_text("this is a square\n")
    assert read_corpus(f).utterances == (("this", "is", "a", "square"),)


def test_folders(tmp_path: Path) -> None:
    assert folder_corpus(DEFAULT_GRAMMAR) == read_corpus(Path(DEFAULT_GRAMMAR) / CORPUS_FILE)
    assert len(folder_corpus(DEFAULT_GRAMMAR).utterances) > 100
    assert folder_corpus(tmp_path) == Corpus() and not folder_corpus(tmp_path)


def test_the_burchak_dialogues(shared_dir: Path) -> None:
    burchak = shared_dir / "corpora" / "burchak"
    c = read_corpus([burchak / "dialogues.txt", burchak / "slot-values.txt"])
    assert ("it", "is", "%colorvalue", ".") in c.utterances
    assert "red" in c.values("%colorvalue") and "square" in c.values("%shapevalue")
    assert not any(t.startswith(("<", "--")) or t.endswith(":") for u in c.utterances for t in u)


words = st.lists(st.sampled_from(["this", "is", "a", "red", "square", "?", "what"]),
                 min_size=1, max_size=6)


@given(st.lists(words, max_size=5), st.sampled_from(["", "T: ", "usr:  "]),
       st.sampled_from(["", " <rt>", " -- Info(x)", " <rt> -- Ack()"]))
def test_the_utterances_are_read_back(lines: list[list[str]], speaker: str, tail: str) -> None:
    """Whatever the speaker label and annotation, the utterances are their words."""
    text = "\n".join(speaker + " ".join(ws) + tail for ws in lines)
    assert corpus_of_text(text).utterances == tuple(tuple(ws) for ws in lines)


def test_our_example_utterances_are_sentences_of_our_grammar() -> None:
    """Every example utterance of lexicon/english parses (each slot filled with each of
    its values): the wording is learnt from what the grammar says."""
    parser = parser_for(DEFAULT_GRAMMAR, ("usr", "sys"))
    corpus = folder_corpus(DEFAULT_GRAMMAR)
    for u in corpus.utterances:
        for i in range(max((len(corpus.values(t)) for t in u), default=1)):
            words = [corpus.values(t)[i % len(corpus.values(t))] if corpus.values(t) else t
                     for t in u]
            assert parser.parse(words, unknown="fail").ok, words
