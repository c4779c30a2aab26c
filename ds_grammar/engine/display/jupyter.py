"""How trees and parse states show themselves in Jupyter and IPython.

Importing this module (the parser does) gives :class:`~ds_grammar.engine.tree.Tree` its
displays, as :mod:`ttr.display` gives TTR values theirs (the class itself imports no
printer): ``_repr_svg_`` (:func:`~ds_grammar.engine.display.svg.tree_svg`),
``_repr_html_`` (the picture) and IPython's text form ``_repr_pretty_`` (the indented
tree, :func:`~ds_grammar.engine.display.text.tree_text`). A parse state's
``_repr_html_`` is :func:`state_html`: the words so far, whether the last one parsed, the
maximal semantics as a TTR matrix, and the tree of its first hypothesis (and of the earlier
clauses, when there are any).

>>> from ds_grammar.engine.tree import Tree
>>> Tree.axiom()._repr_svg_().startswith("<svg")
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ds_grammar.engine.display.svg import escape, tree_svg
from ds_grammar.engine.display.text import tree_text
from ds_grammar.engine.tree import Tree
from ttr.pretty import to_pretty

if TYPE_CHECKING:
    from ds_grammar.engine.state import ParseState

__all__ = ["install", "state_html", "tree_html"]


def tree_html(tree: Tree, caption: str | None = None) -> str:
    """``tree`` as an HTML fragment: its SVG picture."""
    return f'<div class="dsttr-tree" style="overflow-x:auto">{tree_svg(tree, caption)}</div>'


def state_html(state: ParseState) -> str:
    """A parse state as an HTML fragment (see the module docstring)."""
    words = " ".join(escape(w) for w in state.words) or "<i>(no words yet)</i>"
    status = "" if state.last_ok else ' <b style="color:#b3261e">(the last word failed)</b>'
    done = "complete" if state.complete else "incomplete"
    parts = [f"<p><b>{words}</b>{status} &middot; {done}</p>",
             f'<pre style="line-height:1.15">{escape(to_pretty(state.semantics()))}</pre>']
    earlier = state.first.context
    for i, clause in enumerate(earlier, 1):
        parts.append(tree_html(clause, f"clause {i} of {len(earlier) + 1}"))
    parts.append(tree_html(state.tree, f"clause {len(earlier) + 1}" if earlier else None))
    return '<div class="dsttr-parse-state">' + "".join(parts) + "</div>"


def _repr_svg_(self: Tree) -> str:
    return tree_svg(self)


def _repr_html_(self: Tree) -> str:
    return tree_html(self)


def _repr_pretty_(self: Tree, p: Any, cycle: bool) -> None:
    p.text(tree_text(self))


def install() -> None:
    """Give :class:`~ds_grammar.engine.tree.Tree` its displays (idempotent; done when this
    module is imported)."""
    Tree._repr_svg_ = _repr_svg_  # type: ignore[attr-defined]
    Tree._repr_html_ = _repr_html_  # type: ignore[attr-defined]
    Tree._repr_pretty_ = _repr_pretty_  # type: ignore[attr-defined]


install()
