from __future__ import annotations

import string

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar import DEFAULT_GRAMMAR
from tutoring.app.vocabulary import Vocabulary, VocabularyError, read_lines

ENGLISH = Vocabulary.from_folder(DEFAULT_GRAMMAR)
new_words = st.text(string.ascii_lowercase, min_size=3, max_size=10).filter(
    lambda w: w not in ENGLISH.words)


def test_categories_and_attribute_class_are_read_off_the_lexicon() -> None:
    assert ENGLISH.categories == ("color", "shape")
    assert ENGLISH.attribute_class == "attr"
    assert ENGLISH.category_of("red") == "color" and ENGLISH.category_of("circle") == "shape"
    assert ENGLISH.category_of("john") is None


def test_a_colour_line_is_the_exemplar_colour_lines_with_the_word_replaced() -> None:
    ex = ENGLISH.exemplar("color")
    ours = [line.substituted({ex: "pink"}) for line in ENGLISH.lines if line.word == ex]
    assert list(ENGLISH.value_lines("pink", "color")) == ours
    parsed = read_lines("\n".join(ENGLISH.value_lines("pink", "color")))
    assert {(p.template, p.args) for p in parsed} == {
        (p.template, tuple("pink" if a == ex else a for a in p.args))
        for p in ENGLISH.lines if p.word == ex}


def test_a_new_category_gets_an_attribute_noun_and_its_values_the_first_template() -> None:
    lines = ENGLISH.lines_for("wooden", "material")
    v = ENGLISH.extend(lines)
    assert "material" in v.categories and v.category_of("wooden") == "material"
    assert all(line.split()[-1] in ("attr", "material") for line in lines)


@given(new_words, st.sampled_from(ENGLISH.categories))
def test_extension_makes_the_word_a_value_of_its_category(word: str, category: str) -> None:
    v = ENGLISH.extend(ENGLISH.value_lines(word, category))
    assert v.category_of(word) == category
    assert v.categories == ENGLISH.categories


@given(new_words, new_words)
def test_extension_by_a_new_category_adds_exactly_that_category(word: str, category: str) -> None:
    if word == category:
        return
    v = ENGLISH.extend(ENGLISH.lines_for(word, category))
    assert v.categories == ENGLISH.categories + (category,)
    assert v.category_of(word) == category


def test_words_that_cannot_be_lexicon_words_are_refused() -> None:
    for bad in ("Pink", "pi nk", "", "x" * 40, "a\tb", "é"):
        with pytest.raises(VocabularyError):
            ENGLISH.value_lines(bad, "color")
