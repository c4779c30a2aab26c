"""Laws of :mod:`ds_grammar.engine.chain` (the persistent tuple of words and clauses)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.chain import Chain

_items = st.lists(st.integers(0, 5), max_size=30)


@given(_items, _items)
def test_chain_is_its_tuple(a: list[int], b: list[int]) -> None:
    ca, cb = Chain() + tuple(a), Chain(b)
    assert ca == tuple(a) and list(ca) == a and len(ca) == len(a)
    assert (ca == cb) == (a == b)
    if a == b:
        assert hash(ca) == hash(cb)
    for i in range(-len(a), len(a)):
        assert ca[i] == a[i]


@given(_items, st.integers(0, 5))
def test_adding_shares_the_chain(a: list[int], x: int) -> None:
    c = Chain(a)
    d = c + (x,)
    assert d.rest is c and d[-1] == x and c == tuple(a)


@given(_items, st.integers(1, 4))
def test_window_keeps_the_recent_items(a: list[int], window: int) -> None:
    c = Chain(window=window) + tuple(a)
    kept = list(c)
    assert kept == a[len(a) - len(kept):] and c.dropped + len(kept) == len(a)
    assert len(kept) == len(a) or window <= len(kept) <= 2 * window
    # what a windowed chain holds depends only on the items added
    assert c == Chain(a, window=window) and hash(c) == hash(Chain(a, window=window))
