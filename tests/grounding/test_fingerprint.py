"""Fingerprints cover settings, the source of the computing modules and library versions."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from grounding.fingerprint import checksum, fingerprint, source_digest


def test_editing_a_module_changes_the_fingerprint(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    mod = tmp_path / "fp_probe_module.py"
    mod.write_text("X = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    before = fingerprint({"a": 1}, modules=("fp_probe_module",))
    assert before == fingerprint({"a": 1}, modules=("fp_probe_module",))
    mod.write_text("X = 1  # an edit\n")
    assert fingerprint({"a": 1}, modules=("fp_probe_module",)) != before
    sys.modules.pop("fp_probe_module", None)


def test_the_feature_fingerprints_follow_the_grounding_sources() -> None:
    from grounding.features import DEFAULT_SETTINGS

    assert source_digest(["grounding.sift"]) != source_digest(["grounding.colour"])
    assert DEFAULT_SETTINGS.feature_fingerprint() != DEFAULT_SETTINGS.dictionary_fingerprint()
    assert importlib.util.find_spec("grounding.images") is not None


@given(st.lists(st.binary(max_size=8), max_size=4), st.lists(st.binary(max_size=8), max_size=4))
def test_checksum_is_injective_on_part_sequences(a: list[bytes], b: list[bytes]) -> None:
    assert (checksum(*a) == checksum(*b)) == (a == b)


@given(st.dictionaries(st.text(max_size=5), st.integers(), max_size=4),
       st.dictionaries(st.text(max_size=5), st.integers(), max_size=4))
def test_fingerprints_differ_with_the_settings(a: dict[str, int], b: dict[str, int]) -> None:
    same = fingerprint(a, modules=("grounding.colour",)) == fingerprint(b, modules=("grounding.colour",))
    assert same == (a == b)
