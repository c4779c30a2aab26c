"""DS trees: node addresses, nodes (sets of labels), immutable trees with a pointer.

Addresses are DyLan's strings over ``0 1 L * U`` rooted at ``0``: ``00`` is the argument
daughter of the root, ``01`` its functor daughter, ``0L`` the root of a tree LINKed to it,
``0*`` an unfixed node below it and ``0U`` a locally unfixed one.

A :class:`Tree` is an immutable value: every operation returns a new tree sharing the
unchanged :class:`Node` objects with the old one (structural sharing, no deep copies).
Equality is structural (nodes and pointer); fresh-variable counters ride along with the
tree (as in DyLan) but do not take part in equality.

>>> t = Tree.axiom()
>>> t.pointer
'0'
>>> t2 = t.make("0").go_to("00")
>>> sorted(t2.addresses), t2.pointer
(['0', '00'], '00')
>>> t == Tree.axiom()
True
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from typing import Any

import attrs

__all__ = ["ROOT", "Node", "NodeAddress", "Tree"]

ROOT = "0"


class NodeAddress:
    """Helpers on address strings (addresses are plain ``str`` values for speed).

    >>> NodeAddress.up("010", "0"), NodeAddress.up("010", "1"), NodeAddress.up("0", "0")
    ('01', None, None)
    >>> NodeAddress.is_locally_fixed("00*"), NodeAddress.is_fixed("0*0")
    (False, False)
    """

    @staticmethod
    def down(address: str, path: str) -> str:
        return address + path

    @staticmethod
    def up(address: str, path: str = "") -> str | None:
        """The mother address along ``path`` (any kind when empty), or None."""
        if len(address) < 2:
            return None
        if path and not address.endswith(path):
            return None
        return address[:-1]

    @staticmethod
    def is_root(address: str) -> bool:
        return address == ROOT

    @staticmethod
    def is_locally_fixed(address: str) -> bool:
        return not address.endswith(("*", "U"))

    @staticmethod
    def is_fixed(address: str) -> bool:
        return "*" not in address and "U" not in address

    @staticmethod
    def local_root(address: str) -> str:
        """The root of the (possibly LINKed) tree the address lies in."""
        i = address.rfind("L")
        return address[: i + 1] if i >= 0 else ROOT


@attrs.frozen(cache_hash=True)
class Node:
    """A node: its address and a frozen set of labels (DyLan: a set of labels)."""

    address: str
    labels: frozenset[Any] = frozenset()

    def __contains__(self, label: object) -> bool:
        return label in self.labels

    def __iter__(self) -> Iterator[Any]:
        return iter(self.labels)

    def add(self, label: Any) -> Node:
        if label in self.labels:
            return self
        return Node(self.address, self.labels | {label})

    def remove(self, label: Any) -> Node:
        if label not in self.labels:
            return self
        return Node(self.address, self.labels - {label})

    def moved(self, address: str) -> Node:
        return Node(address, self.labels)


def _index(nodes: tuple[tuple[str, Node], ...]) -> dict[str, Node]:
    return dict(nodes)


@attrs.frozen(cache_hash=True)
class Tree:
    """An immutable DS tree: nodes by address, one pointer, fresh-variable counters.

    ``counters`` maps a variable root (``x``, ``e``, ``p``, ``r``) to the last number used;
    it is excluded from equality (two trees with the same nodes are the same tree).
    """

    nodes: tuple[tuple[str, Node], ...]
    pointer: str = ROOT
    counters: tuple[tuple[str, int], ...] = attrs.field(default=(), eq=False)
    _by_address: dict[str, Node] = attrs.field(
        init=False, eq=False, repr=False, hash=False
    )

    def __attrs_post_init__(self) -> None:
        object.__setattr__(self, "_by_address", _index(self.nodes))

    # ------------------------------------------------------------ construction
    @classmethod
    def axiom(cls, requirement: Any = None) -> Tree:
        """The axiom tree: one root node (with ``requirement`` when given, e.g. ?ty(t))."""
        labels = frozenset() if requirement is None else frozenset({requirement})
        return cls(((ROOT, Node(ROOT, labels)),), ROOT)

    @classmethod
    def of(cls, nodes: Iterable[Node], pointer: str = ROOT,
           counters: Mapping[str, int] | None = None) -> Tree:
        items = tuple(sorted((n.address, n) for n in nodes))
        return cls(items, pointer, tuple(sorted((counters or {}).items())))

    def _with(self, by_address: Mapping[str, Node], pointer: str | None = None,
              counters: tuple[tuple[str, int], ...] | None = None) -> Tree:
        return Tree(
            tuple(sorted(by_address.items())),
            self.pointer if pointer is None else pointer,
            self.counters if counters is None else counters,
        )

    # ------------------------------------------------------------ access
    @property
    def addresses(self) -> list[str]:
        return [a for a, _ in self.nodes]

    @property
    def by_address(self) -> Mapping[str, Node]:
        return self._by_address

    def get(self, address: str | None) -> Node | None:
        if address is None:
            return None
        return self._by_address.get(address)

    def __contains__(self, address: object) -> bool:
        return address in self._by_address

    def __len__(self) -> int:
        return len(self.nodes)

    @property
    def pointed(self) -> Node:
        return self._by_address[self.pointer]

    @property
    def root(self) -> Node:
        return self._by_address[ROOT]

    def daughters(self, address: str, order: str = "01L*U") -> list[Node]:
        out = []
        for suffix in order:
            n = self._by_address.get(address + suffix)
            if n is not None:
                out.append(n)
        return out

    # ------------------------------------------------------------ updates
    def go_to(self, address: str) -> Tree:
        if address == self.pointer:
            return self
        return Tree(self.nodes, address, self.counters)

    def make(self, suffix: str) -> Tree:
        """Make the daughter ``pointer + suffix`` if absent (pointer stays)."""
        addr = self.pointer + suffix
        if addr in self._by_address:
            return self
        d = dict(self._by_address)
        d[addr] = Node(addr)
        return self._with(d)

    def replace_node(self, node: Node) -> Tree:
        old = self._by_address.get(node.address)
        if old is node:
            return self
        if old is None:
            d = dict(self._by_address)
            d[node.address] = node
            return self._with(d)
        nodes = self.nodes  # the same addresses: the order stays, no sort needed
        i = next(k for k, (a, _) in enumerate(nodes) if a == node.address)
        return Tree(nodes[:i] + ((node.address, node),) + nodes[i + 1:], self.pointer,
                    self.counters)

    def put(self, label: Any) -> Tree:
        n = self.pointed
        m = n.add(label)
        return self if m is n else self.replace_node(m)

    def delete(self, label: Any) -> Tree:
        n = self.pointed
        m = n.remove(label)
        return self if m is n else self.replace_node(m)

    def merge_node(self, address: str) -> Tree:
        """DyLan merge: move ``address``'s labels and daughters onto the pointed node."""
        d = dict(self._by_address)
        src = d.pop(address)
        target = self.pointer
        for a in sorted(a for a in self._by_address if a.startswith(address) and a != address):
            node = d.pop(a)
            new = target + a[len(address):]
            old = d.get(new)
            d[new] = Node(new, node.labels | (old.labels if old else frozenset()))
        tgt = d[target]
        d[target] = Node(target, tgt.labels | src.labels)
        return self._with(d)

    def fresh(self, root: str) -> tuple[str, Tree]:
        """A fresh variable name ``root+n`` and the tree with its counter advanced."""
        c = dict(self.counters)
        n = c.get(root, 0) + 1
        c[root] = n
        return f"{root}{n}", Tree(self.nodes, self.pointer, tuple(sorted(c.items())))

    def with_counters(self, counters: tuple[tuple[str, int], ...]) -> Tree:
        return Tree(self.nodes, self.pointer, counters)

    # ------------------------------------------------------------ properties
    def is_complete(self, is_requirement: Any) -> bool:
        """No outstanding requirement anywhere and the pointer at the root (DyLan)."""
        if self.pointer != ROOT:
            return False
        return not any(is_requirement(lab) for _, n in self.nodes for lab in n.labels)

    def __str__(self) -> str:
        parts = []
        for a, n in self.nodes:
            mark = "*" if a == self.pointer else ""
            parts.append(f"{mark}{a}:[{', '.join(sorted(str(l) for l in n.labels))}]")
        return "Tree " + " ".join(parts)
