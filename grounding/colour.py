"""The colour feature: a 16 x 4 x 4 HSV histogram of the pixels inside the bounding box.

OpenCV's 8-bit hue runs 0-179 (degrees halved). Red sits on both ends of that range, so
the hue bins are shifted by half a bin: bin 0 is centred on hue 0 and holds hues 175-179
*and* 0-5, so a red object does not split across the first and last bins. Saturation and
value take 4 equal bins each. The histogram is a distribution: it sums to 1.

>>> import numpy as np
>>> h = hsv_histogram(np.full((8, 8, 3), (0, 0, 255), np.uint8))
>>> h.shape, float(h.sum()), int(h.argmax())
((256,), 1.0, 15)
>>> hue_bin(np.array([179, 0, 5, 6]))
array([0, 0, 0, 1])
"""

from __future__ import annotations

import cv2
import numpy as np

__all__ = ["COLOUR_DIM", "H_BINS", "S_BINS", "V_BINS", "hsv_histogram", "hue_bin"]

H_BINS, S_BINS, V_BINS = 16, 4, 4
COLOUR_DIM = H_BINS * S_BINS * V_BINS
_HUE_RANGE = 180.0  # OpenCV 8-bit hue


def hue_bin(hue: np.ndarray) -> np.ndarray:
    """OpenCV hue (0-179) to one of 16 bins, bin 0 centred on red (wrap-around)."""
    width = _HUE_RANGE / H_BINS
    shifted = (hue.astype(np.float32) + width / 2) % _HUE_RANGE
    return np.minimum((shifted / width).astype(np.int64), H_BINS - 1)


def hsv_histogram(bgr: np.ndarray) -> np.ndarray:
    """Normalised 256-bin HSV histogram (float32, sums to 1) of a BGR ``uint8`` patch.

    Bin index is ``(h * 4 + s) * 4 + v``.
    """
    hsv = cv2.cvtColor(bgr, cv2.COLOR_BGR2HSV).reshape(-1, 3)
    h = hue_bin(hsv[:, 0])
    s = np.minimum(hsv[:, 1].astype(np.int64) * S_BINS // 256, S_BINS - 1)
    v = np.minimum(hsv[:, 2].astype(np.int64) * V_BINS // 256, V_BINS - 1)
    idx = (h * S_BINS + s) * V_BINS + v
    hist = np.bincount(idx, minlength=COLOUR_DIM).astype(np.float32)
    return hist / max(float(hist.sum()), 1.0)
