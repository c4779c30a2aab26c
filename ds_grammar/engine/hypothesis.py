"""A parse hypothesis: the current tree, the earlier clauses (its context) and, in DyLan's
order, what rides along with it (the tree ``</\\C>`` reads, the edge it was reached by, its
clause roots, the entry that made it); and the clauses ``</\\C>`` reads.

>>> h = Hypothesis(Tree.axiom(AXIOM_REQUIREMENT))
>>> h.context == NO_CLAUSES, recent_complete(h.context)
(True, ())
"""

from __future__ import annotations

from collections.abc import Iterable

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.barrier import Root
from ds_grammar.engine.chain import Chain
from ds_grammar.engine.compiled import LexAction
from ds_grammar.engine.repair import Edge
from ds_grammar.engine.tree import Tree

__all__ = ["AXIOM_REQUIREMENT", "NO_CLAUSES", "Clauses", "Hypothesis", "as_clauses", "is_req",
           "recent_complete"]

AXIOM_REQUIREMENT = L.Req(L.Ty("t"))


Clauses = Chain[Tree]
"""The earlier clauses of a parse, oldest first (a :class:`~ds_grammar.engine.chain.Chain`;
one started with a window keeps only the most recent, see :meth:`~ds_grammar.engine.parser.Parser.start`)."""

NO_CLAUSES: Clauses = Chain()


def as_clauses(trees: Iterable[Tree]) -> Clauses:
    return trees if isinstance(trees, Chain) else NO_CLAUSES + tuple(trees)


@attrs.frozen(cache_hash=True)
class Hypothesis:
    """One live parse: the current tree and the earlier clauses (its context).

    ``ctx`` (DyLan's order only) is the tree ``</\\C>`` reads while this parse is extended:
    DyLan's ``ModalLabel.check`` walks back from the current tuple of its parse graph to
    the first tuple that is the first of a clause (then it reads the tree the clause's
    ``trp`` was applied to) or whose tree is complete (then it reads that tree), see
    the parser's edges (:mod:`ds_grammar.engine.parser`). It rides along (not part of equality)."""

    tree: Tree
    context: Clauses = attrs.field(default=NO_CLAUSES, converter=as_clauses)
    ctx: Tree | None = attrs.field(default=None, eq=False)
    edge: Edge | None = attrs.field(default=None, eq=False, repr=False)
    """DyLan's order: the word edge this parse was reached by (:mod:`~ds_grammar.engine.repair`
    walks back over them); None at the start."""
    roots: Root | None = attrs.field(default=None, eq=False, repr=False)
    """DyLan's order: the clause roots on this parse's path, newest first
    (:mod:`~ds_grammar.engine.barrier`)."""
    made_by: LexAction | None = attrs.field(default=None, eq=False, repr=False)
    """The lexical entry whose action made the tree (for error messages); None at the start."""


def is_req(label: object) -> bool:
    return isinstance(label, L.Req)


def recent_complete(context: Clauses) -> tuple[Tree, ...]:
    """The tree ``</\\C>`` reads in the ``oldest-first`` order: the most recent earlier
    clause whose tree is complete (none: ``()``)."""
    for t in reversed(context):
        if t.is_complete(is_req):
            return (t,)
    return ()
