"""What a compiled action says, read off its syntax tree (ds_grammar/generation/reading.py)."""

from __future__ import annotations

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import parser_for
from ds_grammar.engine import labels as EL
from ds_grammar.generation.generator import generator_for
from ds_grammar.generation.reading import (
    formula_names,
    inert,
    is_idle,
    label_tests,
    mask,
    personal_values,
    puts_speaker,
    ways,
)
from ds_grammar.grammar.readers import read_action


def _action(*lines: str):
    return read_action(list(lines))


def test_ways_through_nested_ifs_leave_out_aborts() -> None:
    a = _action("IF ?ty(e)", "THEN IF +Q", "     THEN put(+a)", "     ELSE put(+b)",
                "ELSE abort")
    assert [[str(e) for e in w] for w in ways(a)] == [["put(+a)"], ["put(+b)"]]
    assert ways(_action("IF ?ty(e)", "THEN abort", "ELSE abort")) == []


def test_idle_actions_never_change_the_tree() -> None:
    assert is_idle(_action("IF ?ty(e)", "THEN do_nothing", "ELSE abort"))
    assert not is_idle(_action("IF ?ty(e)", "THEN do_nothing", "put(+a)", "ELSE abort"))


def test_formula_names_are_the_values_put() -> None:
    a = _action("IF ?ty(e)", "THEN ttrput([x==red : e|p==color(x) : t|pred==square(x) : cn])",
                "ELSE abort")
    assert formula_names(a) == {"red", "color", "square"}
    # a condition's formula is read, not put
    b = _action("IF fo([x==blue : e])", "THEN put(+a)", "ELSE abort")
    assert formula_names(b) == frozenset()


def test_a_metavariable_individual_is_whoever_speaks() -> None:
    a = _action("IF ?ty(e)", "THEN IF Speaker(X)", "     THEN ttrput([x==X : e|head==x : e])",
                "     ELSE ttrput([x==i : e|head==x : e])", "ELSE abort")
    assert puts_speaker(a) and personal_values(a) == {"i"}
    assert not puts_speaker(_action("IF ?ty(e)", "THEN ttrput([x==it : e])", "ELSE abort"))


def test_a_label_no_condition_reads_is_masked() -> None:
    of = _action("IF ty(e)", "THEN put(class(of))", "ELSE abort")
    for_ = _action("IF ty(e)", "THEN put(class(for))", "ELSE abort")
    assert mask(of, frozenset(), frozenset()) == mask(for_, frozenset(), frozenset())
    read = label_tests([_action("IF class(X)", "THEN put(+a)", "ELSE abort")])
    assert read == {("class", (None,))}
    assert mask(of, frozenset(), read) != mask(for_, frozenset(), read)
    only_obj = label_tests([_action("IF ¬class(obj)", "THEN put(+a)", "ELSE abort")])
    assert inert(EL.Pred("class", ("of",)), only_obj)
    assert not inert(EL.Pred("class", ("obj",)), only_obj)


def test_a_label_a_condition_reads_keeps_its_names() -> None:
    s3 = _action("IF ?ty(e)", "THEN put(person(s3))", "ELSE abort")
    nons3 = _action("IF ?ty(e)", "THEN put(person(nons3))", "ELSE abort")
    read = label_tests([_action("IF person(s3)", "THEN put(+a)", "ELSE abort")])
    hidden = frozenset({"s3", "nons3"})
    assert mask(s3, hidden, read) != mask(nons3, hidden, read)
    assert mask(s3, hidden, frozenset()) == mask(nons3, hidden, frozenset())


def test_mask_hides_the_names_asked_for() -> None:
    red = _action("IF ?ty(e)", "THEN ttrput([x==red : e])", "ELSE abort")
    blue = _action("IF ?ty(e)", "THEN ttrput([x==blue : e])", "ELSE abort")
    assert mask(red, frozenset(), frozenset()) != mask(blue, frozenset(), frozenset())
    assert mask(red, frozenset({"red", "blue"}), frozenset()) == \
        mask(blue, frozenset({"red", "blue"}), frozenset())


def test_our_words_with_the_same_actions_are_one_group() -> None:
    """"is" and "'s" do the same: one stands for both; the colour words and the
    prepositions differ in what they say."""
    g = generator_for(parser_for(DEFAULT_GRAMMAR, ("usr", "sys")))
    order = g.vocabulary.order
    assert sum(w in order for w in ("is", "'s")) == 1
    assert all(w in order for w in ("red", "blue", "of", "for"))
    assert ("class", ("obj",)) in g.vocabulary.tests
