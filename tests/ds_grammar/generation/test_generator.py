"""Generation from record types (ds_grammar/generation/generator.py) with our English grammar."""

from __future__ import annotations

from itertools import pairwise

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ds_grammar.dialogue.context import DialogueContext, parser_for
from ds_grammar.errors import GrammarError
from ds_grammar.generation.generator import Generator, NoSentence, equivalent, generate, generator_for
from ds_grammar.dialogue.speech_acts import DEFAULT_GRAMMAR
from ds_grammar.engine.tokenize import tokenize
from ttr.parse import parse as rt

COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")


@pytest.fixture(scope="module")
def gen() -> Generator:
    return generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))


def _goal(gen: Generator, text: str):
    return gen.parser.parse(tokenize(text)).state.semantics()


def _round_trip(gen: Generator, text: str) -> list[str]:
    goal = _goal(gen, text)
    r = gen.generate(goal)
    back = gen.parser.parse(list(r.words)).state.semantics()
    assert equivalent(back, goal), (r.words, str(back), str(goal))
    return list(r.words)


@pytest.mark.parametrize("text, words", [
    ("this is red.", ["this", "is", "red"]),
    ("the shape is square.", ["the", "shape", "is", "square"]),
    ("this is not red.", ["this", "is", "not", "red"]),
    ("a square.", ["a", "square"]),
    ("yes.", ["yes"]),
])
def test_round_trip_shortest(gen: Generator, text: str, words: list[str]) -> None:
    assert _round_trip(gen, text) == words


@pytest.mark.parametrize("text", ["this is a red square.", "is this red?", "i don't know."])
def test_round_trip_equivalent(gen: Generator, text: str) -> None:
    words = _round_trip(gen, text)
    assert len(words) <= len(tokenize(text))


def test_words_that_add_nothing_are_pruned(gen: Generator) -> None:
    """"also", "uh", "please" leave the tree as it was: never part of a generated sentence."""
    r = gen.generate(_goal(gen, "this is green."))
    assert not {"also", "uh", "please", "so", "and"} & set(r.words)


def test_vocabulary_excludes_other_values(gen: Generator) -> None:
    cands = gen.candidates(_goal(gen, "this is red."))
    assert "red" in cands and "is" in cands and "this" in cands
    assert not {"blue", "square", "circle", "know"} & set(cands)


def test_vocabulary_leaves_out_idle_words(gen: Generator) -> None:
    """"so", "called", "job" never change the tree (every branch do_nothing or abort)."""
    for text in ("this is red.", "what colour is this?", "good job."):
        assert not {"so", "called", "job"} & set(gen.candidates(_goal(gen, text)))


def test_vocabulary_question_negation_and_persons(gen: Generator) -> None:
    plain = set(gen.candidates(_goal(gen, "this is red.")))
    assert not {"what", "which", "?", "not", "i", "you"} & plain
    assert {"?"} <= set(gen.candidates(_goal(gen, "is this red?")))
    assert {"what", "?"} <= set(gen.candidates(_goal(gen, "what colour is this?")))
    assert {"i", "not", "do", "know"} <= set(gen.candidates(_goal(gen, "i don't know.")))


def test_no_sentence_is_a_grammar_error_and_terminates(gen: Generator) -> None:
    with pytest.raises(NoSentence) as e:
        gen.generate(rt("[x1==blorp : e|head==x1 : e]"))
    assert isinstance(e.value, GrammarError)
    assert "no sentence" in str(e.value)
    with pytest.raises(NoSentence):  # four words cannot be found in three parser steps
        gen.generate(_goal(gen, "this is a red square."), max_states=3)


def test_generation_in_context_gives_the_short_answer() -> None:
    ctx = DialogueContext.new().turn("T", "what colour is this?")
    goal = ctx.turn("L", "red.").agreed()  # what the learner wants established
    r = generate(goal, ctx, speaker="L")
    assert r.words in (("red",), ("red", "."))
    assert equivalent(ctx.turn("L", list(r.words)).agreed(), goal)


def test_minus_cd_generates_a_full_sentence() -> None:
    ctx = DialogueContext.new(cd=False).turn("T", "what colour is this?")
    goal = DialogueContext.new().turn("L", "this is red.").agreed()
    r = generate(goal, ctx, speaker="L")
    assert r.words == ("this", "is", "red")  # a complete clause (the turn's end closes it)
    assert ctx.turn("L", list(r.words)).turns[-1].ok  # -CD accepts it


def test_json_contract(gen: Generator) -> None:
    r = gen.generate(_goal(gen, "a square."))
    j = r.to_json()
    assert set(j) == {"goal", "ok", "words", "text", "semantics"}
    assert j["ok"] and j["text"] == "a square"


@settings(max_examples=6)
@given(st.sampled_from(COLOURS), st.sampled_from(SHAPES))
def test_generate_round_trip(colour: str, shape: str) -> None:
    """Law ``generate_round_trip``: the generated words parse back to a record type
    equivalent to the goal (subtype both ways up to relabelling), no longer than the
    sentence the goal came from."""
    g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
    text = f"the colour is {colour}." if shape == "circle" else f"this is a {shape}."
    words = _round_trip(g, text)
    assert len(words) <= len(tokenize(text))


# Generated sentences are sentences a speaker would say. The grammar reads a second
# value of the same class at the same place as a self-repair ("the shape shape is square
# square" parses to the semantics of "the shape is square"), so the round trip alone does
# not rule such strings out; the generator never says a word twice in a row, and a
# pronoun takes no prepositional phrase ("this of square is shape").
FLUENCY_GOALS = [
    "the shape is square.", "the colour is red.", "this is red.", "this is a red square.",
    "this square is red.", "a square.", "red square.", "is this red?",
    "what colour is this?", "what is this?", "the shape?", "this is not red.",
    "i don't know.", "it is a shape of square.", "yes.", "good job.",
]
PREPOSITIONS = {"of", "for", "with"}
PRONOUNS = {"this", "that", "it"}


@pytest.mark.parametrize("text", FLUENCY_GOALS)
def test_generated_sentence_is_fluent(gen: Generator, text: str) -> None:
    """No word said twice in a row, no preposition right after a pronoun, and the words
    parse back to a record type equivalent to the goal."""
    goal = _goal(gen, text)
    r = gen.generate(goal)
    words = list(r.words)
    assert all(a != b for a, b in pairwise(words)), words
    assert not any(a.rstrip("s") == b.rstrip("s") for a, b in pairwise(words)), words
    assert not any(a in PRONOUNS and b in PREPOSITIONS for a, b in pairwise(words)), words
    back = gen.parser.parse(words).state.semantics()
    assert equivalent(back, goal), (words, str(back), str(goal))


def test_self_repair_string_is_equivalent_but_not_generated(gen: Generator) -> None:
    """Why the round trip is not enough: the word salad parses to the goal itself."""
    goal = _goal(gen, "the shape is square.")
    salad = gen.parser.parse(["the", "shape", "shape", "is", "square", "square"])
    assert salad.ok and equivalent(salad.state.semantics(), goal)
    assert gen.generate(goal).words == ("the", "shape", "is", "square")


def test_a_pronoun_takes_no_preposition(gen: Generator) -> None:
    p = gen.parser
    assert not p.parse(["this", "of", "square", "is", "shape"], unknown="fail").ok
    assert not p.parse(["it", "for", "the", "shape"], unknown="fail").ok
    assert not p.parse(["the", "shape", "is", "square", "of", "it"], unknown="fail").ok
    for text in ("the shape of this is square .", "square for the shape .",
                 "what is the color of this ?", "lets try again with the shape .",
                 "it is a shape of square ."):
        assert p.parse(text.split(), unknown="fail").ok, text


def test_no_wasted_clause_or_bare_value_pp(gen: Generator) -> None:
    """The goal of "the shape of this is square" was once reached by "square of square is
    shape . the shape of this is square" (the first clause is lost to the context) and
    "the shape shape is square square of it": now the plain sentence."""
    goal = _goal(gen, "the shape of this is square.")
    r = gen.generate(goal, max_words=6, max_states=40000)
    assert r.words == ("the", "shape", "of", "this", "is", "square")


ADMISSIBLE_SENTENCES = (
    *FLUENCY_GOALS, "what is the color of this square ?", "do you know the color of this object ?",
    "what about the color of this object ?", "no , it is a red circle .", "this is not a blue triangle .",
    "what 's the name of the shape ?", "do you know what color this object is ?",
)


@settings(max_examples=len(ADMISSIBLE_SENTENCES))
@given(st.sampled_from(ADMISSIBLE_SENTENCES))
def test_estimate_is_admissible(text: str) -> None:
    """Law ``estimate_is_admissible``: after every prefix of a sentence the estimate of the
    words still needed for the sentence's own semantics is at most the words still to come
    (so the A* search's first solution is a shortest one)."""
    g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
    toks = tokenize(text)
    goal = _goal(g, text)
    state = g.parser.start()
    for i in range(len(toks) + 1):
        h = g.estimate(goal, state)
        assert h is not None and h <= len(toks) - i, (toks[:i], h)
        if i < len(toks):
            state = state.advance(toks[i])


def test_no_sentence_when_no_word_can_put_a_shape(gen: Generator) -> None:
    """A goal shape no candidate word can put: NoSentence at once, no search."""
    with pytest.raises(NoSentence) as e:
        gen.generate(rt("[x1==blorp : e|head==x1 : e]"), max_states=10**6)
    assert "no word" in str(e.value)
    assert gen.estimate(rt("[x1==blorp : e|head==x1 : e]")) is None


# ------------------------------------------------------------------ preferences


@pytest.mark.parametrize("text, first", [
    ("what colour is this ?", "what"),  # the wh-word first, then the copula
    ("this is what colour ?", "what"),
    ("is this blue ?", "is"),
    ("this is ?", "what"),  # "what is it ?": longer, but no question without its wh-word
])
def test_the_conventional_question_is_preferred(gen: Generator, text: str, first: str) -> None:
    words = _round_trip(gen, text)
    assert words[0] == first and words[-1] == "?", words
    assert gen.dispreference(words, True) == 0


def test_dispreferences_are_read_off_the_lexical_entries(gen: Generator) -> None:
    d = gen.dispreference
    assert d(["this", "is", "what", "color", "?"], True) > 0  # wh in situ, uninverted
    assert d(["what", "color", "this", "is", "?"], True) > 0  # uninverted
    assert d(["is", "it", "blue", "."], True) > 0  # a question ending in "."
    assert d(["red", "square"], False) > d(["a", "red", "square"], False) == 0
    assert d(["correct"], False) > d(["yes"], False) == 0


def test_in_context_the_preferred_words_among_the_cheapest() -> None:
    ctx = DialogueContext.new(participants=("T", "L")).turn("L", "is this red ?")
    assert generate(ctx.turn("T", "yes").agreed(), ctx, speaker="T").words == ("yes",)
    ctx = DialogueContext.new(participants=("T", "L")).turn("L", "what is this ?")
    r = generate(ctx.turn("T", "a red square").agreed(), ctx, speaker="T")
    assert r.words == ("a", "red", "square")  # not "red square": the article is kept
