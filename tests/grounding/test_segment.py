"""Segmentation: the bounding box of the one object on a lit, off-white table."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from grounding.segment import bounding_box


@given(st.integers(4, 20), st.integers(4, 20), st.integers(8, 24), st.integers(8, 24),
       st.sampled_from([(40, 40, 200), (200, 60, 30), (30, 30, 30), (60, 160, 60)]))
def test_box_finds_a_rectangle_on_a_gradient_background(x0: int, y0: int, w: int, h: int,
                                                        colour: tuple[int, int, int]) -> None:
    img = np.zeros((56, 56, 3), np.float32)
    img[:] = 225 + np.linspace(-12, 12, 56)[None, :, None]  # uneven light across the table
    img[y0 : y0 + h, x0 : x0 + w] = colour
    box = bounding_box(img.astype(np.uint8))
    assert abs(box.x0 - x0) <= 1 and abs(box.y0 - y0) <= 1
    assert abs(box.x1 - (x0 + w)) <= 1 and abs(box.y1 - (y0 + h)) <= 1


def test_rendered_object_box_is_inside_the_image_and_not_the_whole_of_it() -> None:
    from grounding.render import render_object

    for i, shape in enumerate(("circle", "square", "triangle")):
        img = render_object("blue", shape, seed=[9, i], size=96)
        box = bounding_box(img)
        assert 0 <= box.x0 < box.x1 <= 96 and 0 <= box.y0 < box.y1 <= 96
        assert box.width * box.height < 0.8 * 96 * 96
