"""The tidy layout of drawn trees (ds_grammar/engine/display/layout.py)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.engine.display.decorations import hierarchy
from ds_grammar.engine.display.layout import Box, layout, width_and_height
from tests.ds_grammar.engine.display.trees import trees

SIZES = st.tuples(st.floats(1, 300), st.floats(1, 200))


def _overlap(a: Box, b: Box) -> bool:
    eps = 1e-6
    return (a.x < b.x + b.width - eps and b.x < a.x + a.width - eps
            and a.y < b.bottom - eps and b.y < a.bottom - eps)


@st.composite
def placed(draw: st.DrawFn) -> tuple[dict[str | None, list[str]], dict[str, Box]]:
    below = hierarchy(draw(trees(max_nodes=16)))
    nodes = [a for kids in below.values() for a in kids]
    size = {a: draw(SIZES) for a in nodes}
    gap, level_gap = draw(st.floats(0, 40)), draw(st.floats(0, 60))
    roots = below.get(None, [])
    kids = {k: v for k, v in below.items() if k is not None}
    return below, layout(roots, kids, size, gap=gap, level_gap=level_gap)


@given(placed())
def test_boxes_do_not_overlap(case: tuple[dict[str | None, list[str]], dict[str, Box]]) -> None:
    _, boxes = case
    items = list(boxes.values())
    assert not any(_overlap(a, b) for i, a in enumerate(items) for b in items[i + 1:])


@given(placed())
def test_daughters_below_their_mother(case: tuple[dict[str | None, list[str]], dict[str, Box]]) -> None:
    below, boxes = case
    for m, kids in below.items():
        if m is not None:
            assert all(boxes[k].y >= boxes[m].bottom for k in kids)


def test_a_mother_is_centred_over_her_daughters_and_the_picture_fits() -> None:
    boxes = layout(["a"], {"a": ["b", "c"]}, {"a": (10, 10), "b": (100, 10), "c": (100, 10)},
                   gap=20, level_gap=5)
    assert boxes["a"].centre == (boxes["b"].centre + boxes["c"].centre) / 2
    assert width_and_height(boxes) == (220.0, 25.0) and width_and_height({}) == (0.0, 0.0)
