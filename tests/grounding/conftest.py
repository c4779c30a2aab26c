"""Small, fast fixtures for the grounding tests: 64 px images, a 32-word dictionary, a
temporary cache folder (never the user's)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grounding.features import FeatureExtractor, FeatureSettings
from grounding.render import render_dataset

SMALL = FeatureSettings(
    canon=48, n_words=32, dictionary_images=18, dictionary_image_size=64,
    max_dictionary_descriptors=5000,
)


@pytest.fixture(autouse=True)
def _no_user_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Nothing a test does may write to the real cache."""
    monkeypatch.setenv("DSTTR_CACHE", str(tmp_path / "default-cache"))


@pytest.fixture(scope="session")
def small_set(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """36 rendered images (64 px) with labels.csv; read-only for the tests."""
    folder = tmp_path_factory.mktemp("small_set")
    render_dataset(folder, n=36, seed=3, size=64)
    return folder


@pytest.fixture(scope="session")
def small_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="session")
def extractor(small_cache: Path) -> FeatureExtractor:
    return FeatureExtractor(SMALL, cache_dir=small_cache, n_jobs=1)


def toy_blobs(n: int, dim: int = 8, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Two separable Gaussian blobs: rows of X and boolean labels."""
    rng = np.random.default_rng(seed)
    y = rng.random(n) < 0.5
    centre = np.where(y[:, None], 1.0, -1.0) * np.ones(dim) / np.sqrt(dim)
    return centre + rng.normal(0, 0.15, (n, dim)), y


# Record types are built with ttr's constructors rather than ttr.parse, so these tests
# depend on the type classes only.
def manifest(obj: str) -> object:
    from ttr.types import Const, E, Singleton

    return Singleton(E, Const(obj))


def concept(name: str) -> object:
    from ttr.types import CN, Const, Singleton

    return Singleton(CN, Const(name))


def ptype(pred: str, *labels: str) -> object:
    from ttr.types import Path, PType

    return PType(pred, tuple(Path.of(label) for label in labels))


def rt(*pairs: tuple[str, object]) -> object:
    from ttr.types import RecordType

    return RecordType.of(*pairs)  # type: ignore[arg-type]
