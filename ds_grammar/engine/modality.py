"""LOFT modalities over DS trees: ``<\\/0>``, ``</\\1\\/0>``, ``\\/*``, ``/\\L``, context ``C``.

A :class:`Modality` is a sequence of :class:`Op` (direction ``up``/``down``, path one of
``0 1 L * U``, or the context operator ``C``). :func:`reach` gives every address a modality
leads to from a node, following DyLan's reading (``NodeAddress.to``):

- fixed steps (``0``, ``1``, ``L``) are literal address moves;
- ``\\/*`` reaches the literal unfixed daughter ``a*`` when it exists (or the locally
  unfixed ``aU``), otherwise every node below ``a`` inside the same tree (no LINK);
- ``/\\*`` from an unfixed node goes to its mother; from a fixed node it reaches the node
  itself and every node above it up to the root of its (LINKed) tree.

>>> from ds_grammar.engine.tree import Tree
>>> t = Tree.axiom().make("0").make("1").make("*")
>>> sorted(reach(t, "0", Modality.parse("\\\\/*")))
['0*']
>>> sorted(reach(t, "00", Modality.parse("/\\\\0\\\\/1")))
['01']
>>> go(t, "01", Modality.parse("/\\\\1"))
'0'
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import attrs

from ds_grammar.engine.tree import NodeAddress, Tree

__all__ = ["Modality", "Op", "go", "path_to", "reach"]


@attrs.frozen
class Op:
    """One modal operator: ``up`` or ``down`` along ``0 1 L * U``, or ``C`` (context)."""

    up: bool
    path: str

    def __str__(self) -> str:
        if self.path == "C":
            return "/\\C"
        return ("/\\" if self.up else "\\/") + self.path


_OP = re.compile(r"(/\\|\\/)([01L*UC]?)")


@attrs.frozen
class Modality:
    """A sequence of operators; ``Modality.parse("/\\\\0\\\\/1")`` is the sister node."""

    ops: tuple[Op, ...]

    @classmethod
    def parse(cls, text: str) -> Modality:
        s = text.strip()
        if s.startswith("<") and s.endswith(">"):
            s = s[1:-1]
        ops = []
        pos = 0
        while pos < len(s):
            m = _OP.match(s, pos)
            if not m:
                raise ValueError(f"bad modality {text!r}")
            ops.append(Op(m.group(1) == "/\\", m.group(2)))
            pos = m.end()
        return cls(tuple(ops))

    @property
    def is_context(self) -> bool:
        return any(op.path == "C" for op in self.ops)

    def __str__(self) -> str:
        return "<" + "".join(str(o) for o in self.ops) + ">"


def _up_star_expand(address: str) -> list[str]:
    out = []
    sub = address
    while sub and not sub.endswith("L"):
        out.append(sub)
        sub = sub[:-1]
    if sub.endswith("L"):
        out.append(sub)
    return out


def _down_star_expand(tree: Tree, address: str) -> list[str]:
    out = []
    n = len(address)
    for a in tree.by_address:
        if len(a) > n and a.startswith(address) and "L" not in a[n:]:
            out.append(a)
    return out


def _step(tree: Tree, address: str, op: Op, rest_empty: bool) -> list[str]:
    if op.up:
        if op.path in "01L" and op.path:
            up = NodeAddress.up(address, op.path)
            return [] if up is None else [up]
        if op.path == "":
            up = NodeAddress.up(address)
            return [] if up is None else [up]
        # /\* or /\U
        if not NodeAddress.is_locally_fixed(address):
            return [address[:-1]]
        if op.path == "*":
            return _up_star_expand(address)
        return []
    # down
    if op.path in ("0", "1", "L"):
        return [address + op.path]
    nxt = address + op.path
    if nxt in tree:
        return [nxt]
    if op.path == "*" and address + "U" in tree:
        return [address + "U"]
    if op.path == "U":
        return [a for a in _down_star_expand(tree, address) if a.endswith("0")]
    return _down_star_expand(tree, address)


def reach(tree: Tree, address: str, modality: Modality) -> Iterator[str]:
    """Every existing address reached from ``address`` along ``modality`` (no ``C``)."""
    frontier = [address]
    ops = modality.ops
    for i, op in enumerate(ops):
        nxt: list[str] = []
        for a in frontier:
            for b in _step(tree, a, op, i == len(ops) - 1):
                if b not in nxt:
                    nxt.append(b)
        frontier = nxt
        if not frontier:
            return
    for a in frontier:
        if a in tree:
            yield a


def go(tree: Tree, address: str, modality: Modality) -> str | None:
    """The address ``go(modality)`` moves to (literal moves, DyLan ``NodeAddress.go``)."""
    a: str | None = address
    for op in modality.ops:
        if a is None:
            return None
        if op.up:
            a = NodeAddress.up(a, op.path)
        else:
            a = a + op.path
    return a


def path_to(source: str, target: str) -> Modality:
    """The literal modality leading from ``source`` to ``target`` (DyLan ``pathTo``)."""
    a = source
    ops = []
    while not target.startswith(a):
        ops.append(Op(True, a[-1]))
        a = a[:-1]
    while a != target:
        nxt = target[len(a)]
        ops.append(Op(False, nxt))
        a += nxt
    return Modality(tuple(ops))
