"""Where the boxes of a drawn tree go: a tidy layered layout.

Each node is a box of a given size. A subtree takes the width of its widest level of
boxes side by side (its own box or its daughters' subtrees, ``gap`` apart); daughters sit
``level_gap`` below their mother's box, left to right in the given order; a mother is
centred over her first and last daughters (kept inside her subtree's span). Several roots
are placed side by side.

Laws (Hypothesis tests of the same names): ``boxes_do_not_overlap``: no two placed boxes
overlap; ``daughters_below_their_mother``: every daughter's top is below her mother's
bottom.

>>> boxes = layout(["0"], {"0": ["00", "01"]}, {"0": (40, 20), "00": (30, 20), "01": (50, 20)},
...                gap=10, level_gap=15)
>>> [(a, b.x, b.y) for a, b in sorted(boxes.items())]
[('0', 20.0, 0.0), ('00', 0.0, 35.0), ('01', 40.0, 35.0)]
>>> width_and_height(boxes)
(90.0, 55.0)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import attrs

__all__ = ["Box", "layout", "width_and_height"]


@attrs.frozen
class Box:
    """A placed box: its top-left corner and its size."""

    x: float
    y: float
    width: float
    height: float

    @property
    def centre(self) -> float:
        return self.x + self.width / 2

    @property
    def bottom(self) -> float:
        return self.y + self.height


def _post_order(roots: Sequence[str], children: Mapping[str, Sequence[str]]) -> list[str]:
    order: list[str] = []
    stack = [(r, False) for r in reversed(roots)]
    while stack:
        node, done = stack.pop()
        if done:
            order.append(node)
            continue
        stack.append((node, True))
        stack.extend((c, False) for c in reversed(children.get(node, ())))
    return order


def layout(roots: Sequence[str], children: Mapping[str, Sequence[str]],
           size: Mapping[str, tuple[float, float]], *, gap: float = 24.0,
           level_gap: float = 36.0) -> dict[str, Box]:
    """The box of every node reachable from ``roots`` (``size``: width and height of each
    node's box; ``children``: its daughters in order), with the top-left of the whole
    picture at (0, 0)."""
    span: dict[str, float] = {}
    for node in _post_order(roots, children):
        kids = children.get(node, ())
        below = sum(span[k] for k in kids) + gap * (len(kids) - 1) if kids else 0.0
        span[node] = max(float(size[node][0]), below)
    boxes: dict[str, Box] = {}
    left = 0.0
    for root in roots:
        _place(root, left, 0.0, children, size, span, gap, level_gap, boxes)
        left += span[root] + gap
    return boxes


def _place(root: str, left: float, top: float, children: Mapping[str, Sequence[str]],
           size: Mapping[str, tuple[float, float]], span: Mapping[str, float], gap: float,
           level_gap: float, boxes: dict[str, Box]) -> None:
    """Place the subtree of ``root`` in the span starting at ``left``, its box at ``top``:
    daughters first (their tops depend only on their mother's), then the mother over them."""
    pending = [(root, left, top)]
    order: list[tuple[str, float, float]] = []
    while pending:
        node, x0, y0 = pending.pop()
        order.append((node, x0, y0))
        kids = children.get(node, ())
        total = sum(span[k] for k in kids) + gap * (len(kids) - 1)
        start = x0 + (span[node] - total) / 2
        below = y0 + size[node][1] + level_gap
        for k in kids:
            pending.append((k, start, below))
            start += span[k] + gap
    for node, x0, y0 in reversed(order):  # daughters are placed before their mother
        w, h = float(size[node][0]), float(size[node][1])
        kids = children.get(node, ())
        centre = (boxes[kids[0]].centre + boxes[kids[-1]].centre) / 2 if kids else x0 + span[node] / 2
        x = min(max(centre - w / 2, x0), x0 + span[node] - w)
        boxes[node] = Box(x, y0, w, h)


def width_and_height(boxes: Mapping[str, Box]) -> tuple[float, float]:
    """The size of the picture: the right-most and lowest edge of any box."""
    if not boxes:
        return 0.0, 0.0
    return max(b.x + b.width for b in boxes.values()), max(b.bottom for b in boxes.values())
