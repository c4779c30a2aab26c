"""Generation from record types (ds_grammar/generation/generator.py) with our English grammar."""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ds_grammar.dialogue.context import DialogueContext, parser_for
from ds_grammar.dialogue.speech_acts import DEFAULT_GRAMMAR
from ds_grammar.engine.tokenize import tokenize
from ds_grammar.errors import GrammarError
from ds_grammar.generation.generator import (
    Generator,
    NoSentence,
    equivalent,
    generate,
    generator_for,
)
from ds_grammar.grammar.corpus import CORPUS_FILE, Corpus, corpus_of_text
from ttr.parse import parse as rt


def _ws(text: str) -> list[str]:
    """The words of ``text``."""
    return text.split()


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
    *FLUENCY_GOALS, "what is the color of this square ?",
    "do you know the color of this object ?",
    "what about the color of this object ?", "no , it is a red circle .",
    "this is not a blue triangle .",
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


# ------------------------------------------------------------------ wording preferences


@pytest.mark.parametrize("text, first", [
    ("what colour is this ?", "what"),  # the wh-word first, then the copula
    ("this is what colour ?", "what"),
    ("is this blue ?", "is"),
    ("this is ?", "what"),  # "what is this ?": a word more, but the conventional question
    ("is it a red square ?", "is"),  # a polar question ends with "?"
])
def test_the_conventional_question_is_preferred(gen: Generator, text: str, first: str) -> None:
    words = _round_trip(gen, text)
    assert words[0] == first and words[-1] == "?", words


@pytest.mark.parametrize("text", ["this is a red square .", "this is red square"])
def test_the_article_is_kept(gen: Generator, text: str) -> None:
    """English word order with its article, though "this is red square" parses to the
    same record type with a word less."""
    assert _round_trip(gen, text) == ["this", "is", "a", "red", "square"]


def test_the_wording_comes_from_the_example_utterances(gen: Generator) -> None:
    """The folder's example utterances rank the realisations; without them every word
    costs one and nothing is dispreferred."""
    d = gen.dispreference
    assert d(_ws("this is what color ?")) > d(_ws("what color is this ?"))
    assert d(_ws("what color this is ?")) > d(_ws("what color is this ?"))
    assert d(_ws("is it blue")) > d(_ws("is it blue ?"))
    assert gen.wording.cost(_ws("red square")) > gen.wording.cost(_ws("a red square"))
    assert d(["correct"]) > d(["yes"])
    plain = generator_for(gen.parser, Corpus())
    assert plain is not gen and plain.wording.cost(_ws("square is this")) == 3
    assert plain.dispreference(_ws("this is what color ?")) == 0


def test_the_generator_is_memoised_by_the_corpus_content(gen: Generator) -> None:
    folder = corpus_of_text((Path(DEFAULT_GRAMMAR) / CORPUS_FILE).read_text())
    assert generator_for(gen.parser, folder) is gen  # the same utterances, read again
    other = corpus_of_text("this is red\nthis is a square")
    assert generator_for(gen.parser, other) is not gen
    assert generator_for(gen.parser, other) is generator_for(gen.parser, other + Corpus())


def test_in_context_the_preferred_words_among_the_cheapest() -> None:
    ctx = DialogueContext.new(participants=("T", "L")).turn("L", "is this red ?")
    assert generate(ctx.turn("T", "yes").agreed(), ctx, speaker="T").words == ("yes",)
    ctx = DialogueContext.new(participants=("T", "L")).turn("L", "what is this ?")
    r = generate(ctx.turn("T", "a red square").agreed(), ctx, speaker="T")
    assert r.words == ("a", "red", "square")  # not "red square": the article is kept


def test_words_are_said_as_often_as_the_goal_has_them(gen: Generator) -> None:
    """"the" twice for two definite noun phrases; a value once ("square square" would be
    a self-repair)."""
    words = _round_trip(gen, "the shape of the object is square")
    assert words.count("the") == 2 and words.count("square") == 1


# ------------------------------------------------------------------ DyLan's grammar


def _dylan(shared_dir: Path) -> tuple[Path, list[Path]]:
    burchak = shared_dir / "corpora" / "burchak"
    return (shared_dir / "dylan-grammars" / "2017-english-ttr",
            [burchak / "dialogues.txt", burchak / "slot-values.txt"])


def test_dylan_2017_in_english_word_order(shared_dir: Path) -> None:
    """DyLan's 2017 grammar knows nothing of our templates; the BURCHAK utterances give
    the word order ("red square this is" parses to the same record type)."""
    folder, corpus = _dylan(shared_dir)
    p = parser_for(folder, ("usr", "sys"))
    goal = p.parse(tokenize("this is a red square")).state.semantics()
    r = generator_for(p, corpus).generate(goal)
    assert r.words == ("this", "is", "a", "red", "square")
    assert p.parse(list(r.words)).ok
    again = generate(goal, grammar=folder, corpus=corpus)
    assert again.words == r.words
    assert generator_for(p, corpus).dispreference(_ws("red square this is")) > \
        generator_for(p, corpus).dispreference(list(r.words))


def test_dylan_2017_questions(shared_dir: Path) -> None:
    folder, corpus = _dylan(shared_dir)
    p = parser_for(folder, ("usr", "sys"))
    for text in ("what is this ?", "what color is this ?"):
        goal = p.parse(tokenize(text)).state.semantics()
        words = generator_for(p, corpus).generate(goal).words
        assert words[0] == "what" and words[-1] == "?", words


def test_results_are_cached_per_corpus(gen: Generator) -> None:
    """The cache of :func:`generate` is keyed by the wording too: without examples the
    shortest words win."""
    goal = _goal(gen, "this is a red square .")
    assert generate(goal).words == ("this", "is", "a", "red", "square")
    shortest = generate(goal, corpus=Corpus())
    assert len(shortest.words) == 4 and generate(goal, corpus=Corpus()) is shortest
    assert generate(goal).words == ("this", "is", "a", "red", "square")


def test_agreement_is_the_grammar_s(gen: Generator) -> None:
    """The generator says only what the grammar parses: words whose entries differ in a
    label a condition reads (person, number) are tried apart, so once the grammar rejects
    "john like mary" the generator says "john likes mary"."""
    words = _round_trip(gen, "john likes mary")
    assert gen.parser.parse(words, unknown="fail").ok
    if not gen.parser.parse(["john", "like", "mary"], unknown="fail").ok:
        assert words == ["john", "likes", "mary"]
