"""A DS tree as indented text: one node per line, daughters under their mother.

Each line is the connector to the mother, the node's address, the pointer ``◊`` when it
is at that node, and the node's labels (:func:`~ds_grammar.engine.display.decorations.decorations`:
requirements first). The connector shows the relation as DS papers draw it: ``──`` to an
argument or functor daughter, a dashed ``┄┄`` to an unfixed node (``*``, ``U``) and
``L→`` to the root of a LINKed tree.

>>> from ds_grammar.engine.tree import Node, Tree
>>> from ds_grammar.engine import labels as L
>>> t = Tree.of([Node("0", frozenset({L.Req(L.Ty("t"))})),
...              Node("0*", frozenset({L.Ty("e"), L.Req(L.Exists("tn"))})),
...              Node("00", frozenset({L.Req(L.Ty("e"))})),
...              Node("01", frozenset({L.Req(L.Ty("e>t"))})),
...              Node("01L", frozenset({L.Req(L.Ty("t"))}))], pointer="00")
>>> print(tree_text(t))
0             ?ty(t)
├┄┄ 0*        ?Ex.tn(x), ty(e)
├── 00      ◊ ?ty(e)
└── 01        ?ty(e>t)
    └L→ 01L   ?ty(t)
"""

from __future__ import annotations

from ds_grammar.engine.display.decorations import decorations, hierarchy, relation
from ds_grammar.engine.tree import Tree

__all__ = ["POINTER", "tree_text"]

POINTER = "◊"
"""The pointer, as DS papers write it."""

_CONNECTOR = {"argument": "──", "functor": "──", "unfixed": "┄┄", "local-unfixed": "┄┄",
              "link": "L→", "root": "──"}


_CONTROLS = {**{c: 0x2400 + c for c in range(0x20)}, 0x7F: 0x2421, 0x85: 0x2424,
             0x2028: 0x2424, 0x2029: 0x2424}


def _labels(tree: Tree, address: str) -> str:
    """The node's labels on one line (a control character shown as its Unicode picture)."""
    node = tree.get(address)
    text = ", ".join(d.text for d in decorations(node)) if node is not None else ""
    return text.translate(_CONTROLS)


def tree_text(tree: Tree) -> str:
    """``tree`` as indented text (see the module docstring): every node on one line, the
    labels of all nodes in one column."""
    below = hierarchy(tree)
    heads: list[tuple[str, str]] = []  # (connector and address, address)
    stack = [(a, "", "") for a in reversed(below.get(None, []))]
    while stack:
        address, lead, rest = stack.pop()
        heads.append((lead + address, address))
        kids = below.get(address, [])
        for i in range(len(kids) - 1, -1, -1):
            last = i == len(kids) - 1
            joint = ("└" if last else "├") + _CONNECTOR[relation(kids[i])] + " "
            stack.append((kids[i], rest + joint, rest + ("    " if last else "│   ")))
    column = max(len(head) for head, _ in heads)
    return "\n".join(
        f"{head.ljust(column)} {POINTER if a == tree.pointer else ' '} {_labels(tree, a)}".rstrip()
        for head, a in heads
    )
