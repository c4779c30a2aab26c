"""Segment the single object from its off-white background: a bounding box.

The background is modelled as a plane per colour channel fitted to the image border (so a
lighting gradient across the table is not mistaken for the object). A pixel belongs to the
object when it differs from that plane by more than an Otsu threshold, or is clearly
saturated; the largest connected blob after a morphological clean-up gives the box.
Soft shadows are grey and only slightly darker, so they mostly stay outside.

>>> import numpy as np
>>> img = np.full((40, 40, 3), 230, np.uint8)
>>> img[10:20, 5:30] = (40, 40, 200)
>>> bounding_box(img)
Box(x0=5, y0=10, x1=30, y1=20)
"""

from __future__ import annotations

import attrs
import cv2
import numpy as np

__all__ = ["Box", "bounding_box", "object_mask"]


@attrs.frozen
class Box:
    """A half-open pixel box ``[x0, x1) x [y0, y1)``."""

    x0: int
    y0: int
    x1: int
    y1: int

    @property
    def width(self) -> int:
        return self.x1 - self.x0

    @property
    def height(self) -> int:
        return self.y1 - self.y0

    def crop(self, img: np.ndarray) -> np.ndarray:
        return img[self.y0 : self.y1, self.x0 : self.x1]


def _background_plane(img: np.ndarray, border: int) -> np.ndarray:
    h, w = img.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w]
    edge = np.zeros((h, w), bool)
    edge[:border], edge[-border:], edge[:, :border], edge[:, -border:] = True, True, True, True
    a = np.stack([xx[edge], yy[edge], np.ones(edge.sum())], 1).astype(np.float64)
    vals = img[edge].astype(np.float64)
    # Robust-ish: fit, drop the worst quarter (an object touching the border), refit.
    coef, *_ = np.linalg.lstsq(a, vals, rcond=None)
    res = np.abs(vals - a @ coef).sum(1)
    keep = res <= np.quantile(res, 0.75)
    coef, *_ = np.linalg.lstsq(a[keep], vals[keep], rcond=None)
    full = np.stack([xx.ravel(), yy.ravel(), np.ones(h * w)], 1) @ coef
    return full.reshape(h, w, 3)


def object_mask(img: np.ndarray) -> np.ndarray:
    """A boolean mask of the object's pixels (largest blob differing from the background)."""
    h, w = img.shape[:2]
    smooth = cv2.GaussianBlur(img, (5, 5), 0).astype(np.float32)
    bg = _background_plane(smooth, max(2, min(h, w) // 25))
    diff = np.abs(smooth - bg).max(axis=2)
    sat = cv2.cvtColor(smooth.astype(np.uint8), cv2.COLOR_BGR2HSV)[..., 1].astype(np.float32)
    score = np.clip(np.maximum(diff, sat - 60), 0, 255).astype(np.uint8)
    thr, _ = cv2.threshold(score, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    binary = (score > max(thr, 25)).astype(np.uint8)
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
    binary = cv2.morphologyEx(binary, cv2.MORPH_OPEN, k)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(binary, connectivity=8)
    if n <= 1:
        return np.ones((h, w), bool)
    biggest = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    return labels == biggest


def bounding_box(img: np.ndarray) -> Box:
    """The object's bounding box; the whole image when nothing stands out."""
    mask = object_mask(img)
    ys, xs = np.nonzero(mask)
    return Box(int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1)
