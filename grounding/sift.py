"""Dense SIFT descriptors on a grid, PHOW-like, with 2 x 2 spatial bins.

The object's box is cut out as a square around its centre (side 1.2 x the longer box side,
border replicated), resized to ``canon`` px and converted to grey. Keypoints lie on a grid
with a ``step``-pixel step; OpenCV's ``SIFT.compute`` gives its usual 4 x 4 x 8 descriptor
at each, which is pooled into **2 x 2 spatial bins x 8 orientations = 32 dimensions** (each
bin sums a 2 x 2 group of OpenCV's cells), L2-normalised, clipped at 0.2 and renormalised
as in Lowe's SIFT. Descriptors on flat background (mean gradient magnitude in the window
below ``flat_threshold`` grey levels per pixel) are dropped, as PHOW drops low-contrast ones.

>>> import numpy as np
>>> flat = np.full((64, 64, 3), 200, np.uint8)
>>> dense_sift(flat).shape
(0, 32)
>>> img = flat.copy(); img[16:48, 16:48] = 30
>>> d = dense_sift(img); d.shape[1], d.dtype.name, bool(np.allclose(np.linalg.norm(d, axis=1), 1, atol=1e-5))
(32, 'float32', True)
"""

from __future__ import annotations

import threading

import cv2
import numpy as np

from grounding.segment import Box, bounding_box

__all__ = ["DESCRIPTOR_DIM", "dense_sift", "square_crop"]

DESCRIPTOR_DIM = 32

_LOCAL = threading.local()


def _sift() -> cv2.SIFT:
    """One SIFT extractor per thread (extraction may run in a thread pool)."""
    sift = getattr(_LOCAL, "sift", None)
    if sift is None:
        sift = _LOCAL.sift = cv2.SIFT_create()
    return sift


def square_crop(img: np.ndarray, box: Box, canon: int, margin: float = 1.2) -> np.ndarray:
    """A ``canon`` x ``canon`` square around ``box`` (side ``margin`` x its longer side)."""
    cx, cy = (box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2
    half = max(box.width, box.height) * margin / 2
    scale = canon / (2 * half)
    m = np.float32([[scale, 0, canon / 2 - cx * scale], [0, scale, canon / 2 - cy * scale]])
    return cv2.warpAffine(img, m, (canon, canon), flags=cv2.INTER_AREA, borderMode=cv2.BORDER_REPLICATE)


def dense_sift(
    img: np.ndarray,
    box: Box | None = None,
    *,
    canon: int = 64,
    step: int = 4,
    size: float = 6.0,
    flat_threshold: float = 4.0,
) -> np.ndarray:
    """32-d dense SIFT descriptors (float32, rows L2-normalised) of the object in ``img``."""
    if box is None:
        box = bounding_box(img)
    grey = cv2.cvtColor(square_crop(img, box, canon), cv2.COLOR_BGR2GRAY)
    grid = np.arange(step, canon - step + 1, step, dtype=np.float32)
    pts = [(float(x), float(y)) for y in grid for x in grid]
    # Flatness: mean gradient magnitude over the descriptor's window.
    gx = cv2.Sobel(grey, cv2.CV_32F, 1, 0, ksize=3) / 8
    gy = cv2.Sobel(grey, cv2.CV_32F, 0, 1, ksize=3) / 8
    win = max(3, round(size * 3) | 1)
    energy = cv2.blur(cv2.magnitude(gx, gy), (win, win))
    pts = [p for p in pts if energy[int(p[1]), int(p[0])] >= flat_threshold]
    if not pts:
        return np.zeros((0, DESCRIPTOR_DIM), np.float32)
    kps = [cv2.KeyPoint(x, y, size, 0.0) for x, y in pts]
    _, desc = _sift().compute(grey, kps)
    if desc is None or len(desc) == 0:
        return np.zeros((0, DESCRIPTOR_DIM), np.float32)
    pooled = desc.reshape(-1, 2, 2, 2, 2, 8).sum(axis=(2, 4)).reshape(-1, DESCRIPTOR_DIM)
    pooled = pooled.astype(np.float32)
    norm = np.linalg.norm(pooled, axis=1, keepdims=True)
    keep = norm[:, 0] > 0
    pooled = pooled[keep] / norm[keep]
    pooled = np.minimum(pooled, 0.2)
    return (pooled / np.linalg.norm(pooled, axis=1, keepdims=True)).astype(np.float32)
