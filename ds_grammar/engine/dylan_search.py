"""DyLan's search among the parses of a word: the edge ids that break ties
(:class:`EdgeIds`), the order in which its DAG explores the word edges out of one tuple
(:func:`dylan_edge_key`, :func:`java_hashset_order`), the edges a repair walks back over
(:func:`edge_from`, :func:`from_clause_root`) and the grounding barrier no search
backtracks above (:func:`reachable`).

>>> ids = EdgeIds()
>>> ids.take(3), ids.take(1), ids.count
(1, 4, 4)
"""

from __future__ import annotations

from collections.abc import Sequence

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.barrier import barrier, within
from ds_grammar.engine.compiled import LexAction
from ds_grammar.engine.hypothesis import Hypothesis
from ds_grammar.engine.repair import MAX_WALK, Edge
from ds_grammar.engine.tree import Tree

__all__ = ["EdgeIds", "Made", "detached", "dylan_edge_key", "edge_from", "from_clause_root",
           "incompleteness", "java_hashset_order", "reachable"]


class EdgeIds:
    """DyLan's edge id pool (``DAG.idPoolEdges``) for one line of parse states: the count of
    word edges made so far. Ids break ties in DyLan's edge order (:func:`java_hashset_order`).
    ``head`` is the number of words of the last state made with it: advancing an earlier
    state (trying another word from it) starts a new pool there."""

    __slots__ = ("count", "head", "search")

    def __init__(self, count: int = 0, head: int = 0) -> None:
        self.count = count
        self.head = head
        self.search: Hypothesis | None = None
        """The parse the latest word's search started from: its grounded clause root is
        the barrier every level's search of this line stops at (DyLan's order)."""

    def take(self, n: int) -> int:
        """The first of ``n`` new ids (they are ``first .. first + n - 1``)."""
        first = self.count + 1
        self.count += n
        return first


def reachable(ids: EdgeIds, hyp: Hypothesis) -> bool:
    """DyLan's search, started from ``ids.search``, can reach ``hyp`` without backtracking
    above its grounded clause root."""
    start = ids.search
    if start is None:
        return True
    bar = barrier(start.roots)
    if bar is None or within(bar, hyp, hyp.roots):
        return True
    # an edge out of the root that goes on with the root's clause
    root = bar.source()
    e = hyp.edge
    while e is not None and root is not None:
        if e.source is root or e.source == root:
            return True
        if e.from_clause_root:
            return False
        e = e.source.edge
    return False


def edge_from(hyp: Hypothesis, src: Hypothesis | None, la: LexAction, speaker: str | None,
              via: tuple[Tree, bool] | None) -> Edge:
    """The edge from ``hyp`` by which ``la`` (run on ``src``) made a hypothesis: its source
    keeps its own edge only while a repair walk can go on past it."""
    back = hyp.edge
    if back is None or via is not None or back.length >= MAX_WALK:
        return Edge(detached(hyp), src, la.name, la.word, speaker, via)
    return Edge(hyp, src, la.name, la.word, speaker, via, length=back.length + 1)


def detached(hyp: Hypothesis) -> Hypothesis:
    return hyp if hyp.edge is None else attrs.evolve(hyp, edge=None)


Made = list[tuple[Tree | None, Hypothesis]]


def from_clause_root(made: Made) -> Made:
    """The edges made from one hypothesis, each noting whether one of them starts a new
    clause with ``trp`` (DyLan's ``isClauseRoot`` of their source, where a walk stops)."""
    if not any(nh.edge is not None and nh.edge.via is not None and nh.edge.via[1]
               for _, nh in made):
        return made
    source = detached(made[0][1].edge.source) if made[0][1].edge is not None else None
    return [(c, attrs.evolve(nh, edge=attrs.evolve(nh.edge, source_clause_root=True,
                                                   source=source, length=1))
             if nh.edge is not None else nh) for c, nh in made]


def java_hashset_order(ids: Sequence[int]) -> list[int]:
    """The iteration order of a ``java.util.HashSet<Long>`` after adding ``ids`` in order
    (DyLan's parse graph keeps a tuple's out-edges in one, keyed by edge id): by bucket
    (``hash ^ hash >>> 16`` modulo the table size, 16 doubling past a 0.75 load), then in
    insertion order.

    >>> java_hashset_order([14, 15, 16, 17])
    [16, 17, 14, 15]
    >>> java_hashset_order(list(range(1, 14)))[:3]  # 13 entries: 32 buckets
    [1, 2, 3]
    """
    cap = 16
    while len(ids) > cap * 0.75:
        cap *= 2
    buckets: dict[int, list[int]] = {}
    for i in ids:
        h = (i ^ (i >> 32)) & 0xFFFFFFFF
        buckets.setdefault((h ^ (h >> 16)) & (cap - 1), []).append(i)
    return [i for b in sorted(buckets) for i in buckets[b]]


def incompleteness(tree: Tree) -> float:
    """DyLan's ``Tree.getIncompletenessMeasure``: the share of the tree's nodes that still
    carry a requirement (``Node.isComplete`` is "no :class:`~ds_grammar.engine.labels.Req`").

    >>> from ds_grammar.engine.hypothesis import AXIOM_REQUIREMENT
    >>> incompleteness(Tree.axiom(AXIOM_REQUIREMENT))
    1.0
    """
    nodes = tree.by_address.values()
    open_ = sum(1 for n in nodes if any(isinstance(x, L.Req) for x in n.labels))
    return open_ / len(nodes)


def dylan_edge_key(tree: Tree, completion: Tree | None, made: int) -> tuple[bool, float, int]:
    """The order in which DyLan's DAG explores the word edges out of one tuple
    (``WordLevelContextDAG.getOutEdgesForTraversal``: a ``TreeSet`` sorted by
    ``EdgeComparatorByEndPointCompleteness``).

    An edge whose computational actions apply ``trp`` after some other action is made by
    DyLan as a ``CompletionEdge`` (the actions before ``trp``) to the tree ``trp`` was
    applied to (``completion``), from which the word edge leaves; completion edges come
    after every other edge, in the order of their own trees. Otherwise the edge whose
    resulting ``tree`` is least incomplete (:func:`incompleteness`) first. Among equals
    the edge made first (lowest id).

    Law ``less_incomplete_edges_first``: of two edges of the same kind, the one to a less
    incomplete tree comes first, whatever their creation order.

    >>> from ds_grammar.engine.hypothesis import AXIOM_REQUIREMENT
    >>> axiom, done = Tree.axiom(AXIOM_REQUIREMENT), Tree.axiom()
    >>> dylan_edge_key(done, None, 7) < dylan_edge_key(axiom, None, 0)
    True
    >>> dylan_edge_key(axiom, None, 9) < dylan_edge_key(done, done, 0)
    True
    """
    if completion is not None:
        return True, incompleteness(completion), made
    return False, incompleteness(tree), made
