"""The colour feature: 16 x 4 x 4 HSV histogram, red's hue wrap-around."""

from __future__ import annotations

import cv2
import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from grounding.colour import COLOUR_DIM, H_BINS, hsv_histogram, hue_bin

images = arrays(np.uint8, st.tuples(st.integers(1, 12), st.integers(1, 12), st.just(3)))


@given(images)
def test_histogram_is_a_256_bin_distribution(img: np.ndarray) -> None:
    h = hsv_histogram(img)
    assert h.shape == (COLOUR_DIM,) == (256,)
    assert h.dtype == np.float32
    assert (h >= 0).all()
    assert abs(float(h.sum()) - 1.0) < 1e-5


@given(st.integers(0, 179))
def test_hue_bin_in_range(hue: int) -> None:
    b = int(hue_bin(np.array([hue]))[0])
    assert 0 <= b < H_BINS


def test_red_wraps_around_into_one_bin() -> None:
    # OpenCV hue runs 0..179; red lies at both ends and must not split across two bins.
    assert set(hue_bin(np.array([175, 177, 179, 0, 2, 5])).tolist()) == {0}
    assert int(hue_bin(np.array([90]))[0]) == 8


def _solid(hue: int) -> np.ndarray:
    hsv = np.full((6, 6, 3), (hue, 230, 200), np.uint8)
    return cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)


def test_reds_either_side_of_zero_have_the_same_histogram_peak() -> None:
    assert int(hsv_histogram(_solid(178)).argmax()) == int(hsv_histogram(_solid(2)).argmax())
    assert int(hsv_histogram(_solid(178)).argmax()) != int(hsv_histogram(_solid(110)).argmax())
