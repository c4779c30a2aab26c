"""SVG pictures of trees (ds_grammar/engine/display/svg.py)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from hypothesis import given

import ds_grammar
from ds_grammar import DEFAULT_GRAMMAR, Parser
from ds_grammar.engine.display.decorations import hierarchy, relation
from ds_grammar.engine.display.svg import tree_svg
from ds_grammar.engine.tree import Tree
from tests.ds_grammar.engine.display.trees import trees

SVG = "{http://www.w3.org/2000/svg}"


@given(trees())
def test_every_picture_is_well_formed_with_a_box_per_node(tree: Tree) -> None:
    root = ET.fromstring(tree_svg(tree, caption="after 'x' <&>"))
    groups = [g.get("data-address") for g in root.iter(SVG + "g")]
    assert sorted(groups) == sorted(tree.addresses)
    edges = [e for m, kids in hierarchy(tree).items() if m is not None for e in kids]
    lines = list(root.iter(SVG + "line"))
    links = [p for p in root.iter(SVG + "path") if p.get("marker-end")]
    assert len(lines) + len(links) == len(edges)
    assert len(links) == sum(relation(a) == "link" for a in edges)
    dashed = sum(relation(a) in ("unfixed", "local-unfixed") for a in edges)
    assert sum(1 for x in lines if x.get("stroke-dasharray")) == dashed
    outlined = [r for r in root.iter(SVG + "rect") if r.get("stroke-width") == "2.2"]
    assert len(outlined) == 1


def test_formulas_are_matrices_with_drawn_brackets() -> None:
    tree = Parser(DEFAULT_GRAMMAR).parse("this is a red square").state.tree
    picture = tree_svg(tree)
    assert "⎡" not in picture and "head = x1 : e" in picture
    assert ds_grammar.tree_svg is tree_svg  # the name the tutoring app draws with
