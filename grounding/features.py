"""The 1280-dimensional visual feature: colour histogram stacked on a bag of visual words.

For each image: segment the object (:mod:`grounding.segment`), take the 256-bin HSV
histogram inside its box (:mod:`grounding.colour`) and the 1024-word bag of dense SIFT
words (:mod:`grounding.sift`, :mod:`grounding.dictionary`), and stack them.

**Normalisation** (``FeatureSettings.normalisation``, default ``"sqrt-l2"``): each block
separately is square-rooted (Hellinger map: a histogram's big bins stop dominating) and
scaled to unit L2 norm, so the colour and shape blocks weigh the same. ``"none"`` stacks
the raw histogram (sums to 1) and raw word counts (sum to the number of descriptors, a few
hundred): the counts swamp the colour block. Measured on the built-in set (500 train, 100
test, one pass): sqrt-l2 gives colour 0.90 / shape 0.85, plain l2 0.82 / 0.85, none 0.15
(chance) / 0.93 - so here it is *colour* that stays at chance without normalisation, not
shape; ``tests/grounding/test_features.py`` checks that on a small set.

**Cache**: raw (unnormalised) vectors are stored as ``.npy`` files under
``<cache>/features/<settings key>/<sha1 of the image file>.npy`` and the dictionary under
``<cache>/dictionary/<key>.npz``; the key hashes every setting that changes the raw
vector (and the renderer version for the dictionary set), so a second run over the same
files computes nothing. Missing vectors are extracted in parallel with joblib.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Literal

import attrs
import cv2
import numpy as np
from joblib import Parallel, delayed
from threadpoolctl import threadpool_limits

from grounding.colour import COLOUR_DIM, hsv_histogram
from grounding.dataset import default_cache_dir, read_image
from grounding.dictionary import Dictionary, build_dictionary
from grounding.errors import GroundingError
from grounding.segment import bounding_box
from grounding.sift import dense_sift

__all__ = ["DEFAULT_SETTINGS", "ExtractionStats", "FeatureExtractor", "FeatureSettings", "normalise", "raw_features"]

Normalisation = Literal["sqrt-l2", "l2", "none"]


@attrs.frozen
class FeatureSettings:
    """Everything that determines a feature vector. Defaults follow the paper."""

    canon: int = 64  # side of the square object crop SIFT runs on, px
    step: int = 4  # dense grid step, px (paper: 4)
    sift_size: float = 6.0  # OpenCV keypoint size (descriptor window about 6x this)
    flat_threshold: float = 4.0  # drop descriptors whose window is flatter than this
    n_words: int = 1024  # visual dictionary size (paper: 1024)
    dictionary_images: int = 200  # size of the separate dictionary image set
    dictionary_image_size: int = 128
    dictionary_seed: int = 0
    max_dictionary_descriptors: int = 120_000
    normalisation: Normalisation = "sqrt-l2"

    @property
    def dim(self) -> int:
        return COLOUR_DIM + self.n_words

    def dictionary_key(self) -> str:
        from grounding.render import RENDER_VERSION

        d = attrs.asdict(self)
        d.pop("normalisation")
        d["render_version"] = RENDER_VERSION
        return hashlib.sha1(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]

    def feature_key(self) -> str:
        """The raw vector depends on all settings but the normalisation."""
        return self.dictionary_key()


DEFAULT_SETTINGS = FeatureSettings()
"""The settings a :class:`FeatureExtractor` uses when given none (the paper's)."""


@attrs.define
class ExtractionStats:
    """Counters of the last calls (for tests and benchmarks)."""

    computed: int = 0
    cached: int = 0
    dictionary_built: bool = False
    dictionary_seconds: float = 0.0
    feature_seconds: float = 0.0


def raw_features(img: np.ndarray, settings: FeatureSettings, dictionary: Dictionary) -> np.ndarray:
    """Unnormalised vector: HSV histogram (sums to 1) then word counts, float32."""
    box = bounding_box(img)
    colour = hsv_histogram(box.crop(img))
    desc = dense_sift(
        img, box, canon=settings.canon, step=settings.step, size=settings.sift_size,
        flat_threshold=settings.flat_threshold,
    )
    return np.concatenate([colour, dictionary.bag(desc)]).astype(np.float32)


def normalise(raw: np.ndarray, normalisation: Normalisation = "sqrt-l2") -> np.ndarray:
    """Normalise the colour block and the word block of raw vectors (rows) separately.

    >>> import numpy as np
    >>> x = normalise(np.array([[1, 3] + [0] * 254 + [4, 0, 5]], np.float32))
    >>> [round(float(np.linalg.norm(b)), 6) for b in (x[0, :256], x[0, 256:])]
    [1.0, 1.0]
    """
    x = np.atleast_2d(np.asarray(raw, dtype=np.float32))
    if normalisation == "none":
        return x.copy()
    out = np.empty_like(x)
    for sl in (slice(0, COLOUR_DIM), slice(COLOUR_DIM, None)):
        b = np.sqrt(np.maximum(x[:, sl], 0)) if normalisation == "sqrt-l2" else x[:, sl]
        n = np.linalg.norm(b, axis=1, keepdims=True)
        out[:, sl] = b / np.where(n > 0, n, 1)
    return out


def _descriptors_of(imgs: Sequence[np.ndarray], settings: FeatureSettings) -> list[np.ndarray]:
    cv2.setNumThreads(1)
    return [
        dense_sift(i, canon=settings.canon, step=settings.step, size=settings.sift_size,
                   flat_threshold=settings.flat_threshold)
        for i in imgs
    ]


def _render_and_describe(indices: Sequence[int], settings: FeatureSettings) -> list[np.ndarray]:
    from grounding.render import COLOURS, DICTIONARY_SEED_OFFSET, SHAPES, render_object

    combos = [(c, s) for c in COLOURS for s in SHAPES]
    imgs = [
        render_object(*combos[i % len(combos)], [settings.dictionary_seed + DICTIONARY_SEED_OFFSET, i],
                      settings.dictionary_image_size)
        for i in indices
    ]
    return _descriptors_of(imgs, settings)


def _raw_from_paths(paths: Sequence[str], settings: FeatureSettings, centres: np.ndarray) -> list[np.ndarray]:
    cv2.setNumThreads(1)
    d = Dictionary(centres)
    return [raw_features(read_image(p), settings, d) for p in paths]


def _chunks(items: Sequence[object], n: int) -> list[list[object]]:
    """``n`` contiguous chunks (so results concatenate back in the original order)."""
    n = max(1, min(n, len(items)))
    bounds = np.linspace(0, len(items), n + 1).round().astype(int)
    return [list(items[a:b]) for a, b in itertools.pairwise(bounds) if b > a]


class FeatureExtractor:
    """Extracts (or loads cached) feature vectors for image files.

    A service object, not a value: it owns a cache directory and counts its work in
    :attr:`stats`. Work is spread over ``n_jobs`` workers (``-1``: one per core) with
    joblib; the default ``"threading"`` backend suffices because OpenCV and NumPy release
    the GIL, and it starts instantly (``"loky"`` processes cost seconds to spawn).
    """

    def __init__(
        self,
        settings: FeatureSettings | None = None,
        cache_dir: Path | str | None = None,
        n_jobs: int = -1,
        backend: str = "threading",
    ) -> None:
        self.settings = settings or DEFAULT_SETTINGS
        self.backend = backend
        self.cache_dir = Path(cache_dir) if cache_dir is not None else default_cache_dir()
        self.n_jobs = n_jobs
        self.stats = ExtractionStats()
        self._dictionary: Dictionary | None = None

    def _workers(self) -> int:
        import os

        return (os.cpu_count() or 1) if self.n_jobs < 0 else max(1, self.n_jobs)

    # ----------------------------------------------------------------- dictionary
    def dictionary(self) -> Dictionary:
        """The visual dictionary, loaded from the cache or built from the dictionary set."""
        if self._dictionary is not None:
            return self._dictionary
        s = self.settings
        path = self.cache_dir / "dictionary" / f"{s.dictionary_key()}.npz"
        if path.is_file():
            with np.load(path) as z:
                self._dictionary = Dictionary(z["centres"])
            return self._dictionary
        t0 = time.perf_counter()
        chunks = _chunks(list(range(s.dictionary_images)), self._workers())
        with threadpool_limits(1):
            if len(chunks) > 1 and self._workers() > 1:
                results = Parallel(n_jobs=self._workers(), backend=self.backend)(
                    delayed(_render_and_describe)(c, s) for c in chunks
                )
            else:
                results = [_render_and_describe(c, s) for c in chunks]
        desc = np.concatenate([d for r in results for d in r if len(d)], axis=0)
        rng = np.random.default_rng(s.dictionary_seed)
        if len(desc) > s.max_dictionary_descriptors:
            desc = desc[rng.choice(len(desc), s.max_dictionary_descriptors, replace=False)]
        self._dictionary = build_dictionary(desc, s.n_words, seed=s.dictionary_seed)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, centres=self._dictionary.centres)
        tmp.replace(path)
        self.stats.dictionary_built = True
        self.stats.dictionary_seconds = time.perf_counter() - t0
        return self._dictionary

    # ------------------------------------------------------------------- features
    def raw(self, paths: Sequence[Path | str]) -> np.ndarray:
        """Raw vectors (rows, float32) of ``paths``, computing only those not cached."""
        t0 = time.perf_counter()
        s = self.settings
        folder = self.cache_dir / "features" / s.feature_key()
        keys = []
        for p in paths:
            try:
                keys.append(hashlib.sha1(Path(p).read_bytes()).hexdigest())
            except OSError as exc:
                raise GroundingError(f"{p}: cannot be read ({exc.strerror or exc})") from None
        out = np.zeros((len(paths), s.dim), np.float32)
        todo: list[int] = []
        for i, k in enumerate(keys):
            f = folder / f"{k}.npy"
            if f.is_file():
                try:
                    v = np.load(f)
                except (OSError, ValueError):
                    todo.append(i)
                    continue
                if v.shape == (s.dim,):
                    out[i] = v
                    continue
            todo.append(i)
        self.stats.cached = len(paths) - len(todo)
        self.stats.computed = len(todo)
        if todo:
            centres = self.dictionary().centres
            order = sorted(set(todo), key=lambda i: keys[i])
            uniq: dict[str, int] = {}
            for i in order:
                uniq.setdefault(keys[i], i)
            first = list(uniq.values())
            chunks = _chunks([str(paths[i]) for i in first], self._workers() * 2)
            # One BLAS thread per worker: the word assignment is many small products, and
            # BLAS threads competing with the workers made extraction 2.5x slower.
            with threadpool_limits(1):
                if len(chunks) > 1 and self._workers() > 1:
                    results = Parallel(n_jobs=self._workers(), backend=self.backend)(
                        delayed(_raw_from_paths)(c, s, centres) for c in chunks
                    )
                else:
                    results = [_raw_from_paths(c, s, centres) for c in chunks]
            by_path = {p: v for c, r in zip(chunks, results, strict=True) for p, v in zip(c, r, strict=True)}
            folder.mkdir(parents=True, exist_ok=True)
            for i in first:
                v = by_path[str(paths[i])]
                tmp = folder / f"{keys[i]}.tmp.npy"
                np.save(tmp, v)
                tmp.replace(folder / f"{keys[i]}.npy")
            for i in todo:
                out[i] = by_path[str(paths[uniq[keys[i]]])]
        self.stats.feature_seconds = time.perf_counter() - t0
        return out

    def features(self, paths: Sequence[Path | str]) -> np.ndarray:
        """Normalised vectors (rows, float32, ``settings.dim`` columns) of ``paths``."""
        return normalise(self.raw(paths), self.settings.normalisation)

    def image_features(self, img: np.ndarray) -> np.ndarray:
        """The normalised vector of one in-memory BGR image (not cached)."""
        d = self.dictionary()
        with threadpool_limits(1):
            raw = raw_features(img, self.settings, d)
        return normalise(raw, self.settings.normalisation)[0]
