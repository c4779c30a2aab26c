"""DyLan's grounding barrier (ds_grammar.engine.barrier)."""

from __future__ import annotations

import weakref

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.actions import Abort, DoNothing, IfThenElse, NoOp
from ds_grammar.engine.barrier import Root, barrier, grounds, within


class _Parse:
    """A stand-in for a parse (anything a weak reference can point to)."""


def _chain(n: int) -> tuple[list[_Parse], list[Root]]:
    parses = [_Parse() for _ in range(n)]
    roots: list[Root] = []
    for p in parses:
        roots.append(Root(weakref.ref(p), roots[-1] if roots else None))
    return parses, roots


def test_grounds_when_every_successful_branch_grounds() -> None:
    ground = NoOp("ground")
    assert grounds([IfThenElse((), (ground,), (Abort(),))])
    assert grounds([DoNothing(), IfThenElse((), (IfThenElse((), (ground,), (ground,)),), (Abort(),))])
    assert not grounds([IfThenElse((), (ground,), (DoNothing(),))])
    assert not grounds([DoNothing()])


@given(st.integers(1, 8), st.data())
def test_the_barrier_is_the_newest_grounded_root(n: int, data: st.DataObject) -> None:
    parses, roots = _chain(n)
    grounded = data.draw(st.sets(st.integers(0, n - 1)))
    for i in sorted(grounded):
        roots[i].ground()
    want = roots[max(grounded)] if grounded else None
    assert barrier(roots[-1]) is want


@given(st.integers(2, 8), st.data())
def test_within_means_below_the_barrier(n: int, data: st.DataObject) -> None:
    """A parse whose path has the grounded root is within; the root's own parse is; a
    parse on another path (its own chain of roots) is not."""
    parses, roots = _chain(n)
    k = data.draw(st.integers(0, n - 1))
    roots[k].ground()
    bar = barrier(roots[-1])
    assert within(bar, _Parse(), roots[-1])
    assert within(bar, parses[k], None)
    other_parses, other = _chain(n)
    assert not within(bar, other_parses[-1], other[-1])
    assert within(None, other_parses[-1], other[-1])


def test_grounding_lets_go_of_the_older_roots() -> None:
    _, roots = _chain(3)
    roots[1].ground()
    assert roots[1].rest is None and roots[2].rest is roots[1]
