"""The stacked feature: shape, block normalisation, the on-disk cache."""

from __future__ import annotations

from pathlib import Path

import attrs
import numpy as np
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
