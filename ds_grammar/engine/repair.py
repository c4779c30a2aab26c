"""DyLan's repair processing: self-repair ("the red sorry the blue one"), restarts, and the
disfluencies that switch it on (``InteractiveContextParser.parseWord``, ``backtrackAndParse``
and ``restart``), for ``Parser(order="dylan")``.

DyLan keeps two flags between words:

- *repair processing*, switched on by a disfluency (:data:`REPAIRANDA`: ``uh``, ``um``,
  ``oh``...) or a repair marker, and off by the next word parsed: while it is on, a word
  that cannot be parsed is tried once more as a *local repair* of the words before it;
- a *forced repair* after a repair marker (:data:`FORCED_REPAIR`: ``sorry``, ``oops``,
  ``wait``), and a *forced restart* after :data:`RESTARTERS` (``yeah``) while repair
  processing is on: the next word is parsed only as a repair (or restart). When that
  fails, DyLan's parse graph is left exhausted, so the word after it fails too before it
  is tried as a local repair.

The disfluencies and markers themselves leave the parse as it is.

A *local repair* (:func:`local_repairs`, DyLan's ``backtrackAndParse`` with
``max_repair_depth`` 1) tries each lexical entry of the word, in DyLan's order, and stops
at the first of an entry type that never repairs (:data:`NON_REPAIRING`: ``accept``,
``reject``, ``assert``, ``question``). From the current hypothesis it walks back over the
word edges that led to it (:class:`Edge`): at each repairable edge it runs the entry on the
tree the edge's word ran on (after the same computational actions); the first success is
the repair, and the words walked over are replaced by the new one ("the red sorry blue
square": ``blue`` replaces ``red``). The walk stops at a clause root (the start, or a
hypothesis from which an edge started a new clause with ``trp``). A *restart*
(:func:`restarts`) walks back the same way to an earlier edge of the same word by the same
speaker and parses the word there again.

Not modelled: DyLan's grounding of edges (an edge grounded for the repairing speaker stops
the walk; every walk here stops at the clause root before reaching a grounded clause), and
its ``isBranching`` test (a walk here never stops at a tuple with two edges in context).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any

import attrs

from ds_grammar.engine.compiled import LexAction
from ds_grammar.engine.tree import Tree

__all__ = ["FORCED_REPAIR", "MAX_WALK", "NON_REPAIRING", "REPAIRANDA", "RESTARTERS", "Edge",
           "local_repairs", "restarts"]

REPAIRANDA = frozenset({"uhh", "errm", "err", "er", "uh", "erm", "uhm", "um", "oh"})
"""Disfluencies: they switch repair processing on (``InteractiveContextParser.repairand``)."""
FORCED_REPAIR = frozenset({"sorry", "oops", "wait"})
"""Repair markers: the next word is a repair (``forceRepairand``; ``erm`` is also listed
there, but DyLan reads it as a disfluency first)."""
RESTARTERS = frozenset({"yeah"})
"""While repair processing is on, the next word is a restart (``restarter``)."""
NON_REPAIRING = frozenset({"accept", "reject", "assert", "question"})
"""Lexical entry types that neither repair nor are repaired (``non_repairing``)."""

@attrs.frozen(eq=False)
class Edge:
    """The word edge a hypothesis was reached by (DyLan's order only).

    ``source`` is the hypothesis it left (with its own edge only while a walk can go on
    past it: not past a clause root, nor more than :data:`MAX_WALK` edges back), ``src``
    the item of the source's closure the word's
    ``entry`` ran on (None for an edge made by a repair: DyLan would re-run the repair's
    actions on another tree, which is not modelled, so it is not repaired again), ``via``
    the closure's ``trp`` (the tree it was applied to, and whether it was the first
    action), ``source_clause_root`` whether some edge made from the source started a new
    clause with ``trp``."""

    source: Any
    src: Any | None
    entry: str
    word: str
    speaker: str | None
    via: tuple[Tree, bool] | None = None
    source_clause_root: bool = False
    length: int = 1
    """The edges a walk can go back from here (this one included)."""

    @property
    def repairable(self) -> bool:
        """DyLan repairs the edge: its entry is of a repairing type, and it is a word's."""
        return self.src is not None and self.entry not in NON_REPAIRING

    @property
    def from_clause_root(self) -> bool:
        """The edge leaves a clause root: its source has an edge starting with ``trp``, or
        its own closure applied ``trp`` (DyLan then starts the word edge at the tree
        ``trp`` was applied to, itself a clause root)."""
        return self.source_clause_root or self.via is not None


MAX_WALK = 64
"""Edges a repair walk may go back over (a walk stops at the clause root long before)."""

Run = Callable[[Any, Edge, LexAction], Any]
"""Run an entry on an edge's ``src`` in place of the edge's word, from the edge's source
hypothesis: the hypothesis it makes, or None."""


def _edge(hyp: Any) -> Edge | None:
    e = getattr(hyp, "edge", None)
    return e if isinstance(e, Edge) else None


def local_repairs(hyp: Any, entries: Sequence[LexAction], run: Run) -> Iterator[Any]:
    """DyLan's ``backtrackAndParse``: for each entry of the word (in order, none after the
    first of a :data:`NON_REPAIRING` type), the first repair found walking back from
    ``hyp`` (see the module docstring), in order.

    Law ``a_repair_replaces_the_last_repairable_word``: on a walk with no clause root, the
    repair is the word run where the last repairable word ran.
    """
    return _walks(hyp, entries, run, lambda edge, la: edge.repairable)


def restarts(hyp: Any, entries: Sequence[LexAction], speaker: str | None,
             run: Run) -> Iterator[Any]:
    """DyLan's ``restart``: for each entry of the word (in order, none after the first of a
    :data:`NON_REPAIRING` type), walking back from ``hyp`` to the clause root, the first
    edge of the same word by the same ``speaker`` that the entry can replace."""
    return _walks(hyp, entries, run, lambda edge, la: edge.repairable
                  and edge.speaker == speaker and _same_word(edge, la))


def _walks(hyp: Any, entries: Sequence[LexAction], run: Run,
           replaceable: Callable[[Edge, LexAction], bool]) -> Iterator[Any]:
    """For each entry (none after the first of a :data:`NON_REPAIRING` type), walking back
    from ``hyp`` to the clause root, the first ``replaceable`` edge the entry can replace."""
    for la in entries:
        if la.name in NON_REPAIRING or _edge(hyp) is None:
            return
        edge = _edge(hyp)
        while edge is not None:
            cur = edge.source
            if replaceable(edge, la):
                nh = run(cur, edge, la)
                if nh is not None:
                    yield nh
                    break
            if edge.from_clause_root:
                break
            edge = _edge(cur)


def _same_word(edge: Edge, la: LexAction) -> bool:
    # DyLan: the same uttered word, or two words both starting with "good"
    return edge.word == la.word or (edge.word.startswith("good") and la.word.startswith("good"))
