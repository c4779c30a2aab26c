"""The incremental parser on a small grammar (no shared data needed)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, rule

from ds_grammar.engine import labels as EL
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.errors import GrammarError
from ds_grammar.grammar.loader import load_grammar_texts
from ds_grammar import Parser
from ds_grammar.engine.parser import LoneDaughter, UnknownWord, dylan_edge_key, incompleteness
from ds_grammar.engine.semantics import maximal_semantics
from ds_grammar.engine.tree import Node, Tree
from ttr.parse import parse as parse_formula
from ttr.alpha import alpha_equivalent

LEXICON = """\
john proper john
mary proper mary
it pron this
snores v_intran snore
runs v_intran run
sees v_tran see
red adj red
.  assert A
"""

ACTIONS = r"""
proper(NAME)
IF      ?ty(e)
        ¬<\/0>Ex.x
THEN    put(ty(e))
        delete(?ty(e))
        ttrput([x==NAME:e|head==x:e])
ELSE    abort

pron(NAME)
IF      ?ty(e)
        </\0>?ty(t)
THEN    put(ty(e))
        delete(?ty(e))
        ttrput([x==NAME:e|head==x:e])
ELSE    abort

v_intran(PRED)
IF      ?ty(e>t)
        ¬<\/1>Ex.x
THEN    put(ty(e>t))
        delete(?ty(e>t))
        ttrput(R^(R ++ [e==PRED:es|head==e:es|p==subj(e, R.head):t]))
ELSE    abort

v_tran(PRED)
IF      ?ty(e>t)
        ¬<\/1>Ex.x
THEN    make(\/1)
        go(\/1)
        put(ty(e>(e>t)))
        ttrput(R1^R2^(R1 ++ (R2 ++ [e==PRED:es|head==e:es|p==subj(e, R2.head):t|p1==obj(e, R1.head):t])))
        go(/\1)
        make(\/0)
        go(\/0)
        put(?ty(e))
ELSE    abort

adj(PRED)
IF      ty(e)
        ¬<\/L>Ex.x
THEN    make(\/L)
        go(\/L)
        put(ty(e))
        ttrput([head:e|p==PRED(head):t])
        go(/\L)
        put(?+eval)
ELSE    abort

assert(X)
IF      ty(t)
        complete
THEN    do_nothing
ELSE    abort
"""

COMPUTATIONAL = r"""
intro-pred
IF      ?ty(t)
        ¬<\/1>Ex.x
        ¬<\/0>Ex.x
THEN    make(\/1)
        go(\/1)
        put(?ty(e>t))
        go(/\1)
        make(\/0)
        go(\/0)
        put(?ty(e))
ELSE    abort

completion
IF      ty(X)
        </\>Ex.x
THEN    go(/\)
ELSE    abort

anticipation1
IF      <\/1>Ex.?x
THEN    go(\/1)
ELSE    abort

anticipation0
IF      <\/0>Ex.?x
THEN    go(\/0)
ELSE    abort

*thinning
IF      ?X
        X
THEN    delete(?X)
ELSE    abort

*elimination
IF      ?ty(X)
        ¬Ex.fo(x)
        <\/1>ty(Y>X)
        <\/0>ty(Y)
        ¬<\/1>Ex.?x
        ¬<\/0>Ex.?x
THEN    beta-reduce
ELSE    abort

*link-evaluation
IF      ?+eval
        Ex.fo(x)
        <\/L>fo(X)
THEN    conjoin(X)
        delete(?+eval)
ELSE    abort
"""

GRAMMAR = compile_grammar(load_grammar_texts({"lexicon.txt": LEXICON, "lexical-actions.txt": ACTIONS,
                                               "computational-actions.txt": COMPUTATIONAL}, name="mini"))
WORDS = sorted(GRAMMAR.words)


@pytest.fixture(scope="module")
def parser() -> Parser:
    return Parser(GRAMMAR)


def same(t: object, text: str) -> bool:
    return alpha_equivalent(t, parse_formula(text))  # type: ignore[arg-type]


def test_intransitive_sentence(parser: Parser) -> None:
    r = parser.parse(["john", "snores", "."])
    assert r.ok and r.complete
    assert same(r.final, "[x==john:e|e==snore:es|head==e:es|p==subj(e, x):t]")


def test_transitive_sentence_keeps_labels_apart(parser: Parser) -> None:
    r = parser.parse(["john", "sees", "mary"])
    assert r.ok
    assert same(r.final, "[x==john:e|x1==mary:e|e==see:es|head==e:es|p==subj(e, x):t|p1==obj(e, x1):t]")


def test_link_adjunction_and_evaluation(parser: Parser) -> None:
    r = parser.parse(["john", "red", "snores"])
    assert r.ok
    assert same(r.final, "[x==john:e|p2==red(x):t|e==snore:es|head==e:es|p==subj(e, x):t]")


def test_partial_semantics_after_every_word(parser: Parser) -> None:
    r = parser.parse(["john", "sees"])
    assert same(r.words[0].semantics, "[x==john:e|e:es|head==e:es|p==subj(e, x):t]")
    assert not r.words[1].complete


def test_failed_word_is_skipped_like_dylan(parser: Parser) -> None:
    s = parser.start().advance("john")
    s2 = s.advance("mary")  # no place for a second subject
    assert not s2.last_ok
    assert s2.tree == s.tree
    assert s2.advance("snores").last_ok


def test_unknown_word_raises_a_grammar_error(parser: Parser) -> None:
    with pytest.raises(UnknownWord) as exc:
        parser.start().advance("blorp")
    assert isinstance(exc.value, GrammarError) and "blorp" in str(exc.value)
    assert not parser.start().advance("blorp", unknown="fail").last_ok


def test_states_are_immutable(parser: Parser) -> None:
    s = parser.start().advance("john")
    a = s.advance("snores")
    b = s.advance("runs")
    assert s.tree != a.tree and a.tree != b.tree
    assert s.advance("snores").tree == a.tree


def test_whole_string_tokenised(parser: Parser) -> None:
    r = parser.parse("John snores.")
    assert r.tokens == ("john", "snores", ".") and r.ok


def test_json_contract(parser: Parser) -> None:
    j = parser.parse(["john", "snores"]).to_json()
    assert set(j) == {"text", "tokens", "words", "ok", "final", "complete"}
    assert j["words"][0]["word"] == "john" and isinstance(j["final"], str)


@settings(max_examples=40)
@given(st.lists(st.sampled_from(WORDS), max_size=5))
def test_word_by_word_equals_whole_string(words: list[str]) -> None:
    p = Parser(GRAMMAR)
    whole = p.parse(words)
    s = p.start()
    for w, wr in zip(words, whole.words):
        s = s.advance(w)
        assert s.last_ok == wr.ok
        assert str(s.semantics()) == str(wr.semantics)
    assert s.tree == whole.state.tree


class WordByWord(RuleBasedStateMachine):
    """Stateful: feeding words one at a time agrees with parsing the prefix at once."""

    def __init__(self) -> None:
        super().__init__()
        self.parser = Parser(GRAMMAR)
        self.state = self.parser.start()
        self.words: list[str] = []

    @rule(word=st.sampled_from(WORDS))
    def feed(self, word: str) -> None:
        self.state = self.state.advance(word)
        self.words.append(word)

    @invariant()
    def agrees_with_whole_string(self) -> None:
        whole = Parser(GRAMMAR).parse(self.words)
        assert whole.state.tree == self.state.tree
        assert str(whole.state.semantics()) == str(self.state.semantics())


WordByWord.TestCase.settings = settings(max_examples=25, stateful_step_count=6, deadline=None)
test_word_by_word_stateful = WordByWord.TestCase


# ------------------------------------------------------------------ DyLan's edge order

TWO_ENTRIES = compile_grammar(load_grammar_texts({
    "lexicon.txt": "w open w\nw done w\n",
    "lexical-actions.txt": "open(PRED)\nIF ?ty(t)\nTHEN make(\\/0)\ngo(\\/0)\nput(?ty(e))\ngo(/\\0)\n"
                           "ELSE abort\n\n"
                           "done(PRED)\nIF ?ty(t)\nTHEN put(ty(t))\ndelete(?ty(t))\n"
                           "ttrput([e==PRED:es|head==e:es])\nELSE abort\n",
    "computational-actions.txt": COMPUTATIONAL}, name="two-entries"))


def test_dylan_order_reports_the_least_incomplete_parse_first() -> None:
    """The first lexical entry leaves two open nodes, the second none: DyLan's order reports
    the second (its edge leads to the less incomplete tree), oldest-first the first; both
    keep both parses."""
    dylan = Parser(TWO_ENTRIES, order="dylan").start().advance("w")
    assert dylan.complete and len(dylan.hypotheses) == 2
    oldest = Parser(TWO_ENTRIES, order="oldest-first").start().advance("w")
    assert not oldest.complete and len(oldest.hypotheses) == 2
    for old_or_unknown in ("newest-first", "sideways"):
        with pytest.raises(ValueError):
            Parser(TWO_ENTRIES, order=old_or_unknown)  # type: ignore[arg-type]


_ADDRESSES = ("0", "00", "01", "010", "011", "0L")


@st.composite
def _trees(draw: st.DrawFn) -> Tree:
    n = draw(st.integers(1, len(_ADDRESSES)))
    opened = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    return Tree.of([Node(a, frozenset({EL.Req(EL.Ty("e")) if o else EL.Ty("e")}))
                    for a, o in zip(_ADDRESSES[:n], opened)])


@settings(max_examples=60)
@given(_trees(), _trees(), st.booleans(), st.integers(0, 99), st.integers(0, 99), _trees())
def test_less_incomplete_edges_first(a: Tree, b: Tree, completion: bool,
                                     made_a: int, made_b: int, before: Tree) -> None:
    """Law of :func:`ds_grammar.engine.parser.dylan_edge_key`: of two edges of the same kind
    the one to a less incomplete tree comes first, whatever their creation order; a
    completion edge (``trp`` after other actions: ordered by the tree before ``trp``)
    comes after every other edge."""
    if incompleteness(a) < incompleteness(b):
        assert dylan_edge_key(a, None, made_a) < dylan_edge_key(b, None, made_b)
        if completion:
            assert dylan_edge_key(before, a, made_a) < dylan_edge_key(before, b, made_b)
    assert dylan_edge_key(a, None, made_a) < dylan_edge_key(b, before, made_b)
    assert 0.0 <= incompleteness(a) <= 1.0


# ------------------------------------------------------------------ a grammar fault


def test_a_node_left_with_one_fixed_daughter_is_a_grammar_error_naming_the_entry(
        tmp_path: Path) -> None:
    """An unlinted lexical action that makes ``\\/0`` and not ``\\/1`` leaves a tree with no
    semantics (DyLan's parser stops with an exception): the parse raises a GrammarError
    naming the entry's lexicon line and template, in both orders, never a ValueError; the
    other word of the grammar still parses."""
    folder = tmp_path
    (folder / "lexicon.txt").write_text("w done w\nv half v\n", encoding="utf-8")
    (folder / "lexical-actions.txt").write_text(
        "done(PRED)\nIF ?ty(t)\nTHEN put(ty(t))\ndelete(?ty(t))\n"
        "ttrput([e==PRED:es|head==e:es])\nELSE abort\n\n"
        "half(PRED)\nIF ?ty(t)\nTHEN make(\\/0)\ngo(\\/0)\nput(?ty(e))\ngo(/\\0)\n"
        "ELSE abort\n", encoding="utf-8")
    (folder / "computational-actions.txt").write_text(COMPUTATIONAL, encoding="utf-8")
    for order in ("oldest-first", "dylan"):
        parser = Parser(folder, order=order)  # type: ignore[arg-type]
        assert parser.parse("w").ok
        with pytest.raises(LoneDaughter) as e:
            parser.parse("v")
        assert isinstance(e.value, GrammarError) and e.value.address == "00"
        where = e.value.file
        assert "lexicon.txt:2 (v half v)" in where and "lexical-actions.txt:8 half(PRED)" in where
        assert "after the lexical action 'half' of 'v', node 00 has no sister 01" in str(e.value)
    with pytest.raises(GrammarError):  # a tree built by hand: no entry to name
        maximal_semantics(Tree.axiom(EL.Req(EL.Ty("t"))).make("0"))
