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


def dylan_what(category: str, deixis: str = "this") -> object:
    """DyLan's parse of "what <category> is this?" (2016 attribute-learning grammar)."""
    from ttr.types import CN, Const, E, Path, Singleton

    return rt(("x5", Singleton(E, Const(deixis))), ("pred1", CN),
              ("head", Singleton(E, Path.of("x5"))), ("p6", ptype(category, "pred1")),
              ("p5", ptype("class", "pred1")), ("p15", ptype("question", "pred1")),
              ("p9", ptype("subj", "pred1", "x5")))


# lexicon/english's literal parses (ds_grammar is not imported by grounding's tests)
EN = {
    "what color is this ?": "[p5==question(x1) : t|x1 : e|pred1==color(x1) : cn|p1==attr(pred1) : t|x2==this : e|e1==eq : es|head==e1 : es|p2==pres(e1) : t|p3==subj(e1, x2) : t|p4==obj(e1, x1) : t]",
    "what shape is this ?": "[p5==question(x1) : t|x1 : e|pred1==shape(x1) : cn|p1==attr(pred1) : t|x2==this : e|e1==eq : es|head==e1 : es|p2==pres(e1) : t|p3==subj(e1, x2) : t|p4==obj(e1, x1) : t]",
    "what colour is this object ?": "[p7==question(x1) : t|x1 : e|pred1==color(x1) : cn|p1==attr(pred1) : t|x2 : e|p5==def(x2) : t|p6==here(x2) : t|e1==eq : es|head==e1 : es|p2==pres(e1) : t|p3==subj(e1, x2) : t|p4==obj(e1, x1) : t]",
    "is this red ?": "[p5==question(e1) : t|x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]",
    "is this blue ?": "[p5==question(e1) : t|x2==blue : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]",
    "is this a square ?": "[p5==question(e1) : t|x2 : e|pred1==square(x2) : cn|p4==shape(pred1) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]",
    "is this a red square ?": "[p7==question(e1) : t|x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p4==red(x2) : t|p5==color(p4) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]",
    "is this not red ?": "[p6==question(e1) : t|x2==red : e|p5==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t|p4==neg(e1) : t]",
    "this is a red square .": "[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p4==red(x2) : t|p5==color(p4) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]",
    "this is red .": "[x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]",
    "this is not red .": "[x2==red : e|p5==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t|p4==neg(e1) : t]",
    "this square is red .": "[x2==red : e|p7==color(x2) : t|x1 : e|pred1==square(x1) : cn|p3==shape(pred1) : t|p1==def(x1) : t|p2==here(x1) : t|e1==eq : es|head==e1 : es|p4==pres(e1) : t|p5==subj(e1, x1) : t|p6==obj(e1, x2) : t]",
}


def en(utterance: str) -> object:
    from ttr import parse

    return parse(EN[utterance])


def en(utterance: str) -> object:
    """The record type ``lexicon/english`` gives ``utterance`` (one of :data:`EN`)."""
    from ttr import parse

    return parse(EN[utterance])
