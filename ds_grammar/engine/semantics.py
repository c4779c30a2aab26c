"""The maximal semantics of a (partial) DS tree, as DyLan reports it after every word.

Following DyLan's ``Tree.getMaximalSemantics``:

1. unfixed nodes (``*``) are merged, where possible, with the first fixed node without
   daughters whose type they match;
2. every daughterless node with a type or type requirement but no formula gets an
   underspecified formula for its type (``e``: ``[x:e|head==x:e]``, ``e>t``: an event with
   its subject, ``t``: ``[e1:es|head==e1:es]``...), with fresh labels;
3. bottom-up: a node with both daughters is the functor beta-reduced with the argument,
   conjoined with its unfixed daughters (minus their heads) and its LINKed tree; a ``+Q``
   node adds ``question(head)``. (Negation, ``+neg``, is not part of it in the DyLan
   version the golden files come from: ``no`` leaves no ``not(...)`` there.)

>>> from ds_grammar.engine.tree import Tree
>>> from ds_grammar.grammar.readers import read_label
>>> print(maximal_semantics(Tree.axiom(read_label("?ty(t)"))))
[e1 : es|head==e1 : es]
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ds_grammar.engine import labels as L
from ds_grammar.engine.formulas import apply, conjoin, freshen, remove_head
from ds_grammar.engine.tree import Node, Tree
from ds_grammar.errors import GrammarError
from ttr.errors import TTRError
from ttr.memo import IdentityMemo
from ttr.parse import parse
from ttr.subtype import is_subtype
from ttr.types import JoinType, Lambda, RecordType, Type

__all__ = ["UNDERSPECIFIED", "lone_daughter", "maximal_semantics", "reported_semantics"]

_P = parse

UNDERSPECIFIED: dict[str, Type] = {
    "e": _P("[x:e|head==x:e]"),
    "es": _P("[e1:es|head==e1:es]"),
    "cn": _P("[x:e|head==x:e]"),
    "t": _P("[e1:es|head==e1:es]"),
    "e>(es>cn)": _P("R2^R1^(R1 ++ (R2 ++ [head==R1.head:es]))"),
    "es>cn": _P("R1^(R1 ++ [head==R1.head:es])"),
    "e>cn": _P("R1^(R1 ++ [head==R1.head:e])"),
    "e>t": _P("R1^(R1 ++ [e1:es|head==e1:es|p==subj(e1, R1.head):t])"),
    "e>(e>t)": _P("R2^R1^(R1 ++ (R2 ++ [head:es]))"),
    "es>(e>(e>t))": _P("R3^R2^R1^(R1 ++ (R2 ++ (R3 ++ [head:es])))"),
    "e>(e>(e>t))": _P("R3^R2^R1^(R1 ++ (R2 ++ (R3 ++ [head:es])))"),
    "cn>e": _P("R1^[r:R1|x:e|head==x:e]"),
    "cn>es": _P("R1^[r:R1|e1:es|head==e1:es]"),
}

_QUESTION = _P("[p==question(head):t]")
_IMAGINARY_E = _P("[x:e|head==x:e]")
_Q = L.Feature("+Q")


def _formula(node: Node) -> Any:
    for x in node.labels:
        if isinstance(x, L.Fo):
            return x.formula
    return None


def _type(node: Node) -> L.DSType | None:
    req = None
    ty = None
    for x in node.labels:
        if isinstance(x, L.Req) and isinstance(x.label, L.Ty):
            req = x.label.type
        elif isinstance(x, L.Ty):
            ty = x.type
    return req if req is not None else ty


def lone_daughter(tree: Tree) -> str | None:
    """The address of a fixed daughter (``...0`` or ``...1``) whose sister is not in
    ``tree``, or None. A tree with one has no maximal semantics: DyLan's
    ``getMaximalSemantics`` logs "node with only one fixed daughter" and returns no
    formula, on which its parser fails with an exception.

    >>> from ds_grammar.grammar.readers import read_label
    >>> t = Tree.axiom(read_label("?ty(t)"))
    >>> lone_daughter(t) is None, lone_daughter(t.make("0"))
    (True, '00')
    """
    nodes = tree.by_address
    for a in nodes:
        if len(a) > 1 and a[-1] in "01" and a[:-1] + ("1" if a[-1] == "0" else "0") not in nodes:
            return a
    return None


def _fixed_daughters(nodes: dict[str, Node], addr: str) -> int:
    return (addr + "0" in nodes) + (addr + "1" in nodes)


def _unifiable(point: Node, unfixed: Node) -> bool:
    """DyLan's ``Node.isUnifiable``: no clashing types, and the merge point's formula (if
    both have one) subsumes the unfixed node's."""
    a, b = _type(point), _type(unfixed)
    if a is not None and b is not None and a != b:
        return False
    pf, uf = _formula(point), _formula(unfixed)
    if pf is not None and uf is not None and pf != uf:
        try:
            return is_subtype(uf, pf, relabel=True)
        except TTRError:
            return False
    return True


def _reachable(unfixed: str, address: str) -> bool:
    """Can the unfixed node at ``unfixed`` be fixed at ``address``? (DyLan's
    ``NodeAddress.subsumes``: ``*`` stands for any ``[01]*`` path, ``U`` for ``1*0``.)"""
    mother, rest = unfixed[:-1], address[len(unfixed) - 1:]
    if not address.startswith(mother) or any(c not in "01" for c in rest):
        return False
    return unfixed.endswith("*") or (rest.endswith("0") and set(rest[:-1]) <= {"1"})


def _merge_unfixed(nodes: dict[str, Node]) -> tuple[dict[str, Node], tuple[str, str] | None]:
    """DyLan's ``Tree.mergeUnfixed``: each unfixed node (``*`` or ``U``, here in address
    order) merged into the first fixed daughterless node (address order) it is unifiable
    with; the nodes after it and the last merge done (unfixed address, merge point)."""
    last: tuple[str, str] | None = None
    for u in sorted(a for a in nodes if a.endswith(("*", "U"))):
        if u not in nodes:
            continue
        un = nodes[u]
        for a in sorted(nodes):
            if a.startswith(u) or a.endswith(("*", "U")) or not _reachable(u, a):
                continue
            if _fixed_daughters(nodes, a) == 0 and _unifiable(nodes[a], un):
                point = nodes[a]
                pf, uf = _formula(point), _formula(un)
                labels = set(point.labels) | set(un.labels)
                if pf is not None and uf is not None:
                    labels.discard(L.Fo(pf))
                nodes[a] = Node(a, frozenset(labels))
                del nodes[u]
                for d in sorted(x for x in list(nodes) if x.startswith(u) and x != u):
                    n = nodes.pop(d)
                    new = a + d[len(u):]
                    nodes[new] = Node(new, n.labels)
                last = (u, a)
                break
    return nodes, last


def _add_underspecified(nodes: dict[str, Node], fresh: Callable[[str], str]) -> None:
    for a in sorted(nodes):
        n = nodes[a]
        if _fixed_daughters(nodes, a):
            continue
        t = _type(n)
        if t is None or _formula(n) is not None:
            continue
        f = UNDERSPECIFIED.get(str(t))
        if f is None:
            continue
        nodes[a] = Node(a, n.labels | {L.Fo(freshen(f, fresh))})


def _sem(nodes: dict[str, Node], addr: str, fresh: Callable[[str], str]) -> Any:
    root = nodes[addr]
    nfixed = _fixed_daughters(nodes, addr)
    if nfixed == 1:
        raise GrammarError(f"node {addr} has only one fixed daughter, so the tree has no "
                           "semantics", file="<tree>")
    unfixed = None
    for suffix in ("*", "U"):
        if addr + suffix in nodes:
            u = _sem(nodes, addr + suffix, fresh)
            if isinstance(u, Lambda):
                u = apply(u, freshen(_IMAGINARY_E, fresh))
            unfixed = u if unfixed is None else conjoin(unfixed, remove_head(u))
    f = _formula(root)
    result: Any = f if f is not None else RecordType(())
    if nfixed == 2:
        arg = _sem(nodes, addr + "0", fresh)
        fn = _sem(nodes, addr + "1", fresh)
        result = apply(fn, arg) if isinstance(fn, (Lambda, JoinType)) else conjoin(arg, fn)
        if unfixed is not None:
            result = conjoin(result, remove_head(unfixed))
    elif unfixed is not None:
        result = conjoin(result, remove_head(unfixed))
    if addr + "L" in nodes:
        result = conjoin(result, _sem(nodes, addr + "L", fresh))
    if _Q in root.labels:
        result = conjoin(freshen(_QUESTION, fresh), result)
    return result


# maximal_semantics by the identity of the tree: a state whose word failed or left the
# tree as it was, a dialogue turn and its last parse state all ask for the same tree
# object again. (Not by equality: trees are equal whatever their counters, which decide
# the fresh labels.)
_MEMO: IdentityMemo[Type] = IdentityMemo(1024)


def maximal_semantics(tree: Tree, root: str = "0") -> Type:
    """The record type (or disjunction of record types) a partial tree stands for."""
    hit = _MEMO.get((tree,), root)
    if hit is not None:
        return hit
    return _MEMO.put((tree,), _maximal_semantics(tree, root), root)


def _maximal_semantics(tree: Tree, root: str) -> Type:
    counter = dict(tree.counters)

    def fresh(r: str) -> str:
        n = counter.get(r, 0) + 1
        counter[r] = n
        return f"{r}{n}"

    nodes, _ = _merge_unfixed(dict(tree.by_address))
    _add_underspecified(nodes, fresh)
    out: Type = _sem(nodes, root, fresh)
    return out


def _late(unfixed: str) -> bool:
    """DyLan's ``NodeAddress.isLateUnfixed``: a ``*`` node below a non-root node, not the
    ``L*`` of a LINKed tree (late ``*``-adjunction, as in short answers to wh-questions)."""
    return unfixed.endswith("*") and not unfixed.endswith("L*") and unfixed != "0*"


def reported_semantics(tree: Tree) -> Type:
    """The semantics DyLan reports for a parse state whose tree is ``tree``.

    This is :func:`maximal_semantics` except in one case, taken from
    DyLan's ``Tree.getMaximalSemantics``: when an unfixed node was merged (into a fixed
    daughterless node it is unifiable with) the tree stands for two readings, the tree as
    it is and the tree with its unfixed nodes merged, and DyLan reports their disjunction
    ``( unmerged || merged )``; unless the last node merged went to the predicate node
    ``01`` or is a late ``*`` node (:func:`_late`): then only the merged reading.

    >>> axiom = Tree.axiom(L.Req(L.Ty("t")))
    >>> reported_semantics(axiom) == maximal_semantics(axiom)
    True
    """
    nodes = dict(tree.by_address)
    merged_sem = maximal_semantics(tree)
    if not any(a.endswith(("*", "U")) for a in nodes):
        return merged_sem
    _, last = _merge_unfixed(dict(nodes))
    if last is None or last[1] == "01" or _late(last[0]):
        return merged_sem
    counter = dict(tree.counters)

    def fresh(r: str) -> str:
        n = counter.get(r, 0) + 1
        counter[r] = n
        return f"{r}{n}"

    _add_underspecified(nodes, fresh)
    return JoinType(_sem(nodes, "0", fresh), merged_sem)
