"""The visual dictionary: k-means centres of dense SIFT descriptors, and quantisation.

Built with scikit-learn's ``MiniBatchKMeans`` from descriptors of a separate image set
(the paper's dictionary is "pre-defined with a handmade image set"). A bag of visual words
is the histogram of nearest centres, as counts.

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> desc = np.concatenate([rng.normal(0, .1, (50, 4)), rng.normal(5, .1, (50, 4))]).astype(np.float32)
>>> d = build_dictionary(desc, n_words=2, seed=0)
>>> d.centres.shape
(2, 4)
>>> bag = d.bag(desc[:3]); int(bag.sum()), int(bag.max())
(3, 3)
"""

from __future__ import annotations

import attrs
import numpy as np
from sklearn.cluster import MiniBatchKMeans
from threadpoolctl import threadpool_limits

from grounding.errors import GroundingError

__all__ = ["Dictionary", "build_dictionary"]


@attrs.frozen(eq=False)
class Dictionary:
    """``n_words`` centres (float32, one per row) with their squared norms precomputed."""

    centres: np.ndarray
    _half_sq: np.ndarray = attrs.field(init=False, repr=False)

    def __attrs_post_init__(self) -> None:
        c = np.ascontiguousarray(self.centres, dtype=np.float32)
        object.__setattr__(self, "centres", c)
        object.__setattr__(self, "_half_sq", 0.5 * (c * c).sum(1))

    @property
    def n_words(self) -> int:
        return int(self.centres.shape[0])

    def assign(self, desc: np.ndarray) -> np.ndarray:
        """Index of the nearest centre for each descriptor row."""
        if len(desc) == 0:
            return np.zeros(0, np.int64)
        # argmin |d - c|^2 = argmax (d . c - |c|^2 / 2)
        return np.argmax(desc @ self.centres.T - self._half_sq, axis=1)

    def bag(self, desc: np.ndarray) -> np.ndarray:
        """Word counts (float32, length ``n_words``)."""
        return np.bincount(self.assign(desc), minlength=self.n_words).astype(np.float32)


def build_dictionary(descriptors: np.ndarray, n_words: int, seed: int = 0) -> Dictionary:
    """k-means (MiniBatchKMeans, seeded) over ``descriptors`` into ``n_words`` centres."""
    if len(descriptors) < n_words:
        raise GroundingError(
            f"{len(descriptors)} descriptors cannot make a {n_words}-word dictionary; "
            "use more dictionary images or fewer words"
        )
    km = MiniBatchKMeans(
        n_clusters=n_words,
        random_state=seed,
        batch_size=max(2048, 2 * n_words),
        n_init=1,
        max_iter=50,
        max_no_improvement=10,
        init_size=min(len(descriptors), 3 * n_words + 1000),
    )
    # One BLAS/OpenMP thread: k-means' many small steps lose more to thread hand-offs than
    # they gain (measured on this 2-core machine: 12 s with 1 thread, 30 s with 2 under load).
    with threadpool_limits(1):
        km.fit(np.asarray(descriptors, dtype=np.float32))
    return Dictionary(km.cluster_centers_.astype(np.float32))
