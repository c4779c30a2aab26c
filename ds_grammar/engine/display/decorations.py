"""What a DS tree node shows, and how the nodes of a tree hang together when drawn.

A node's labels are shown as DS papers list them: requirements first (``?ty(e>t)``), then
the type, the formula, and every other label (features, predicates, the bottom
restriction ``!``), each group in text order. A node hangs from the nearest existing node
above it (its mother, ``address[:-1]``, whenever the tree has it) by the relation its last
step names: argument (``0``), functor (``1``), LINK (``L``), unfixed (``*``) or locally
unfixed (``U``). Daughters are drawn left to right: unfixed nodes (as papers draw
\\*Adjunction, on the left), argument, functor, then the LINKed tree.

>>> from ds_grammar.engine.tree import Node, Tree
>>> from ds_grammar.engine import labels as L
>>> t = Tree.of([Node("0", frozenset({L.Req(L.Ty("t"))})), Node("01", frozenset()),
...              Node("00", frozenset({L.Ty("e"), L.Feature("+Q")})), Node("0*", frozenset())])
>>> [d.text for d in decorations(t.get("00"))]
['ty(e)', '+Q']
>>> daughters(t, "0"), relation("0*")
(['0*', '00', '01'], 'unfixed')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Literal, TypeAlias

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.tree import ROOT, Node, Tree
from ttr.types import Type

__all__ = [
    "Decoration",
    "Kind",
    "Relation",
    "daughters",
    "decorations",
    "hierarchy",
    "mother",
    "relation",
]

Kind: TypeAlias = Literal["requirement", "type", "formula", "label"]
Relation: TypeAlias = Literal["root", "argument", "functor", "link", "unfixed", "local-unfixed"]

_RELATIONS: Mapping[str, Relation] = {
    "0": "argument", "1": "functor", "L": "link", "*": "unfixed", "U": "local-unfixed",
}
_DRAWING_ORDER = {"*": 0, "U": 1, "0": 2, "1": 3, "L": 4}
_KIND_ORDER = {"requirement": 0, "type": 1, "formula": 2, "label": 3}


@attrs.frozen
class Decoration:
    """One label of a node as shown: its kind, its one-line DyLan text and, for a
    formula, the TTR value (drawn as a box by :mod:`~ds_grammar.engine.display.svg`)."""

    kind: Kind
    text: str
    formula: Type | None = None


def _decoration(label: L.Label) -> Decoration:
    match label:
        case L.Req():
            return Decoration("requirement", str(label))
        case L.Ty():
            return Decoration("type", str(label))
        case L.Fo(formula=formula):
            return Decoration("formula", str(label),
                              None if isinstance(formula, L.Meta) else formula)
        case _:
            return Decoration("label", str(label))


def decorations(node: Node) -> tuple[Decoration, ...]:
    """The labels of ``node`` as shown, in DS papers' order (see the module docstring)."""
    shown = [_decoration(label) for label in node.labels]
    return tuple(sorted(shown, key=lambda d: (_KIND_ORDER[d.kind], d.text)))


def relation(address: str) -> Relation:
    """The relation of the node at ``address`` to its mother (``root`` for ``0``)."""
    if address == ROOT or len(address) < 2:
        return "root"
    return _RELATIONS.get(address[-1], "argument")


def mother(tree: Tree, address: str) -> str | None:
    """The address the node hangs from: the longest proper prefix of ``address`` that is a
    node of ``tree`` (None for the root, or a node with no ancestor in the tree)."""
    for end in range(len(address) - 1, 0, -1):
        if address[:end] in tree:
            return address[:end]
    return None


def hierarchy(tree: Tree) -> dict[str | None, list[str]]:
    """The nodes hanging from each node, in drawing order (see the module docstring);
    under ``None`` the nodes hanging from nothing (the root, then any node of the tree
    with no ancestor in it)."""
    out: dict[str | None, list[str]] = {}
    for a in tree.addresses:
        out.setdefault(mother(tree, a), []).append(a)
    for m, found in out.items():
        if m is not None:
            found.sort(key=_drawing_key(len(m)))
    return out


def _drawing_key(n: int) -> Callable[[str], tuple[int, str]]:
    """Daughters of a node whose address has ``n`` characters, by the step to them."""
    return lambda a: (_DRAWING_ORDER.get(a[n], 5), a)


def daughters(tree: Tree, address: str) -> list[str]:
    """The nodes hanging from ``address``, in drawing order."""
    return hierarchy(tree).get(address, [])
