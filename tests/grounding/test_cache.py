"""Cache entries: a round trip gives the arrays back; any damage is a miss, never a value."""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from grounding.cache import load_entry, save_entry

RECORD = {"fingerprint": "f" * 64, "image": "abc"}


@given(arrays(np.float32, st.integers(0, 40), elements=st.floats(-1e6, 1e6, width=32)))
def test_round_trip(tmp_path_factory: pytest.TempPathFactory, v: np.ndarray) -> None:
    p = tmp_path_factory.mktemp("rt") / "e.npz"
    save_entry(p, {"vector": v}, RECORD)
    got = load_entry(p, RECORD)
    assert got is not None and got["vector"].dtype == v.dtype
    assert np.array_equal(got["vector"], v)


def _damages(p: Path) -> dict[str, bytes]:
    good = p.read_bytes()
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0xFF
    return {"zero-length": b"", "truncated": good[: len(good) // 2], "flipped byte": bytes(flipped),
            "garbage": b"not a zip at all"}


@pytest.mark.parametrize("damage", ["zero-length", "truncated", "flipped byte", "garbage"])
def test_a_damaged_entry_is_never_used(tmp_path: Path, damage: str) -> None:
    p = tmp_path / "e.npz"
    save_entry(p, {"vector": np.arange(200, dtype=np.float32)}, RECORD)
    p.write_bytes(_damages(p)[damage])
    assert load_entry(p, RECORD) is None


def test_altered_but_well_formed_values_fail_the_checksum(tmp_path: Path) -> None:
    p = tmp_path / "e.npz"
    save_entry(p, {"vector": np.arange(5, dtype=np.float32)}, RECORD)
    with zipfile.ZipFile(p) as z:
        record = z.read("__record__.npy")
    zeroed = tmp_path / "zeroed.npz"
    with zipfile.ZipFile(zeroed, "w") as z:  # the same record, the features zeroed
        z.writestr("__record__.npy", record)
        with z.open("vector.npy", "w") as fh:
            np.save(fh, np.zeros(5, np.float32))
    assert load_entry(zeroed, RECORD) is None


def test_an_entry_of_another_fingerprint_or_key_is_not_used(tmp_path: Path) -> None:
    p = tmp_path / "e.npz"
    save_entry(p, {"vector": np.ones(3, np.float32)}, RECORD)
    assert load_entry(p, {**RECORD, "fingerprint": "g" * 64}) is None
    assert load_entry(p, {**RECORD, "image": "abd"}) is None
    assert load_entry(tmp_path / "missing.npz", RECORD) is None


def test_a_pickled_array_is_refused(tmp_path: Path) -> None:
    p = tmp_path / "e.npz"
    np.savez(p, __record__=np.array("{}"), vector=np.array([object()], dtype=object))
    assert load_entry(p, {}) is None


def test_no_temporary_file_is_left_behind(tmp_path: Path) -> None:
    save_entry(tmp_path / "e.npz", {"v": np.ones(2)}, RECORD)
    assert [q.name for q in tmp_path.iterdir()] == ["e.npz"]
