"""A Hypothesis strategy of DS trees for the display tests: any addresses (orphans
included), labels of every kind (formulas, requirements, odd characters), any pointer."""

from __future__ import annotations

from hypothesis import strategies as st

from ds_grammar.engine import labels as L
from ds_grammar.engine.tree import Node, Tree
from ttr.parse import parse

_FORMULAS = [parse(s) for s in (
    "[x : e|head==x : e]",
    "R^(R ++ [p==red(R.head) : t])",
    "[x==o1 : e|p==red(x) : t|r : [y : e|q==near(x, y) : t]]",
    "([x : e] || [y : e|p==r(y) : t])",
)]
_ODD = ["<&\"'>", "a\x00b\x1f", "\u4e2d\u6587", "e\u0301", "\u202eevil", "\ud800"]
LABELS = st.one_of(
    st.sampled_from([L.Req(L.Ty("t")), L.Req(L.Ty(L.Fn("e", "t"))), L.Ty("e"), L.Ty("cn"),
                     L.Req(L.Exists("tn")), L.Feature("+Q"), L.BOTTOM_LABEL,
                     L.Pred("class", ("obj",)), L.Fo(L.Meta("X"))]),
    st.sampled_from(_FORMULAS).map(L.Fo),
    st.sampled_from(_ODD).map(L.Feature),
    st.sampled_from(_ODD).map(lambda s: L.Pred(s, (s,))),
)


@st.composite
def trees(draw: st.DrawFn, max_nodes: int = 12) -> Tree:
    addresses = ["0"]
    for _ in range(draw(st.integers(0, max_nodes - 1))):
        mother = draw(st.sampled_from(addresses))
        step = draw(st.sampled_from("01L*U"))
        if mother + step not in addresses:
            addresses.append(mother + step)
    if draw(st.booleans()):  # drop a node: its daughters hang from the nearest ancestor
        gone = draw(st.sampled_from(addresses))
        if gone != "0":
            addresses.remove(gone)
    nodes = [Node(a, frozenset(draw(st.lists(LABELS, max_size=4)))) for a in addresses]
    return Tree.of(nodes, draw(st.sampled_from(addresses)))
