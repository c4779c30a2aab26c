"""Computational actions: DyLan's ordering, the non-optional fixpoint and the closure.

DyLan keeps its computational actions in a Java ``HashMap`` keyed by name, so the order in
which it tries them (and hence which parse it reports first) is the map's iteration
order; :func:`java_hashmap_order` reproduces it (``String.hashCode``, bucket spreading,
table growth), so that our first hypothesis is DyLan's.

- non-optional actions (``*`` prefix) are applied after every step, in order, until none
  applies (:func:`adjust`, a fixpoint with a step bound);
- :func:`closure` is DyLan's ``applyAllPermutations``: breadth-first, every optional action
  on every tree found so far (each action tried once per distinct tree: loops such as
  completion/anticipation terminate), each result adjusted by the non-optional ones;
- :func:`may_succeed` is a cheap necessary condition for an action to run (labels its
  conditions need, read off the ``IF``), checked before every run: most runs abort, and
  two thirds of them are ruled out without running.

>>> java_hashmap_order(["intro-pred", "thinning", "completion"])
['completion', 'thinning', 'intro-pred']
>>> dylan_order(["intro-pred", "star-adjunction"])   # a 16-bucket table
['star-adjunction', 'intro-pred']
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import TypeVar

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import Abort, Effect, Env, IfThenElse
from ds_grammar.engine.conditions import ATOMIC_LABELS, has_metavariables
from ds_grammar.engine.interpreter import execute
from ds_grammar.engine.tree import Tree
from ttr.memo import IdentityMemo

__all__ = [
    "CompAction",
    "adjust",
    "closure",
    "closure_iter",
    "dylan_order",
    "first_order",
    "java_hashmap_order",
    "java_string_hash",
    "may_succeed",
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

    Empirical: with the oldest edge explored first, this order agrees better with the
    parses DyLan reports than the grown table (``bench/parity.py --order oldest-first``).
    """
    return java_hashmap_order(names, 16, grow=False)


# ------------------------------------------------------------------ necessary conditions

_SPECIAL = frozenset({"Speaker", "PrevSpeaker", "Addressee", "tn"})


def _by_membership(label: L.Label) -> bool:
    """Does :mod:`~ds_grammar.engine.actions` decide ``label`` at a node by membership in its
    labels (``_check_at``: an atomic label without metavariables)? Then it holds under
    any bindings exactly when the node carries it."""
    if type(label) is L.Pred and label.functor in _SPECIAL:
        return False
    return type(label) in ATOMIC_LABELS and not has_metavariables(label)


def _somewhere(label: L.Label, out: set[L.Label]) -> None:
    """Labels some node of the tree must carry when ``label`` holds at one of its nodes:
    a modality (not ``C``), metavariable modality or conjunction checks its parts at a
    node of the same tree."""
    match label:
        case L.Modal(mod, inner) if not mod.is_context:
            _somewhere(inner, out)
        case L.MetaModal(_, inner):
            _somewhere(inner, out)
        case L.And(parts):
            for part in parts:
                _somewhere(part, out)
        case _ if _by_membership(label):
            out.add(label)
        case _:
            pass


@attrs.frozen
class _Needs:
    """What a tree must have for an action to succeed: labels on the pointed node
    (``here``), labels on some node (``anywhere``), a last step of the pointer's address
    (``ends``: ``</\\0>...`` needs a ``0`` daughter as pointer) and daughters of the pointed
    node, each maybe with a label it must carry (``below``: ``<\\/1>ty(e>t)``)."""

    here: tuple[L.Label, ...] = ()
    anywhere: tuple[L.Label, ...] = ()
    ends: tuple[str, ...] = ()
    below: tuple[tuple[str, L.Label | None], ...] = ()


def _condition(c: L.Label, here: set[L.Label], anywhere: set[L.Label], ends: set[str],
               below: set[tuple[str, L.Label | None]]) -> None:
    """What condition ``c`` holding at the pointed node requires (``_check_at``)."""
    if _by_membership(c):
        here.add(c)
    _somewhere(c, anywhere)
    if type(c) is L.Modal and len(c.modality.ops) == 1 and not c.modality.is_context:
        op = c.modality.ops[0]
        if op.path in ("0", "1", "L"):
            if op.up:  # NodeAddress.up: the pointer is a `path` daughter
                ends.add(op.path)
            else:  # a literal step: that daughter exists (and carries the label)
                below.add((op.path, c.label if _by_membership(c.label) else None))


def _needs(ite: IfThenElse) -> _Needs | None:
    """What a tree must have for ``execute(ite, tree, env)`` to succeed; None when it
    never succeeds.

    The result is the last effect's and a branch starting with ``abort`` (or empty)
    fails (:func:`ds_grammar.engine.interpreter.execute`), so with a dead ELSE every condition holds
    (all are checked at the pointed node) and the THEN branch runs on the same tree; with
    a dead THEN the ELSE branch runs on the same tree. Otherwise nothing is known.
    """
    then_dead = not ite.then or type(ite.then[0]) is Abort
    else_dead = not ite.else_ or type(ite.else_[0]) is Abort
    if then_dead and else_dead:
        return None
    here: set[L.Label] = set()
    anywhere: set[L.Label] = set()
    ends: set[str] = set()
    below: set[tuple[str, L.Label | None]] = set()
    branch: tuple[Effect, ...] = ()
    if else_dead:
        for c in ite.conditions:
            _condition(c, here, anywhere, ends, below)
        branch = ite.then
    elif then_dead:
        branch = ite.else_
    if branch and type(branch[0]) is IfThenElse:
        inner = _needs(branch[0])
        if inner is None:
            return None
        here |= set(inner.here)
        anywhere |= set(inner.anywhere)
        ends |= set(inner.ends)
        below |= set(inner.below)

    def key(x: object) -> str:
        return str(x)

    return _Needs(tuple(sorted(here, key=key)), tuple(sorted(anywhere - here, key=key)),
                  tuple(sorted(ends)), tuple(sorted(below, key=key)))


_NEEDS: IdentityMemo[tuple[_Needs | None]] = IdentityMemo(50_000)


def may_succeed(action: IfThenElse, tree: Tree) -> bool:
    """False only when :func:`~ds_grammar.engine.interpreter.execute` of ``action`` on ``tree``
    certainly returns None (see :func:`_needs`: a label a condition needs is missing from
    the pointed node or from every node, the pointer is not the daughter or lacks the
    daughter a one-step modality needs): a cheap test before the run.

    Law ``may_succeed_is_necessary``: ``execute(action, tree, env)`` is not None only if
    ``may_succeed(action, tree)``.

    >>> from ds_grammar.grammar.readers import read_action, read_label
    >>> act = read_action(["IF ?ty(t)", "THEN put(ty(t))", "ELSE abort"])
    >>> may_succeed(act, Tree.axiom()), may_succeed(act, Tree.axiom(read_label("?ty(t)")))
    (False, True)
    """
    hit = _NEEDS.get((action,))
    if hit is None:
        hit = _NEEDS.put((action,), (_needs(action),))
    needs = hit[0]
    if needs is None:
        return False
    pointer = tree.pointer
    for suffix in needs.ends:
        if len(pointer) < 2 or not pointer.endswith(suffix):
            return False
    if needs.here:
        labels = tree.pointed.labels
        for lab in needs.here:
            if lab not in labels:
                return False
    by_address = tree.by_address
    for path, wanted in needs.below:
        node = by_address.get(pointer + path)
        if node is None or (wanted is not None and wanted not in node.labels):
            return False
    if needs.anywhere:
        nodes = by_address.values()
        for lab in needs.anywhere:
            for n in nodes:
                if lab in n.labels:
                    break
            else:
                return False
    return True


def adjust(tree: Tree, actions: Sequence[CompAction], env: Env) -> Tree:
    """Apply the non-optional actions, in order, until none applies (bounded).

    Rounds of every action in order, until a round changes nothing (at most
    ``MAX_ADJUST_STEPS`` rounds). Run as one cycle through the actions that stops as soon
    as every action in a row has left the tree as it is: the rest of that round and the
    next would run the same actions on the same tree again (actions are functions of
    the tree and the environment), so the result is the same, with fewer runs.
    """
    n = len(actions)
    unchanged = 0
    for i in range(MAX_ADJUST_STEPS * n):
        action = actions[i % n].action
        res = execute(action, tree, env) if may_succeed(action, tree) else None
        if res is not None and res != tree:
            tree = res
            unchanged = 0
        else:
            unchanged += 1
            if unchanged == n:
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
    tried: set[T] = set()  # items every action has been (or is being) tried on
    i = 0
    while i < len(out) and len(out) < MAX_CLOSURE:
        cur = out[i]
        if cur not in tried:
            tried.add(cur)
            for ca in optional:
                res = run(ca, cur)
                if res is not None:
                    nxt = adjust_item(res)
                    out.append(nxt)
                    yield nxt
        i += 1
