"""Maximal semantics of partial trees, as DyLan reports it."""

from __future__ import annotations

from ds_grammar.engine import labels as L
from ds_grammar.grammar.readers import read_label
from ds_grammar.engine.semantics import maximal_semantics
from ds_grammar.engine.tree import Tree
from ttr.parse import parse as parse_formula
from ttr.alpha import alpha_equivalent


def fo(text: str) -> L.Fo:
    return L.Fo(parse_formula(text))


def same(t: object, text: str) -> bool:
    return alpha_equivalent(t, parse_formula(text))  # type: ignore[arg-type]


def test_axiom_is_an_underspecified_event() -> None:
    assert same(maximal_semantics(Tree.axiom(read_label("?ty(t)"))), "[e1:es|head==e1:es]")


def test_subject_only_tree_gets_an_underspecified_predicate() -> None:
    t = Tree.axiom(read_label("?ty(t)")).make("0").make("1")
    t = t.go_to("00").put(L.Ty("e")).put(fo("[x1==this:e|head==x1:e]"))
    t = t.go_to("01").put(read_label("?ty(e>t)")).go_to("0")
    assert same(maximal_semantics(t), "[e3 : es|x1==this : e|head==e3 : es|p2==subj(e3, x1) : t]")


def test_question_feature_adds_question_of_head() -> None:
    t = Tree.axiom().put(L.Ty("t")).put(fo("[x1==this:e|head==x1:e]")).put(L.Feature("+Q"))
    assert same(maximal_semantics(t), "[x1==this:e|head==x1:e|p==question(x1):t]")


def test_linked_tree_is_conjoined_with_heads_identified() -> None:
    t = Tree.axiom().put(L.Ty("cn")).put(fo("[pred1:cn|head==pred1:cn]"))
    t = t.make("L").go_to("0L").put(L.Ty("cn")).put(fo("[head:cn|p==shape(head):t]")).go_to("0")
    assert same(maximal_semantics(t), "[pred1:cn|head==pred1:cn|p==shape(pred1):t]")


def test_unfixed_node_without_fixed_daughters() -> None:
    t = Tree.axiom(read_label("?ty(t)")).make("*").go_to("0*")
    t = t.put(L.Ty("e")).put(read_label("?Ex.tn(x)")).put(fo("[x1==red:e|head==x1:e]")).go_to("0")
    assert same(maximal_semantics(t), "[e1:es|head==e1:es|x1==red:e]")


def test_semantics_does_not_change_the_tree() -> None:
    t = Tree.axiom(read_label("?ty(t)")).make("0").make("1").go_to("00")
    before = t
    maximal_semantics(t)
    assert t == before and t.counters == before.counters


def test_memos_are_transparent() -> None:
    """Law ``memos_are_transparent`` (:func:`maximal_semantics` by tree identity,
    ``formulas.apply``/``conjoin``/``remove_head`` by argument identity): what a memo hands
    back is what computing afresh gives, to the printed field order, and one tree asked
    twice gives the same object."""
    from ds_grammar import Parser
    from ttr.memo import clear_caches

    from .test_parser import GRAMMAR

    parser = Parser(GRAMMAR)
    trees = []
    for text in ("john sees mary .", "it snores", "john red sees it", "mary runs red"):
        state = parser.start()
        for w in text.split():
            state = state.advance(w, unknown="fail")
            trees.append(state.tree)
    memo = [str(maximal_semantics(t)) for t in trees]
    assert all(maximal_semantics(t) is maximal_semantics(t) for t in trees)
    for t, want in zip(trees, memo):
        clear_caches()
        assert str(maximal_semantics(t)) == want
