"""DS trees: immutable updates, addresses, merge, fresh counters, completeness."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.labels import Req, Ty
from ds_grammar.grammar.readers import read_label
from ds_grammar.engine.tree import ROOT, Node, NodeAddress, Tree


def test_axiom_has_root_pointer_and_requirement() -> None:
    t = Tree.axiom(read_label("?ty(t)"))
    assert t.pointer == ROOT
    assert Req(Ty("t")) in t.root


def test_updates_return_new_trees_and_leave_the_old_one() -> None:
    t = Tree.axiom()
    t2 = t.make("0").go_to("00").put(Ty("e"))
    assert sorted(t.addresses) == ["0"]
    assert t2.pointer == "00" and Ty("e") in t2.pointed
    assert t2.delete(Ty("e")).pointed.labels == frozenset()


def test_make_is_idempotent_and_keeps_pointer() -> None:
    t = Tree.axiom().make("1")
    assert t.make("1") is t
    assert t.pointer == "0"


def test_merge_moves_labels_and_daughters() -> None:
    t = Tree.axiom().make("*").go_to("0*").put(Ty("e")).make("0").go_to("0*0").put(Ty("cn"))
    t = t.go_to("0").make("0").go_to("00").merge_node("0*")
    assert "0*" not in t and "0*0" not in t
    assert Ty("e") in t.get("00") and Ty("cn") in t.get("000")


def test_fresh_counters_advance_and_do_not_affect_equality() -> None:
    t = Tree.axiom()
    name, t2 = t.fresh("x")
    name2, _ = t2.fresh("x")
    assert (name, name2) == ("x1", "x2")
    assert t2 == t


def test_completeness_needs_pointer_at_root_and_no_requirement() -> None:
    is_req = lambda x: isinstance(x, Req)
    t = Tree.axiom(read_label("?ty(t)"))
    assert not t.is_complete(is_req)
    assert t.delete(Req(Ty("t"))).is_complete(is_req)
    assert not t.delete(Req(Ty("t"))).make("0").go_to("00").is_complete(is_req)


def test_address_helpers() -> None:
    assert NodeAddress.up("010", "0") == "01"
    assert NodeAddress.up("0", "") is None
    assert NodeAddress.local_root("01L0") == "01L"
    assert not NodeAddress.is_fixed("0*0")


@given(st.lists(st.sampled_from("01L*"), max_size=6))
def test_structural_sharing_law(path: list[str]) -> None:
    """Building a path never changes the nodes it does not touch."""
    t = Tree.axiom().put(Ty("t"))
    for step in path:
        t = t.make(step).go_to(t.pointer + step)
    assert t.root == Node("0", frozenset({Ty("t")}))
    assert len(t) == len(path) + 1
