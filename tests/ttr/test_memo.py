"""ttr.memo: bounded memos that register themselves; a hit is what recomputing gives."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ttr.memo import IdentityMemo, Memo, clear_caches, memoised


@given(st.lists(st.integers(-20, 20), max_size=60), st.integers(1, 8), st.booleans())
def test_memo_never_changes_a_result(keys: list[int], size: int, lru: bool) -> None:
    memo: Memo[int, int] = Memo(size, lru=lru)
    for k in keys:
        assert memo.lookup(k, lambda k=k: k * k) == k * k
        assert len(memo) <= size


@given(st.lists(st.integers(0, 5), max_size=40), st.integers(1, 4))
def test_identity_memo_hits_only_the_same_objects(picks: list[int], size: int) -> None:
    objects = [[i] for i in range(6)]
    memo: IdentityMemo[int] = IdentityMemo(size)
    for i in picks:
        got = memo.get((objects[i],))
        assert got is None or got == i
        memo.put((objects[i],), i)
        assert memo.get((objects[i],)) == i
        assert memo.get(([i],)) is None  # an equal object is not the same object
        assert len(memo) <= size


def test_lru_memo_drops_the_least_recently_used() -> None:
    memo: Memo[str, int] = Memo(2, lru=True)
    memo.put("a", 1)
    memo.put("b", 2)
    memo.get("a")
    memo.put("c", 3)
    assert "a" in memo and "c" in memo and "b" not in memo


def test_clear_caches_forgets_every_memo() -> None:
    calls: list[int] = []

    @memoised(4)
    def double(x: int) -> int:
        calls.append(x)
        return 2 * x

    memo: Memo[int, int] = Memo(3)
    by_id: IdentityMemo[str] = IdentityMemo(3)
    thing = object()
    memo.put(1, 1)
    by_id.put((thing,), "x")
    double(2)
    double(2)
    assert calls == [2]
    clear_caches()
    assert len(memo) == 0 and by_id.get((thing,)) is None
    double(2)
    assert calls == [2, 2]
