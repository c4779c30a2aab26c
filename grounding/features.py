"""The 1280-dimensional visual feature: colour histogram stacked on a bag of visual words.

For each image: segment the object (:mod:`grounding.segment`), take the 256-bin HSV
histogram inside its box (:mod:`grounding.colour`) and the 1024-word bag of dense SIFT
words (:mod:`grounding.sift`, :mod:`grounding.dictionary`), and stack them.

**Normalisation** (``FeatureSettings.normalisation``, default ``"sqrt-l2"``): each block
separately is square-rooted (Hellinger map: a histogram's big bins stop dominating) and
scaled to unit L2 norm, so the colour and shape blocks weigh the same. ``"none"`` stacks
the raw histogram (sums to 1) and raw word counts (sum to the number of descriptors, a few
hundred): the counts swamp the colour block, and colour stays at chance
(``bench/features.py`` prints the ablation; ``tests/grounding/test_features.py`` checks it
on a small set).

**Cache**: raw (unnormalised) vectors are stored one per image as
``<cache>/features/<fingerprint>/<sha256 of the image file>.npz`` and the dictionary as
``<cache>/dictionary/<fingerprint>.npz`` (:mod:`grounding.cache`: no pickle, a checksum
over the arrays and their record). The fingerprints (:mod:`grounding.fingerprint`) cover
every setting that changes the raw vector, the source of the modules that compute it
(this one, segmentation, colour, SIFT, the dictionary, image reading, and the renderer for
the dictionary's images) and the library versions, so an edit to any of them is a cache
miss; an entry recorded for another fingerprint or image, or damaged (zero-length,
truncated, altered), is computed again and overwritten (``ExtractionStats.damaged`` counts
them), never used. A second run over the same files computes nothing. Missing vectors are
extracted in parallel with joblib.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import attrs
import cv2
import numpy as np
from joblib import Parallel, delayed
from threadpoolctl import threadpool_limits

from grounding.cache import load_entry, save_entry
from grounding.colour import COLOUR_DIM, hsv_histogram
from grounding.dataset import default_cache_dir
from grounding.dictionary import Dictionary, build_dictionary
from grounding.errors import ImageError
from grounding.fingerprint import checksum, fingerprint
from grounding.images import MAX_PIXELS, decode_image, read_bytes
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

    def dictionary_fingerprint(self) -> str:
        """The fingerprint of the visual dictionary these settings build."""
        d = attrs.asdict(self)
        d.pop("normalisation")
        return fingerprint(d, modules=_DICTIONARY_MODULES)

    def feature_fingerprint(self) -> str:
        """The fingerprint of a raw vector (all settings but the normalisation, the
        dictionary's fingerprint and the code)."""
        d = attrs.asdict(self)
        d.pop("normalisation")
        d["dictionary"] = self.dictionary_fingerprint()
        return fingerprint(d, modules=_FEATURE_MODULES)


_DICTIONARY_MODULES = (
    "grounding.features", "grounding.dictionary", "grounding.sift", "grounding.segment",
    "grounding.render",
)
_FEATURE_MODULES = (
    "grounding.features", "grounding.dictionary", "grounding.sift", "grounding.segment",
    "grounding.colour", "grounding.images",
)

DEFAULT_SETTINGS = FeatureSettings()
"""The settings a :class:`FeatureExtractor` uses when given none (the paper's)."""


@attrs.define
class ExtractionStats:
    """Counters of the last calls (for tests and benchmarks)."""

    computed: int = 0
    cached: int = 0
    damaged: int = 0
    """Cache entries found damaged or foreign (and computed again)."""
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


def _raw_from_paths(
    paths: Sequence[str], keys: Sequence[str], settings: FeatureSettings, centres: np.ndarray,
    max_pixels: int,
) -> list[np.ndarray]:
    """Raw vectors of the files, each checked to be the content hashed as its key."""
    cv2.setNumThreads(1)
    d = Dictionary(centres)
    out = []
    for p, key in zip(paths, keys, strict=True):
        data = read_bytes(p)
        if checksum(data) != key:
            raise ImageError(f"{p}: the file changed while features were being extracted")
        out.append(raw_features(decode_image(data, p, max_pixels), settings, d))
    return out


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
    the GIL, and it starts instantly (``"loky"`` processes cost seconds to spawn). Images
    over ``max_pixels`` are refused (:mod:`grounding.images`).
    """

    def __init__(
        self,
        settings: FeatureSettings | None = None,
        cache_dir: Path | str | None = None,
        n_jobs: int = -1,
        backend: str = "threading",
        max_pixels: int = MAX_PIXELS,
    ) -> None:
        self.settings = settings or DEFAULT_SETTINGS
        self.backend = backend
        self.cache_dir = Path(cache_dir) if cache_dir is not None else default_cache_dir()
        self.n_jobs = n_jobs
        self.max_pixels = max_pixels
        self.stats = ExtractionStats()
        self._dictionary: Dictionary | None = None

    def _workers(self) -> int:
        import os

        return (os.cpu_count() or 1) if self.n_jobs < 0 else max(1, self.n_jobs)

    def _parallel(self, fn: Any, chunks: Sequence[Any], *args: Any) -> list[Any]:
        # One BLAS thread per worker: the word assignment is many small products, and
        # BLAS threads competing with the workers made extraction 2.5x slower.
        with threadpool_limits(1):
            if len(chunks) > 1 and self._workers() > 1:
                return list(Parallel(n_jobs=self._workers(), backend=self.backend)(
                    delayed(fn)(c, *args) for c in chunks
                ))
            return [fn(c, *args) for c in chunks]

    # ----------------------------------------------------------------- dictionary
    def dictionary(self) -> Dictionary:
        """The visual dictionary, loaded from the cache or built from the dictionary set."""
        if self._dictionary is not None:
            return self._dictionary
        s = self.settings
        fp = s.dictionary_fingerprint()
        path = self.cache_dir / "dictionary" / f"{fp[:16]}.npz"
        record = {"fingerprint": fp, "what": "dictionary"}
        stored = load_entry(path, record) if path.exists() else None
        if stored is not None and stored["centres"].shape[0] == s.n_words:
            self._dictionary = Dictionary(stored["centres"])
            return self._dictionary
        self.stats.damaged += path.exists()
        t0 = time.perf_counter()
        chunks = _chunks(list(range(s.dictionary_images)), self._workers())
        results = self._parallel(_render_and_describe, chunks, s)
        desc = np.concatenate([d for r in results for d in r if len(d)], axis=0)
        rng = np.random.default_rng(s.dictionary_seed)
        if len(desc) > s.max_dictionary_descriptors:
            desc = desc[rng.choice(len(desc), s.max_dictionary_descriptors, replace=False)]
        self._dictionary = build_dictionary(desc, s.n_words, seed=s.dictionary_seed)
        save_entry(path, {"centres": self._dictionary.centres}, record)
        self.stats.dictionary_built = True
        self.stats.dictionary_seconds = time.perf_counter() - t0
        return self._dictionary

    # ------------------------------------------------------------------- features
    def _cached(self, folder: Path, fp: str, key: str) -> np.ndarray | None:
        """The cached raw vector of the image with content hash ``key``, if intact."""
        f = folder / f"{key}.npz"
        if not f.exists():
            return None
        stored = load_entry(f, {"fingerprint": fp, "image": key})
        v = None if stored is None else stored.get("vector")
        if v is None or v.shape != (self.settings.dim,) or v.dtype != np.float32:
            self.stats.damaged += 1
            return None
        return v

    def raw(self, paths: Sequence[Path | str]) -> np.ndarray:
        """Raw vectors (rows, float32) of ``paths``, computing only those not cached."""
        t0 = time.perf_counter()
        s = self.settings
        fp = s.feature_fingerprint()
        folder = self.cache_dir / "features" / fp[:16]
        keys = [checksum(read_bytes(p)) for p in paths]
        out = np.zeros((len(paths), s.dim), np.float32)
        self.stats.damaged = 0
        todo: list[int] = []
        for i, k in enumerate(keys):
            v = self._cached(folder, fp, k)
            if v is None:
                todo.append(i)
            else:
                out[i] = v
        self.stats.cached = len(paths) - len(todo)
        self.stats.computed = len(todo)
        if todo:
            first = list({keys[i]: i for i in sorted(todo, key=lambda i: keys[i])}.values())
            centres = self.dictionary().centres
            chunks = _chunks([(str(paths[i]), keys[i]) for i in first], self._workers() * 2)
            results = self._parallel(self._extract, chunks, centres)
            by_key = {k: v for c, r in zip(chunks, results, strict=True)
                      for (_, k), v in zip(c, r, strict=True)}
            for k, v in by_key.items():
                save_entry(folder / f"{k}.npz", {"vector": v}, {"fingerprint": fp, "image": k})
            for i in todo:
                out[i] = by_key[keys[i]]
        self.stats.feature_seconds = time.perf_counter() - t0
        return out

    def _extract(self, chunk: Sequence[tuple[str, str]], centres: np.ndarray) -> list[np.ndarray]:
        return _raw_from_paths([p for p, _ in chunk], [k for _, k in chunk], self.settings,
                               centres, self.max_pixels)

    def features(self, paths: Sequence[Path | str]) -> np.ndarray:
        """Normalised vectors (rows, float32, ``settings.dim`` columns) of ``paths``."""
        return normalise(self.raw(paths), self.settings.normalisation)

    def image_features(self, img: np.ndarray) -> np.ndarray:
        """The normalised vector of one in-memory BGR image (not cached)."""
        d = self.dictionary()
        with threadpool_limits(1):
            raw = raw_features(img, self.settings, d)
        return normalise(raw, self.settings.normalisation)[0]
