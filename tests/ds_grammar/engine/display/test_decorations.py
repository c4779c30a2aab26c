"""What a node shows and how nodes hang together (ds_grammar/engine/display/decorations.py)."""

from __future__ import annotations

from hypothesis import given

from ds_grammar.engine import labels as L
from ds_grammar.engine.display.decorations import decorations, hierarchy, mother, relation
from ds_grammar.engine.tree import Node, Tree
from tests.ds_grammar.engine.display.trees import trees
from ttr.parse import parse


def test_requirements_type_formula_then_other_labels() -> None:
    node = Node("0", frozenset({L.Feature("+Q"), L.Fo(parse("[x : e]")), L.Ty("e"),
                                L.Req(L.Ty("t"))}))
    shown = decorations(node)
    assert [d.kind for d in shown] == ["requirement", "type", "formula", "label"]
    assert shown[2].formula == parse("[x : e]") and shown[2].text == "fo([x : e])"


def test_relations_of_the_address_steps() -> None:
    assert [relation(a) for a in ("0", "00", "01", "0L", "0*", "0U")] == [
        "root", "argument", "functor", "link", "unfixed", "local-unfixed"]


def test_a_node_without_its_mother_hangs_from_the_nearest_ancestor() -> None:
    t = Tree.of([Node("0"), Node("0100")])
    assert mother(t, "0100") == "0" and hierarchy(t) == {None: ["0"], "0": ["0100"]}


@given(trees())
def test_hierarchy_places_every_node_once(tree: Tree) -> None:
    placed = [a for kids in hierarchy(tree).values() for a in kids]
    assert sorted(placed) == sorted(tree.addresses)
