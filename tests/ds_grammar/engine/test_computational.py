"""Tests of ds_grammar/engine/computational.py: the non-optional fixpoint and ``may_succeed``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine import computational as C
from ds_grammar.engine.actions import Env, IfThenElse
from ds_grammar.engine.interpreter import execute
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.readers import read_action, read_label
from ds_grammar.grammar.loader import load_grammar
from ds_grammar import Parser
from ds_grammar.engine.tree import Node, Tree
from ttr.parse import parse as parse_formula

from .test_parser import GRAMMAR

_LABELS = [read_label(s) for s in (
    "?ty(t)", "ty(t)", "?ty(e)", "ty(e)", "?ty(e>t)", "ty(e>t)", "ty(e>(e>t))", "ty(cn)",
    "?ty(cn)", "+Q", "+eoc", "?+eval", "+BE", "?Ex.tn(x)", "?Ex.fo(x)",
)] + [read_label("fo(x)").__class__(parse_formula("[x==john : e|head==x : e]"))]
_ADDRESSES = ("0", "00", "01", "010", "011", "0L", "0*", "01*")


@st.composite
def _trees(draw: st.DrawFn) -> Tree:
    """Small trees over a few addresses (always the root), labels from a pool."""
    addrs = ["0"] + draw(st.lists(st.sampled_from(_ADDRESSES[1:]), unique=True, max_size=5))
    nodes = [Node(a, frozenset(draw(st.lists(st.sampled_from(_LABELS), max_size=4)))) for a in addrs]
    return Tree.of(nodes, pointer=draw(st.sampled_from(addrs)))


def _actions(grammar: object) -> list[IfThenElse]:
    g = grammar
    acts = [c.action for c in g.optional + g.nonoptional]  # type: ignore[attr-defined]
    acts += [la.action for las in g.lexicon.values() for la in las]  # type: ignore[attr-defined]
    return acts


_MINI = _actions(GRAMMAR)


@given(_trees(), st.sampled_from(_MINI))
def test_may_succeed_is_necessary(tree: Tree, action: IfThenElse) -> None:
    """Law of :func:`ds_grammar.engine.computational.may_succeed`: an action runs to a tree only
    if ``may_succeed`` allows it."""
    if execute(action, tree, Env()) is not None:
        assert C.may_succeed(action, tree)


def test_may_succeed_is_necessary_on_a_shared_grammar(shared_dir: Path) -> None:
    """The law on every action of the 2017 grammar and the trees parsing golden inputs
    meets (every run checked, not only those the parser makes)."""
    folder = shared_dir / "dylan-grammars" / "2017-english-ttr"
    acts = _actions(compile_grammar(load_grammar(str(folder))))
    recs = [json.loads(line) for line in
            (shared_dir / "golden" / "golden_2017.jsonl").read_text().splitlines()[:12] if line]
    parser = Parser(str(folder), order="dylan")
    trees: list[Tree] = []
    for rec in recs:
        state = parser.start()
        for w in rec["words"]:
            state = state.advance(w["word"], unknown="fail")
            trees.append(state.tree)
    ruled_out = 0
    for tree in trees[::3]:
        for action in acts:
            if not C.may_succeed(action, tree):
                ruled_out += 1
                assert execute(action, tree, Env()) is None, (str(action), str(tree))
    assert ruled_out > 0


def _rounds(tree: Tree, actions: list[C.CompAction], env: Env) -> Tree:
    """The fixpoint as it is defined: rounds of every action in order until a round
    changes nothing (bounded)."""
    for _ in range(C.MAX_ADJUST_STEPS):
        changed = False
        for ca in actions:
            res = execute(ca.action, tree, env)
            if res is not None and res != tree:
                tree, changed = res, True
        if not changed:
            break
    return tree


@given(_trees(), st.permutations(list(GRAMMAR.nonoptional) + list(GRAMMAR.optional[:2])))
def test_adjust_is_the_round_by_round_fixpoint(tree: Tree, actions: list[C.CompAction]) -> None:
    """Law of :func:`ds_grammar.engine.computational.adjust`: the same tree, counters included,
    as running whole rounds until one changes nothing."""
    want = _rounds(tree, actions, Env())
    got = C.adjust(tree, actions, Env())
    assert got == want and got.counters == want.counters and got.pointer == want.pointer


def test_an_action_whose_branches_abort_never_succeeds() -> None:
    dead = read_action(["IF ?ty(t)", "THEN abort", "ELSE abort"])
    assert not C.may_succeed(dead, Tree.axiom(read_label("?ty(t)")))
    needs_eoc = read_action(["IF ty(e>t)", "THEN abort", "ELSE IF ty(X)", "+eoc",
                                "THEN do_nothing", "ELSE abort"])
    assert not C.may_succeed(needs_eoc, Tree.axiom(read_label("ty(t)")))
    assert C.may_succeed(needs_eoc, Tree.axiom(read_label("ty(t)")).put(read_label("+eoc")))


@pytest.mark.parametrize("text", ["IF ?ty(t)", "IF <\\/0>?Ex.tn(x)"])
def test_may_succeed_reads_the_pointed_node_and_the_tree(text: str) -> None:
    action = read_action([text, "THEN do_nothing", "ELSE abort"])
    assert not C.may_succeed(action, Tree.axiom())
