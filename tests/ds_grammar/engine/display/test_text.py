"""The indented text tree (ds_grammar/engine/display/text.py)."""

from __future__ import annotations

import re

from hypothesis import given

from ds_grammar import DEFAULT_GRAMMAR, Parser
from ds_grammar.engine.display.text import POINTER, tree_text
from ds_grammar.engine.tree import Tree
from tests.ds_grammar.engine.display.trees import trees

ADDRESS = re.compile(r"(?<![0-9LU*])0[01LU*]*")


@given(trees())
def test_every_node_on_one_line_and_the_pointer_once(tree: Tree) -> None:
    lines = tree_text(tree).split("\n")
    assert len(lines) == len(tree)
    heads = [ADDRESS.search(line).group() for line in lines]  # type: ignore[union-attr]
    assert sorted(heads) == sorted(tree.addresses)
    marked = [line for line in lines if f" {POINTER} " in line or line.endswith(f" {POINTER}")]
    assert len(marked) == 1


def test_a_real_tree_shows_links_unfixed_nodes_and_the_pointer() -> None:
    p = Parser(DEFAULT_GRAMMAR)
    text = tree_text(p.parse("this is a red square").state.tree)
    assert "└L→ 0100L " in text
    assert re.search(r"├── 0100 +◊ \?\+eval, \?ty\(cn\)\n", text)
    assert "└┄┄ 0* ◊ ?Ex.tn(x), ty(e)" in tree_text(p.parse("what").state.tree)
