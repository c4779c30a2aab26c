"""The visual dictionary and bags of visual words."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from grounding.dictionary import Dictionary, build_dictionary
from grounding.errors import GroundingError


@given(st.integers(0, 40), st.integers(0, 5))
def test_bag_counts_every_descriptor_once(n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    d = Dictionary(rng.normal(size=(7, 5)).astype(np.float32))
    bag = d.bag(rng.normal(size=(n, 5)).astype(np.float32))
    assert bag.shape == (7,) and int(bag.sum()) == n


def test_assign_is_the_nearest_centre() -> None:
    rng = np.random.default_rng(1)
    c = rng.normal(size=(9, 4)).astype(np.float32)
    x = rng.normal(size=(50, 4)).astype(np.float32)
    brute = ((x[:, None, :] - c[None]) ** 2).sum(-1).argmin(1)
    assert (Dictionary(c).assign(x) == brute).all()


def test_build_is_seeded_and_checks_its_input() -> None:
    rng = np.random.default_rng(0)
    x = rng.normal(size=(300, 4)).astype(np.float32)
    a, b = build_dictionary(x, 8, seed=2), build_dictionary(x, 8, seed=2)
    assert a.centres.shape == (8, 4) and np.array_equal(a.centres, b.centres)
    with pytest.raises(GroundingError, match="descriptors"):
        build_dictionary(x[:5], 8)
