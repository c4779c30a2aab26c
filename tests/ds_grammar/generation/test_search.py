"""The search for a goal's words (ds_grammar/generation/search.py) with our English grammar."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ds_grammar.dialogue.context import parser_for
from ds_grammar.dialogue.speech_acts import DEFAULT_GRAMMAR
from ds_grammar.engine.tokenize import tokenize
from ds_grammar.generation.generator import Generator, equivalent, generator_for
from ttr.types import Type


@pytest.fixture(scope="module")
def gen() -> Generator:
    return generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))


def _goal(gen: Generator, text: str) -> Type:
    return gen.parser.parse(tokenize(text)).state.semantics()


# a verb whose intransitive entry comes before its transitive one: the reading reported
# first after "see" lacks the object, the second one only the object's word
LATER_READING = ("i can see it", "you can see it", "i can know it .", "i can remember it",
                 "you can remember this")


@pytest.mark.parametrize("text", LATER_READING)
def test_a_later_reading_closer_to_the_goal_counts(gen: Generator, text: str) -> None:
    """The estimate after a word is that of the closest clean reading, not of the one
    reported first: the path through the transitive reading is no stall, and the search
    finds a sentence no longer than the original."""
    goal = _goal(gen, text)
    r = gen.generate(goal)
    back = gen.parser.parse(list(r.words)).state.semantics()
    assert equivalent(back, goal), (r.words, str(back), str(goal))
    assert len(r.words) <= len(tokenize(text)), r.words


def test_the_estimate_takes_the_closest_reading(gen: Generator) -> None:
    """After "i can see" the first reading (intransitive) lacks the object's word and
    the object relation, the second only the word: one more word at least."""
    text = "i can see it"
    goal = _goal(gen, text)
    state = gen.parser.start()
    for w in ("i", "can", "see"):
        state = state.advance(w)
    assert state.level.get(1) is not None  # two readings: the case this test is about
    assert gen.search(goal).score(state)[1] == 1


SENTENCES = (*LATER_READING, "this is red .", "what color is this ?",
             "do you know the color of this object ?", "this is not a blue triangle .",
             "what about the color of this object ?", "i can like it")


@settings(max_examples=len(SENTENCES))
@given(st.sampled_from(SENTENCES))
def test_search_estimate_is_admissible(text: str) -> None:
    """Law ``estimate_is_admissible``, for the estimate the search goes by
    (:meth:`~ds_grammar.generation.search.Search.score`): after every prefix of a
    sentence it is at most the words still to come."""
    g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
    toks = tokenize(text)
    goal = _goal(g, text)
    search = g.search(goal)
    state = g.parser.start()
    for i in range(len(toks) + 1):
        h = search.score(state)[1]
        assert h is not None and h <= len(toks) - i, (toks[:i], h)
        if i < len(toks):
            state = state.advance(toks[i])
