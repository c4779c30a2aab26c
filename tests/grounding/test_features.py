"""The stacked feature: shape, block normalisation, the on-disk cache."""

from __future__ import annotations

import json
from pathlib import Path

import attrs
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from grounding.colour import COLOUR_DIM
from grounding.dataset import load_dataset
from grounding.features import FeatureExtractor, normalise
from grounding.render import render_object
from tests.grounding.conftest import SMALL


def test_vectors_have_colour_then_word_blocks(extractor: FeatureExtractor, small_set: Path) -> None:
    ds = load_dataset(small_set)
    raw = extractor.raw(ds.paths)
    assert raw.shape == (len(ds), COLOUR_DIM + SMALL.n_words)
    assert np.allclose(raw[:, :COLOUR_DIM].sum(1), 1.0, atol=1e-4)  # histogram
    counts = raw[:, COLOUR_DIM:]
    assert (counts == np.round(counts)).all() and (counts.sum(1) > 0).all()  # word counts
    x = extractor.features(ds.paths)
    assert np.allclose(np.linalg.norm(x[:, :COLOUR_DIM], axis=1), 1.0, atol=1e-5)
    assert np.allclose(np.linalg.norm(x[:, COLOUR_DIM:], axis=1), 1.0, atol=1e-5)


def test_the_paper_dimensions() -> None:
    from grounding.features import DEFAULT_SETTINGS

    assert DEFAULT_SETTINGS.dim == 1280 and DEFAULT_SETTINGS.n_words == 1024
    assert DEFAULT_SETTINGS.step == 4


def test_second_run_computes_nothing(small_set: Path, tmp_path: Path) -> None:
    ds = load_dataset(small_set)
    first = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)
    a = first.features(ds.paths[:10])
    assert first.stats.computed == 10 and first.stats.dictionary_built
    again = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)  # a new process, same cache
    b = again.features(ds.paths[:10])
    assert again.stats.computed == 0 and again.stats.cached == 10
    assert not again.stats.dictionary_built  # the dictionary is not even loaded
    assert np.array_equal(a, b)


def test_cache_is_keyed_by_content_not_name(small_set: Path, tmp_path: Path) -> None:
    ds = load_dataset(small_set)
    fx = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)
    fx.features(ds.paths[:2])
    copy = tmp_path / "renamed.jpg"
    copy.write_bytes(ds.paths[0].read_bytes())
    fx.features([copy])
    assert fx.stats.cached == 1 and fx.stats.computed == 0


def test_parallel_extraction_matches_serial(small_set: Path, tmp_path: Path) -> None:
    ds = load_dataset(small_set)
    import shutil

    serial = FeatureExtractor(SMALL, cache_dir=tmp_path / "a", n_jobs=1).raw(ds.paths[:6])
    (tmp_path / "b").mkdir()
    shutil.copytree(tmp_path / "a" / "dictionary", tmp_path / "b" / "dictionary")  # same words
    fx = FeatureExtractor(SMALL, cache_dir=tmp_path / "b", n_jobs=2)
    parallel = fx.raw(ds.paths[:6])
    assert fx.stats.computed == 6 and np.array_equal(serial, parallel)


def test_the_dictionary_does_not_depend_on_the_number_of_workers(tmp_path: Path) -> None:
    small = attrs.evolve(SMALL, dictionary_images=8, n_words=16)
    a = FeatureExtractor(small, cache_dir=tmp_path / "a", n_jobs=1).dictionary()
    b = FeatureExtractor(small, cache_dir=tmp_path / "b", n_jobs=2).dictionary()
    assert np.array_equal(a.centres, b.centres)


def test_in_memory_image_matches_the_file(extractor: FeatureExtractor, tmp_path: Path) -> None:
    import cv2

    img = render_object("green", "triangle", seed=[4, 4], size=64)
    path = tmp_path / "g.png"
    cv2.imwrite(str(path), img)
    assert np.allclose(extractor.image_features(img), extractor.features([path])[0], atol=1e-6)


@given(arrays(np.float32, (3, COLOUR_DIM + 5), elements=st.floats(0, 50, width=32)))
def test_normalisation_gives_unit_blocks_or_zero(raw: np.ndarray) -> None:
    x = normalise(raw)
    for sl in (slice(0, COLOUR_DIM), slice(COLOUR_DIM, None)):
        norms = np.linalg.norm(x[:, sl], axis=1)
        empty = np.abs(raw[:, sl]).sum(1) == 0
        assert np.allclose(norms[~empty], 1.0, atol=1e-4) and np.allclose(norms[empty], 0.0)
    assert (x >= 0).all()
    assert np.array_equal(normalise(raw, "none"), raw)


def test_normalisation_is_what_lets_colour_and_shape_be_learned_together(
    extractor: FeatureExtractor,
) -> None:
    """Measured, not assumed: raw word counts (hundreds per image) swamp the colour
    histogram (sums to 1), so without normalisation colour stays near chance; with
    sqrt-L2 per block both groups are learned."""
    from grounding.evaluate import supervised_accuracy
    from grounding.render import render_dataset

    folder = extractor.cache_dir / "norm_set"
    if not (folder / "labels.csv").is_file():
        render_dataset(folder, n=90, seed=8, size=64)
    ds = load_dataset(folder)
    raw = extractor.raw(ds.paths)
    train, test = list(range(60)), list(range(60, 90))
    scores = {
        n: supervised_accuracy(normalise(raw, n), ds.labels, ds.groups, train, test, epochs=4)
        for n in ("sqrt-l2", "none")
    }
    assert scores["none"]["colour"] < 0.35, scores  # chance is 1/6
    assert scores["sqrt-l2"]["colour"] > max(0.5, scores["none"]["colour"] + 0.25), scores
    assert scores["sqrt-l2"]["shape"] >= 0.45, scores  # chance is 1/3 (tiny 32-word dictionary)


# ---- the cache cannot lie -------------------------------------------------------------


def _entries(fx: FeatureExtractor) -> list[Path]:
    return sorted((fx.cache_dir / "features").rglob("*.npz"))


@pytest.mark.parametrize("damage", ["zero-length", "truncated", "zeroed features", "foreign"])
def test_a_damaged_cached_vector_is_computed_again(small_set: Path, tmp_path: Path,
                                                   damage: str) -> None:
    from grounding.cache import save_entry

    ds = load_dataset(small_set)
    fx = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)
    good = fx.raw(ds.paths[:3])
    victim = _entries(fx)[0]
    if damage == "zero-length":
        victim.write_bytes(b"")
    elif damage == "truncated":
        victim.write_bytes(victim.read_bytes()[:100])
    elif damage == "zeroed features":  # well-formed, a valid record, but not what it says
        with np.load(victim, allow_pickle=False) as z:
            record = json.loads(str(z["__record__"][()]))
        np.savez(victim, __record__=np.array(json.dumps(record, sort_keys=True)),
                 vector=np.zeros(SMALL.dim, np.float32))
    else:  # an intact entry computed for another image
        save_entry(victim, {"vector": np.zeros(SMALL.dim, np.float32)},
                   {"fingerprint": SMALL.feature_fingerprint(), "image": "0" * 64})
    again = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)
    assert np.array_equal(again.raw(ds.paths[:3]), good)
    assert again.stats.computed == 1 and again.stats.damaged == 1
    third = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)
    third.raw(ds.paths[:3])
    assert third.stats.computed == 0 and third.stats.damaged == 0  # the entry was rewritten


@pytest.mark.parametrize("damage", [b"", b"PK\x03\x04 truncated"])
def test_a_damaged_dictionary_is_built_again(tmp_path: Path, damage: bytes) -> None:
    small = attrs.evolve(SMALL, dictionary_images=8, n_words=16)
    first = FeatureExtractor(small, cache_dir=tmp_path, n_jobs=1).dictionary()
    (path,) = (tmp_path / "dictionary").glob("*.npz")
    path.write_bytes(damage)
    fx = FeatureExtractor(small, cache_dir=tmp_path, n_jobs=1)
    assert np.array_equal(fx.dictionary().centres, first.centres)
    assert fx.stats.dictionary_built and fx.stats.damaged == 1


def test_editing_a_module_that_computes_features_is_a_cache_miss(
    small_set: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from grounding import features

    probe = tmp_path / "feature_probe.py"
    probe.write_text("STEP = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(features, "_FEATURE_MODULES", (*features._FEATURE_MODULES, "feature_probe"))
    ds = load_dataset(small_set)
    FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1).raw(ds.paths[:2])
    same = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)
    same.raw(ds.paths[:2])
    assert same.stats.computed == 0
    probe.write_text("STEP = 2\n")
    edited = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1)
    edited.raw(ds.paths[:2])
    assert edited.stats.computed == 2


def test_the_cache_holds_no_pickle(extractor: FeatureExtractor, small_set: Path) -> None:
    extractor.raw(load_dataset(small_set).paths[:2])
    files = list(extractor.cache_dir.rglob("*.npz"))
    assert files and not list(extractor.cache_dir.rglob("*.pkl"))
    for f in files:
        with np.load(f, allow_pickle=False) as z:
            assert all(z[k].dtype != object for k in z.files)


def test_an_oversized_image_is_refused_with_the_file_named(tmp_path: Path) -> None:
    import cv2

    from grounding.errors import ImageError

    big = tmp_path / "big.png"
    cv2.imwrite(str(big), np.zeros((64, 64, 3), np.uint8))
    fx = FeatureExtractor(SMALL, cache_dir=tmp_path, n_jobs=1, max_pixels=1000)
    with pytest.raises(ImageError, match=r"big\.png: 64 x 64 pixels, over the limit of 1000"):
        fx.raw([big])
