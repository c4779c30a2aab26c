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


@given(st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3), st.integers(0, 1)), max_size=30))
def test_identity_memo_hits_only_the_same_objects_and_extra(
        picks: list[tuple[int, int, int]]) -> None:
    """One object or two, with an extra key: a hit needs the very objects and an equal extra."""
    objects = [[i] for i in range(4)]
    one: IdentityMemo[tuple[int, int]] = IdentityMemo(50)
    two: IdentityMemo[tuple[int, int, int]] = IdentityMemo(50)
    for i, j, extra in picks:
        one.put((objects[i],), (i, extra), extra)
        two.put((objects[i], objects[j]), (i, j, extra), extra)
        assert one.get((objects[i],), extra) == (i, extra)
        assert two.get((objects[i], objects[j]), extra) == (i, j, extra)
        assert one.get(([i],), extra) is None and two.get((objects[i], [j]), extra) is None
        got = one.get((objects[i],), 1 - extra)
        assert got is None or got == (i, 1 - extra)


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
