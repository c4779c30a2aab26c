"""Jupyter's displays of trees and parse states (ds_grammar/engine/display/jupyter.py)."""

from __future__ import annotations

from ds_grammar import DEFAULT_GRAMMAR, Parser
from ds_grammar.engine.display.text import tree_text


class _Printer:
    def __init__(self) -> None:
        self.out = ""

    def text(self, s: str) -> None:
        self.out += s


def test_trees_and_parse_states_show_themselves() -> None:
    state = Parser(DEFAULT_GRAMMAR).parse("this is red . is it").state
    assert state.tree._repr_svg_().startswith("<svg")
    assert state.tree._repr_html_().startswith('<div class="dsttr-tree"')
    p = _Printer()
    state.tree._repr_pretty_(p, False)
    assert p.out == tree_text(state.tree)
    html = state._repr_html_()
    assert "this is red . is it" in html and html.count("<svg") == 2
    assert "clause 1 of 2" in html and state._repr_svg_().startswith("<svg")
    failed = state.advance("blorf", unknown="fail")
    assert "the last word failed" in failed._repr_html_()
