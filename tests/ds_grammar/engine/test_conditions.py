"""Tests of ds_grammar/engine/conditions.py: the predicates of labels that bind nothing."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine import conditions as K
from ds_grammar.engine.actions import Env
from ds_grammar.engine.tree import Node, Tree
from ds_grammar.grammar.readers import read_label

_NODE_LABELS = [read_label(s) for s in (
    "?ty(t)", "ty(t)", "?ty(e)", "ty(e)", "ty(e>t)", "?ty(e>t)", "+Q", "?+eval", "?Ex.tn(x)",
    "?Ex.fo(x)", "ty(cn)",
)]
_CONDITIONS = [read_label(s) for s in (
    "?ty(t)", "ty(e)", "¬?ty(t)", "Ex.x", "Ex.fo(x)", "Ex.tn(x)", "Ex.?x", "+Q", "complete",
    "<\\/0>Ex.x", "¬<\\/1>Ex.?x", "</\\0>Ex.x", "<\\/*>?Ex.tn(x)", "</\\*>Ex.x", "<\\/L>ty(t)",
    "(ty(e) || ?ty(t))", "(?Ex.tn(x) & ty(e))", "¬(Ex.fo(x) || +Q)", "</\\C>ty(t)", "X=Y",
    "ty(X)", "?X", "<Y>ty(e)", "¬ty(X)", "<\\/0>ty(X)",
)]
_ADDRESSES = ("0", "00", "01", "010", "011", "0L", "0*", "01*", "0U")


@st.composite
def _trees(draw: st.DrawFn) -> Tree:
    """Small trees over a few addresses (always the root), labels from a pool."""
    addrs = ["0"] + draw(st.lists(st.sampled_from(_ADDRESSES[1:]), unique=True, max_size=5))
    nodes = [Node(a, frozenset(draw(st.lists(st.sampled_from(_NODE_LABELS), max_size=3))))
             for a in addrs]
    return Tree.of(nodes, pointer=draw(st.sampled_from(addrs)))


def _bindings(draw: st.DrawFn) -> dict[str, object]:
    return draw(st.sampled_from([{}, {"X": read_label("ty(e)"), "Y": read_label("ty(e)")},
                                 {"ty:X": "e"}, {"X": "a", "Y": "b"}]))


def _agree(label: object, tree: Tree, addr: str, b: dict[str, object], env: Env) -> None:
    test = K.predicate_of(label)  # type: ignore[arg-type]
    found = list(K.search_at(label, tree, addr, b, env))  # type: ignore[arg-type]
    if test is None:
        return
    assert test(tree, addr, b, env) == bool(found)
    assert all(x is b or x == b for x in found)
    checked = list(K.check_at(label, tree, addr, b, env))  # type: ignore[arg-type]
    assert checked == ([b] if found else [])


@given(st.sampled_from(_CONDITIONS), _trees(), _trees(), st.data())
def test_predicate_of_agrees_with_check_at(label: object, tree: Tree, context: Tree,
                                      data: st.DataObject) -> None:
    """Law of :func:`ds_grammar.engine.conditions.predicate_of`: it holds exactly when the search
    finds something, which is then the bindings given, on independent trees, at every node
    and on the same tree with one label more (related inputs)."""
    env = Env(context=(context.go_to("0"),))
    b = _bindings(data.draw)
    for addr in tree.addresses:
        _agree(label, tree, addr, b, env)
    extra = data.draw(st.sampled_from(_NODE_LABELS))
    _agree(label, tree.put(extra), tree.pointer, b, env)


def test_labels_that_bind_have_no_test() -> None:
    for text in ("ty(X)", "?X", "<Y>ty(e)", "Speaker(X)", "tn(X)", "fo(X)"):
        assert K.predicate_of(read_label(text)) is None, text
    for text in ("¬ty(X)", "?ty(t)", "<\\/0>Ex.x", "complete", "X=Y"):
        assert K.predicate_of(read_label(text)) is not None, text


def test_a_label_holding_at_several_nodes_is_checked_once() -> None:
    tree = Tree.of([Node("0"), Node("00", frozenset({read_label("ty(e)")})),
                    Node("01", frozenset({read_label("ty(e)")}))], pointer="0")
    label = read_label("<\\/*>ty(e)")
    assert len(list(K.search_at(label, tree, "0", {}, Env()))) == 2
    assert list(K.check_at(label, tree, "0", {}, Env())) == [{}]
