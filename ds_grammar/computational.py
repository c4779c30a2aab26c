"""Computational actions: DyLan's ordering, the non-optional fixpoint and the closure.

DyLan keeps its computational actions in a Java ``HashMap`` keyed by name, so the order in
which it tries them (and hence which parse it reports first) is the map's iteration
order; :func:`java_hashmap_order` reproduces it (``String.hashCode``, bucket spreading,
table growth), so that our first hypothesis is DyLan's.

- non-optional actions (``*`` prefix) are applied after every step, in order, until none
  applies (:func:`adjust`, a fixpoint with a step bound);
- :func:`closure` is DyLan's ``applyAllPermutations``: breadth-first, every optional action
  on every tree found so far (each action tried once per distinct tree: loops such as
  completion/anticipation terminate), each result adjusted by the non-optional ones.

>>> java_hashmap_order(["intro-pred", "thinning", "completion"])
['completion', 'thinning', 'intro-pred']
>>> dylan_order(["intro-pred", "star-adjunction"])   # a 16-bucket table
['star-adjunction', 'intro-pred']
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import TypeVar

import attrs

from ds_grammar.actions import Env, IfThenElse, execute
from ds_grammar.tree import Tree

__all__ = [
    "CompAction",
    "adjust",
    "closure",
    "closure_iter",
    "dylan_order",
    "first_order",
    "java_hashmap_order",
    "java_string_hash",
]

T = TypeVar("T")

MAX_ADJUST_STEPS = 64
MAX_CLOSURE = 2000


@attrs.frozen
class CompAction:
    name: str
    action: IfThenElse
    optional: bool = True


def java_string_hash(s: str) -> int:
    """Java's ``String.hashCode`` (32-bit signed) of ``s``."""
    h = 0
    for ch in s.encode("utf-16-be").decode("utf-16-be"):
        h = (31 * h + ord(ch)) & 0xFFFFFFFF
    return h - (1 << 32) if h >= (1 << 31) else h


def _spread(h: int) -> int:
    u = h & 0xFFFFFFFF
    return (u ^ (u >> 16)) & 0xFFFFFFFF


def java_hashmap_order(keys: Sequence[str], capacity: int = 16, grow: bool = True) -> list[str]:
    """Iteration order of a ``java.util.HashMap`` after putting ``keys`` in order.

    Later duplicates replace the value but keep the first position. With ``grow=False``
    the table keeps ``capacity`` buckets (see :func:`dylan_order`).
    """
    seen: list[str] = []
    for k in keys:
        if k not in seen:
            seen.append(k)
    cap = capacity
    while grow and len(seen) > cap * 0.75:
        cap *= 2
    buckets: dict[int, list[str]] = {}
    for k in seen:
        buckets.setdefault(_spread(java_string_hash(k)) & (cap - 1), []).append(k)
    return [k for i in sorted(buckets) for k in buckets[i]]


def dylan_order(names: Sequence[str]) -> list[str]:
    """The order in which DyLan tries its computational actions: its ``HashMap``'s."""
    return java_hashmap_order(names)


def first_order(names: Sequence[str]) -> list[str]:
    """The order of the parser's ``oldest-first`` search: a 16-bucket ``HashMap``'s.

    Empirical: with the oldest edge explored first, this order agrees best with the parses
    DyLan reports (2017 golden inputs: 93% against 85% for the grown table).
    """
    return java_hashmap_order(names, 16, grow=False)


def adjust(tree: Tree, actions: Sequence[CompAction], env: Env) -> Tree:
    """Apply the non-optional actions, in order, until none applies (bounded)."""
    for _ in range(MAX_ADJUST_STEPS):
        changed = False
        for ca in actions:
            res = execute(ca.action, tree, env)
            if res is not None and res != tree:
                tree = res
                changed = True
        if not changed:
            return tree
    return tree


def closure(item: T, optional: Sequence[CompAction], run: Callable[[CompAction, T], T | None],
            adjust_item: Callable[[T], T]) -> list[T]:
    """Every item reachable by optional computational actions, in DyLan's order.

    ``run(action, item)`` applies one action (None: it aborted); ``adjust_item`` applies
    the non-optional ones. The first element is the adjusted input itself; an action is
    tried once per distinct item, so loops (completion/anticipation) terminate.
    """
    return list(closure_iter(item, optional, run, adjust_item))


def closure_iter(item: T, optional: Sequence[CompAction], run: Callable[[CompAction, T], T | None],
                 adjust_item: Callable[[T], T]) -> Iterator[T]:
    """:func:`closure`, lazily: each item is yielded as soon as it is found, in order."""
    start = adjust_item(item)
    out = [start]
    yield start
    tried: list[set[T]] = [set() for _ in optional]
    i = 0
    while i < len(out) and len(out) < MAX_CLOSURE:
        cur = out[i]
        for k, ca in enumerate(optional):
            if cur in tried[k]:
                continue
            tried[k].add(cur)
            res = run(ca, cur)
            if res is not None:
                nxt = adjust_item(res)
                out.append(nxt)
                yield nxt
        i += 1
