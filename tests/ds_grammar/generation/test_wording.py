"""Wording preferences estimated from example utterances (ds_grammar/generation/wording.py)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import parser_for
from ds_grammar.generation.wording import EOS, UNKNOWN, Wording, word_classes
from ds_grammar.grammar.corpus import Corpus, corpus_of_text, folder_corpus


def _ws(text: str) -> list[str]:
    """The words of ``text``."""
    return text.split()


CLASSES = {"this": "pro", "it": "pro", "is": "cop", "a": "det", "red": "adj", "blue": "adj",
           "square": "noun", "circle": "noun", "?": "q", "what": "wh"}
WORDS = sorted(CLASSES)
#: a slot whose values fall in two classes shares its count between them
SLOTS = (("%value", ("red", "square")), ("%colour", ("red", "blue")))

utterances = st.lists(st.sampled_from([*WORDS, "%value", "%colour", "zork"]), min_size=1,
                      max_size=6).map(tuple)
corpora = st.lists(utterances, max_size=8).map(lambda us: Corpus(tuple(us), SLOTS))
histories = st.lists(st.sampled_from(WORDS), max_size=6)


def _total(w: Wording, before: list[str]) -> float:
    return (sum(w.probability(x, before) for x in WORDS) + w.probability(EOS, before)
            + w.class_probability(UNKNOWN, before))


@given(corpora, histories)
def test_probabilities_sum_to_one(corpus: Corpus, before: list[str]) -> None:
    """Law ``probabilities_sum_to_one``: after any words, the grammar's words, the end and
    an unknown word share all the probability."""
    w = Wording.estimate(CLASSES, corpus)
    assert _total(w, before) == pytest.approx(1.0)


@given(corpora, utterances)
def test_probabilities_sum_to_one_after_an_example(corpus: Corpus, seen: tuple[str, ...]) -> None:
    """The same law after a prefix of an utterance the model was estimated from (the
    histories it has counts for)."""
    w = Wording.estimate(CLASSES, corpus + Corpus((seen,), SLOTS))
    before = [t for t in seen if t in CLASSES]
    for i in range(len(before) + 1):
        assert _total(w, before[:i]) == pytest.approx(1.0)


@given(corpora, histories)
def test_cost_counts_words(corpus: Corpus, words: list[str]) -> None:
    """Law ``cost_counts_words``: at least one a word, exactly one without examples."""
    assert Wording.estimate(CLASSES, corpus).cost(words) >= len(words)
    assert Wording.estimate(CLASSES, Corpus()).cost(words) == len(words)


@given(corpora, histories, st.sampled_from(WORDS))
def test_prefix_costs_grow(corpus: Corpus, words: list[str], more: str) -> None:
    """Law ``prefix_costs_grow``: the cost of saying words (without ending) never falls
    as a word is added."""
    w = Wording.estimate(CLASSES, corpus)

    def said(ws: list[str]) -> float:
        return sum(w.step(ws[:i], x) for i, x in enumerate(ws))

    assert said(words + [more]) >= said(words) + 1


def test_examples_generalise_over_a_class() -> None:
    """"blue" is never in the examples, but "red" is, in the same class."""
    w = Wording.estimate(CLASSES, corpus_of_text("this is a red square\nit is a circle"))
    assert w.cost(_ws("this is a blue square")) < w.cost(_ws("this is blue square"))
    assert w.cost(_ws("this is a blue square")) < w.cost(_ws("a blue square this is"))


def test_a_slot_stands_for_its_values() -> None:
    slot = corpus_of_text("it is a %colour square\n%colour: red, blue")
    plain = corpus_of_text("it is a square")
    for corpus in (slot, plain):
        assert Wording.estimate(CLASSES, corpus).probability("red", ["it", "is", "a"]) > 0
    assert Wording.estimate(CLASSES, slot).probability("red", ["it", "is", "a"]) > \
        Wording.estimate(CLASSES, plain).probability("red", ["it", "is", "a"])


def test_how_an_utterance_began_decides_its_end() -> None:
    """A question begun by its verb ends with "?" though the words before the end are
    a statement's."""
    w = Wording.estimate(CLASSES, corpus_of_text(
        "is this a red square ?\nis it a circle ?\nthis is a red square\nit is a circle"))
    question, statement = _ws("is it a blue square"), _ws("it is a blue square")
    assert w.probability(EOS, question) < w.probability(EOS, statement)
    assert w.probability("?", question) > w.probability("?", statement)
    assert w.probability(EOS, question + ["?"]) > w.probability(EOS, question)


def test_our_classes_are_our_templates() -> None:
    classes = word_classes(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")).grammar.lexicon)
    assert classes["red"] == classes["blue"] != classes["square"] == classes["circle"]
    assert classes["is"] == classes["'s"]
    assert folder_corpus(DEFAULT_GRAMMAR)  # lexicon/english ships its examples
