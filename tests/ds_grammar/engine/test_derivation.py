"""Derivations of parses (ds_grammar/engine/derivation.py)."""

from __future__ import annotations

from functools import cache

import attrs
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar import DEFAULT_GRAMMAR, Parser
from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import Env
from ds_grammar.engine.derivation import Derivation, derivation_lines, derive, word_env
from ds_grammar.engine.interpreter import execute, wants_new_clause
from ds_grammar.engine.parser import AXIOM_REQUIREMENT
from ds_grammar.engine.tree import Tree

COLOURS = ("red", "blue", "green")
SHAPES = ("square", "circle")
SENTENCES = st.one_of(
    st.builds("this is a {} {} .".format, st.sampled_from(COLOURS), st.sampled_from(SHAPES)),
    st.builds("is this {} ?".format, st.sampled_from(COLOURS)),
    st.sampled_from(["what colour is this ?", "what is this ?", "no , it is a circle .",
                     "this is red . is it a square ?", "yes .", "what"]),
    st.lists(st.sampled_from(["this", "is", "a", "red", "square", "?", ".", "blorf", "uh",
                              "what", "no", "it"]), min_size=1, max_size=6).map(" ".join),
)


@cache
def parser() -> Parser:
    return Parser(DEFAULT_GRAMMAR)


def _derivation(text: str) -> tuple[list[str], Derivation]:
    words = text.split()
    return words, derive(parser(), words)


@given(SENTENCES)
def test_derivation_reaches_the_parse(text: str) -> None:
    words, d = _derivation(text)
    state = parser().parse(words, unknown="fail").state
    assert [s.word for s in d.steps] == words
    assert d.steps[-1].tree == state.tree
    assert [s.ok for s in d.steps] == [w.ok for w in parser().parse(words, unknown="fail").words]


@given(SENTENCES)
def test_derivation_replays_to_its_trees(text: str) -> None:
    """Each step, run again from the previous step's tree (the actions that fired, then
    the entry), gives that step's tree."""
    _, d = _derivation(text)
    g = parser().grammar
    actions = {ca.name: ca.action for ca in g.optional + g.nonoptional}
    tree, context = Tree.axiom(AXIOM_REQUIREMENT), ()
    prev = None
    for step in d.steps:
        if step.entry is None:
            assert step.tree == tree
            prev = "usr" if step.ok else prev
            continue
        env = word_env(parser(), "usr", prev)
        for f in step.fired:
            r = execute(actions[f.name], tree, _in(env, context))
            assert r is not None and f.at == tree.pointer
            tree, context = _continue(r, context)
        source_env = _in(env, context) if step.entry.left_adjust else env
        r = execute(step.entry.action, tree, source_env)
        assert r is not None
        tree, context = _continue(r, context)
        assert tree == step.tree and wants_new_clause(r) == step.new_clause
        prev = "usr"


def _in(env: Env, context: tuple[Tree, ...]) -> Env:
    """The parser's environment on a tree with earlier clauses: the latest complete one."""
    done = [t for t in context if t.is_complete(lambda x: isinstance(x, L.Req))]
    return attrs.evolve(env, context=tuple(done[-1:])) if context else env


def _continue(r: Tree, context: tuple[Tree, ...]) -> tuple[Tree, tuple[Tree, ...]]:
    if wants_new_clause(r):
        counters = tuple((k, v) for k, v in r.counters if k != "__addaxiom__")
        return Tree.axiom(AXIOM_REQUIREMENT).with_counters(counters), \
            context + (r.with_counters(counters),)
    return r, context


def test_the_derivation_of_a_question_names_entries_and_actions() -> None:
    _, d = _derivation("is this red ?")
    assert [(s.word, s.entry.name if s.entry else None) for s in d.steps] == [
        ("is", "copula"), ("this", "pronoun"), ("red", "concept"), ("?", "question")]
    # thinning: the subject "this" meets the copula's agreement requirement ?person(s3)
    assert [f.name for f in d.steps[2].fired] == ["thinning", "completion0", "anticipation1",
                                                   "anticipation0"]
    lines = derivation_lines(d)
    assert lines[0] == "  1 is" and "entry    copula" in lines[2]


def test_failed_and_passed_through_words_are_steps_without_an_entry() -> None:
    _, d = _derivation("uh this blorf")
    assert [(s.word, s.ok, s.entry) for s in d.steps if s.entry is None] == [
        ("uh", True, None), ("blorf", False, None)]
    assert "FAIL: skipped" in "\n".join(derivation_lines(d))


@cache
def dylan_parser() -> Parser:
    return Parser(DEFAULT_GRAMMAR, order="dylan")


@given(st.sampled_from(COLOURS), st.sampled_from(COLOURS), st.sampled_from(SHAPES))
def test_derivation_reaches_the_parse_through_a_repair(first: str, second: str,
                                                        shape: str) -> None:
    """DyLan's order: "this is a C1 sorry C2 S ." reads C2 as a repair of C1; the
    derivation still reaches the parse, with one repair step."""
    words = f"this is a {first} sorry {second} {shape} .".split()
    d = derive(dylan_parser(), words)
    state = dylan_parser().parse(words, unknown="fail").state
    assert [s.word for s in d.steps] == words
    assert d.steps[-1].tree == state.tree
    assert [s.word for s in d.steps if s.repair] == [second]
    assert "a repair of the words before it" in "\n".join(derivation_lines(d))
