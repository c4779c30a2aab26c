"""DyLan's grounding barrier: its search never backtracks above a grounded clause root
(``WordLevelContextDAG.canBacktrack``, ``atGroundedClauseRoot``,
``groundToClauseRootFor``), for ``Parser(order="dylan")``.

In DyLan's parse graph an edge whose actions begin with ``trp`` starts a new clause; its
source is a *clause root*. A lexical entry that runs ``ground`` (in DyLan's 2017 grammar
the ``assert`` of ".", the ``question`` of "?", the release-turn word) grounds, from the
parse it extends, the edges back to its clause root and the clause-starting edge itself.
From then on DyLan's backtracking stops at that root: a later word that cannot be parsed
may try other parses of the words after the root (other edges out of it included), never
of the words before it.

Here each parse carries the chain of the clause roots on its path (:class:`Root`, newest
first); :func:`grounds` tells whether an entry always grounds when it runs; the parser
marks the clause's root grounded when such an entry runs (:meth:`Root.ground`), and its
search goes on through the parses of a level only while :func:`within` holds for them.

Not modelled: DyLan also stops at an edge grounded for every participant; a clause started
by ``trp`` after other computational actions (DyLan's completion edge) has its root at the
parse those actions started from.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from typing import Any

import attrs

from ds_grammar.engine.actions import Abort, Effect, IfThenElse, NoOp

__all__ = ["Root", "barrier", "grounds", "within"]


@attrs.define(eq=False, weakref_slot=False)
class Root:
    """A clause root on a parse's path: the parse the clause-starting edge left
    (``source``, held weakly), whether the clause has been grounded, and the roots before
    it (let go once this one is grounded: no search goes back past it then)."""

    source: weakref.ref[Any]
    rest: Root | None = None
    grounded: bool = False
    depth: int = attrs.field(init=False)

    def __attrs_post_init__(self) -> None:
        self.depth = 1 if self.rest is None else self.rest.depth + 1

    def ground(self) -> None:
        """The clause is grounded (DyLan's ``GroundableEdge.ground`` of its first edge)."""
        self.grounded = True
        self.rest = None


def barrier(roots: Root | None) -> Root | None:
    """The most recent grounded clause root of a path (None: the search may go back to
    the start)."""
    r = roots
    while r is not None and not r.grounded:
        r = r.rest
    return r


def within(bar: Root | None, hyp: Any, roots: Root | None) -> bool:
    """A parse (``hyp``, with the clause roots of its path) is one DyLan's search can reach
    without going back above the barrier ``bar``: it is the root's own parse or below it.

    >>> start = object()
    >>> r = Root(weakref.ref(type("P", (), {})()))
    >>> within(None, start, None), within(r, start, None), within(r, start, Root(lambda: None, r))
    (True, False, True)
    """
    if bar is None or hyp is bar.source():
        return True
    r = roots
    while r is not None and r.depth > bar.depth:
        r = r.rest
    return r is bar


def grounds(effects: Sequence[Effect]) -> bool:
    """Every run of ``effects`` that does not abort runs ``ground``.

    >>> grounds([NoOp("ground")]), grounds([Abort()]), grounds([])
    (True, True, False)
    """
    for e in effects:
        match e:
            case NoOp(name="ground") | Abort():
                return True
            case IfThenElse(then=th, else_=el) if grounds(th) and grounds(el):
                return True
            case _:
                pass
    return False
