"""Dense SIFT: 32-d (2 x 2 spatial bins x 8 orientations), unit rows, flat grid dropped."""

from __future__ import annotations

import numpy as np

from grounding.segment import Box
from grounding.sift import DESCRIPTOR_DIM, dense_sift


def test_flat_background_gives_no_descriptors() -> None:
    assert dense_sift(np.full((64, 64, 3), 210, np.uint8)).shape == (0, DESCRIPTOR_DIM)


def test_descriptors_are_unit_rows_on_the_object_only() -> None:
    img = np.full((64, 64, 3), 210, np.uint8)
    img[20:44, 20:44] = (30, 30, 160)
    box = Box(20, 20, 44, 44)
    d = dense_sift(img, box, canon=48, step=4)
    grid = len(range(4, 48 - 4 + 1, 4)) ** 2
    assert d.shape[1] == DESCRIPTOR_DIM == 32
    assert 0 < len(d) < grid  # flat cells inside the square and in the margin are dropped
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0, atol=1e-5)


def test_a_finer_step_gives_more_descriptors() -> None:
    img = np.full((64, 64, 3), 210, np.uint8)
    img[16:48, 10:54] = 40
    assert len(dense_sift(img, canon=48, step=4)) > len(dense_sift(img, canon=48, step=8))
