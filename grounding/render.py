"""A deterministic renderer of photographed, handmade paper/felt objects.

The paper's 600 photos are not public, so this draws look-alikes with OpenCV: one object
(6 colours x 3 shapes) cut from paper or felt, lying on an off-white table, photographed
under uneven light. Each image comes from its own seeded generator, so
``render_object(c, s, seed)`` is the same image on every machine and in any order.

What makes it handmade and photographed (each drawn per image):

- shape: irregular cut edges (low-frequency wobble plus fine jitter), rounded corners,
  rotation, scale, aspect change, off-centre placement; triangles of varied proportions;
- material: paper or felt texture (fibre noise), a lighting gradient and vignette shared
  with the table, a soft highlight, a soft offset shadow;
- camera: white-balance cast, exposure, blur, sensor noise and JPEG artefacts;
- colour ambiguity: each colour's hue/saturation/value is drawn from a wide distribution
  whose tails meet the neighbours' (orange vs red, purple vs blue, dark shades vs black).

The spread is set so that fully supervised classifiers do well on held-out images but not
perfectly (``bench/features.py`` and ``dsttr grounding eval`` measure it; README lists the
figures): the shape group's difficulty is set in ``_SHAPE`` (corner rounding up to 0.4 of
the object's radius, faceted circles, aspect changes), the colour group's in
``_PALETTE``.

>>> img = render_object("red", "square", seed=3, size=64)
>>> img.shape, img.dtype.name
((64, 64, 3), 'uint8')
>>> bool((img == render_object("red", "square", seed=3, size=64)).all())
True
>>> [len(x) for x in dataset_labels(600, seed=0)[:1]], len(dataset_labels(600, seed=0))
([2], 600)
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path

import cv2
import numpy as np

from grounding.errors import GroundingError

__all__ = [
    "COLOURS",
    "DICTIONARY_SEED_OFFSET",
    "RENDER_VERSION",
    "SHAPES",
    "contact_sheet",
    "dataset_labels",
    "dictionary_images",
    "render_dataset",
    "render_object",
    "write_contact_sheet",
]

# Bump when the drawing changes, so cached renders of the built-in set are redrawn.
RENDER_VERSION = 4

COLOURS: tuple[str, ...] = ("black", "blue", "green", "orange", "purple", "red")
SHAPES: tuple[str, ...] = ("circle", "square", "triangle")

# The dictionary set is drawn from a different seed stream than any experiment set.
DICTIONARY_SEED_OFFSET = 1_000_003

# (hue centre, hue sd) on OpenCV's 0-180 scale; (sat lo, hi); (val lo, hi) on 0-255.
# How far the hand-cut shapes stray from the ideal ones (the shape group's difficulty).
# Corner rounding is a fraction of the object's radius, drawn per image from a skewed range
# so that some squares are nearly discs and some triangles nearly rounded blobs.
_SHAPE: dict[str, float] = {
    "circle_wobble": 0.04,  # low-frequency radial wobble of circles
    "circle_facet_p": 0.15,  # share of circles cut with a few straight strokes
    "edge_wobble": 0.025,  # wobble along the sides of squares and triangles
    "corner_jitter": 0.06,  # displacement of each corner
    "aspect_sd": 0.14,  # log-sd of the aspect ratio (ellipses, rectangles)
    "round_max": 0.4,  # largest corner radius, as a fraction of the object radius
    "round_power": 2.0,  # rounding = round_max * U**power (mostly mild, sometimes strong)
}

_PALETTE: dict[str, tuple[float, float, tuple[float, float], tuple[float, float]]] = {
    "red": (176.0, 5.0, (140, 245), (110, 225)),
    "orange": (12.0, 4.0, (150, 255), (150, 250)),
    "green": (62.0, 11.0, (70, 220), (55, 200)),
    "blue": (110.0, 7.0, (90, 235), (60, 205)),
    "purple": (136.0, 9.0, (50, 185), (45, 175)),
    "black": (0.0, 90.0, (0, 110), (18, 75)),
}


def _rng(seed: int | Sequence[int]) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed))


def _hsv_to_bgr(h: float, s: float, v: float) -> np.ndarray:
    """OpenCV-scale HSV (H 0-180, S and V 0-255) to a BGR triple on 0-255."""
    # Float images use H in degrees (0-360) and S, V in 0-1.
    px = np.array([[[(h % 180.0) * 2.0, s / 255.0, v / 255.0]]], dtype=np.float32)
    return cv2.cvtColor(px, cv2.COLOR_HSV2BGR).reshape(3) * 255.0


def _object_colour(colour: str, rng: np.random.Generator) -> np.ndarray:
    hc, hsd, (s0, s1), (v0, v1) = _PALETTE[colour]
    h = rng.normal(hc, hsd) if colour != "black" else rng.uniform(0, 180)
    s = rng.uniform(s0, s1)
    v = rng.uniform(v0, v1)
    if colour != "black" and rng.random() < 0.12:  # a dark shade of the colour
        v = rng.uniform(35, 80)
    return _hsv_to_bgr(h, s, v)


def _wobble(n: int, rng: np.random.Generator, amp: float) -> np.ndarray:
    """Closed low-frequency radial wobble (scissor cuts) plus fine jitter, mean ~0."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    out = np.zeros(n)
    for k in range(2, 7):
        out += rng.normal(0, amp / k) * np.sin(k * t + rng.uniform(0, 2 * np.pi))
    return out + rng.normal(0, amp * 0.25, n)


def _outline(shape: str, rng: np.random.Generator) -> np.ndarray:
    """Unit-scale outline (about radius 1) as an (n, 2) float array.

    Hand-cut circles are often a little faceted (a few straight scissor strokes), squares
    and triangles have slightly uneven sides; corners are rounded later, on the mask.
    """
    if shape == "circle":
        n = 96
        t = np.linspace(0, 2 * np.pi, n, endpoint=False)
        r = 1.0 + _wobble(n, rng, _SHAPE["circle_wobble"])
        pts = np.stack([r * np.cos(t), r * np.sin(t)], 1)
        if rng.random() < _SHAPE["circle_facet_p"]:  # cut with a few straight strokes
            k = int(rng.integers(7, 11))
            a0 = rng.uniform(0, 2 * np.pi)
            ang = a0 + np.linspace(0, 2 * np.pi, k, endpoint=False) + rng.normal(0, 0.12, k)
            facets = np.stack([np.cos(ang), np.sin(ang)], 1) * 1.04
            pts = _subdivide(facets, 12)
        return pts
    if shape == "square":
        corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float) * 0.85
    elif shape == "triangle":
        apex = rng.normal(0.0, 0.3)
        corners = np.array([[-1.0, 0.75], [1.0, 0.75], [apex, -1.05]])
    else:
        raise GroundingError(f"unknown shape {shape!r}; expected one of {', '.join(SHAPES)}")
    corners = corners + rng.normal(0, _SHAPE["corner_jitter"], corners.shape)
    poly = _subdivide(corners, 16)
    normal_jitter = _wobble(len(poly), rng, _SHAPE["edge_wobble"])
    centre = poly.mean(0)
    return centre + (poly - centre) * (1 + normal_jitter[:, None])


def _subdivide(corners: np.ndarray, per_edge: int) -> np.ndarray:
    k = len(corners)
    pts = [
        corners[i] + (corners[(i + 1) % k] - corners[i]) * u
        for i in range(k)
        for u in np.linspace(0, 1, per_edge, endpoint=False)
    ]
    return np.array(pts)


def _round_corners(mask: np.ndarray, radius: float) -> np.ndarray:
    """Round convex corners to ``radius`` px: a morphological opening with a disc."""
    r = round(radius)
    if r < 1:
        return mask
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
    return cv2.morphologyEx(mask, cv2.MORPH_OPEN, disc)


def _place(poly: np.ndarray, rng: np.random.Generator, size: int) -> tuple[np.ndarray, float]:
    aspect = math.exp(rng.normal(0, _SHAPE["aspect_sd"]))
    poly = poly * np.array([aspect, 1 / aspect])
    a = rng.uniform(0, 2 * np.pi)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    poly = poly @ rot.T
    radius = rng.uniform(0.22, 0.36) * size
    offset = rng.uniform(-0.08, 0.08, 2) * size
    return poly * radius + size / 2 + offset, radius


def _smooth_noise(rng: np.random.Generator, size: int, cells: int) -> np.ndarray:
    small = rng.normal(0, 1, (cells, cells)).astype(np.float32)
    return cv2.resize(small, (size, size), interpolation=cv2.INTER_CUBIC)


def render_object(colour: str, shape: str, seed: int | Sequence[int], size: int = 128) -> np.ndarray:
    """One photographed handmade ``colour`` ``shape`` as a BGR ``uint8`` image of ``size`` px.

    Deterministic in ``seed`` (an int or a sequence of ints).
    """
    if colour not in _PALETTE:
        raise GroundingError(f"unknown colour {colour!r}; expected one of {', '.join(COLOURS)}")
    if size < 16:
        raise GroundingError(f"image size {size} is too small (at least 16 px)")
    rng = _rng(seed)
    big = size * 2  # supersampled canvas for antialiased edges
    yy, xx = np.mgrid[0:big, 0:big].astype(np.float32) / big - 0.5

    # Light: a linear gradient in a random direction plus vignette, shared by table and object.
    ang = rng.uniform(0, 2 * np.pi)
    grad = (xx * math.cos(ang) + yy * math.sin(ang)) * rng.uniform(0.1, 0.35)
    light = 1.0 + grad - rng.uniform(0.1, 0.35) * (xx**2 + yy**2)
    light += 0.03 * _smooth_noise(rng, big, 5)

    # Table: off-white, slightly warm or cool, faint texture.
    level, warm = rng.uniform(218, 242), rng.uniform(-5, 8)
    table = np.array([level - warm, level, level + 0.5 * warm], np.float32)
    img = np.empty((big, big, 3), np.float32)
    img[:] = table
    img += (2.5 * _smooth_noise(rng, big, 40))[..., None]

    poly, radius = _place(_outline(shape, rng), rng, big)
    mask = np.zeros((big, big), np.uint8)
    cv2.fillPoly(mask, [np.round(poly * 8).astype(np.int32)], 255, cv2.LINE_AA, shift=3)
    rounding = _SHAPE["round_max"] * rng.random() ** _SHAPE["round_power"]
    if shape != "circle":
        mask = _round_corners(mask, rounding * radius)
    m = mask.astype(np.float32) / 255.0

    # Soft shadow: offset, blurred silhouette darkening the table.
    sh_off = rng.normal(0, 0.025, 2) * big + 0.015 * big
    sh = cv2.warpAffine(m, np.float32([[1, 0, sh_off[0]], [0, 1, sh_off[1]]]), (big, big))
    k = int(big * 0.06) | 1
    sh = cv2.GaussianBlur(sh, (k * 2 + 1, k * 2 + 1), 0)
    img *= (1.0 - rng.uniform(0.15, 0.35) * sh)[..., None]

    # Object: base colour, paper or felt texture, highlight.
    base = _object_colour(colour, rng).astype(np.float32)
    felt = rng.random() < 0.5
    if felt:
        tex = rng.normal(0, 1, (big, big)).astype(np.float32)
        tex = cv2.GaussianBlur(tex, (3, 3), 0) * 0.09 + 0.04 * _smooth_noise(rng, big, 24)
    else:
        tex = 0.03 * _smooth_noise(rng, big, 60) + 0.02 * rng.normal(0, 1, (big, big)).astype(np.float32)
    obj = base[None, None, :] * (1.0 + tex[..., None])
    # A soft highlight (glossy paper) pulls toward white.
    hx, hy = rng.uniform(-0.25, 0.25, 2)
    spot = np.exp(-((xx - hx) ** 2 + (yy - hy) ** 2) / (2 * rng.uniform(0.04, 0.12) ** 2))
    spot *= rng.uniform(0.0, 0.45 if not felt else 0.2)
    obj = obj * (1 - spot[..., None]) + 255.0 * spot[..., None]
    # Cut edge: a slightly lighter rim where the paper fibres show.
    rim = cv2.GaussianBlur(m, (5, 5), 0)
    rim = np.clip(m - rim, 0, 1) * 2 * rng.uniform(0, 0.5)
    obj = obj * (1 - rim[..., None]) + 230.0 * rim[..., None]

    img = img * (1 - m[..., None]) + obj * m[..., None]
    img *= light[..., None]

    # Camera: white balance, exposure, blur, noise, downsampling, JPEG.
    img *= rng.normal(1.0, 0.03, 3).astype(np.float32) * rng.uniform(0.9, 1.08)
    img = cv2.resize(img, (size, size), interpolation=cv2.INTER_AREA)
    sigma = rng.uniform(0.1, 1.0)
    img = cv2.GaussianBlur(img, (0, 0), sigma)
    img += rng.normal(0, rng.uniform(1.5, 6.0), img.shape).astype(np.float32)
    out = np.clip(img, 0, 255).astype(np.uint8)
    quality = int(rng.integers(55, 92))
    ok, buf = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:  # pragma: no cover - OpenCV always encodes a valid uint8 image
        raise GroundingError("JPEG encoding failed")
    return cv2.imdecode(buf, cv2.IMREAD_COLOR)


def dataset_labels(n: int, seed: int) -> list[tuple[str, str]]:
    """Balanced (colour, shape) labels in a seeded order: colours as even as ``n`` allows
    (100 each for 600), shapes balanced within each colour.

    >>> from collections import Counter
    >>> labs = dataset_labels(600, seed=1)
    >>> sorted(Counter(c for c, _ in labs).values())
    [100, 100, 100, 100, 100, 100]
    >>> sorted(Counter(s for _, s in labs).values())
    [200, 200, 200]
    """
    if n < 1:
        raise GroundingError(f"number of images must be positive, got {n}")
    combos = [(c, s) for c in COLOURS for s in SHAPES]
    # Colour i%6 and a shape rotating per colour block keep both groups balanced.
    labels = [(COLOURS[i % 6], SHAPES[(i // 6 + i % 6) % 3]) for i in range(n)]
    assert all(lab in combos for lab in labels)
    order = _rng([seed, 7]).permutation(n)
    return [labels[i] for i in order]


def _image_seed(seed: int, index: int) -> list[int]:
    return [seed, index]


def render_dataset(out: Path | str, n: int = 600, seed: int = 0, size: int = 128) -> Path:
    """Write ``n`` images (``img_0000.jpg``...) and ``labels.csv`` (``file,colour,shape``)
    into ``out``; returns the path of ``labels.csv``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for i, (colour, shape) in enumerate(dataset_labels(n, seed)):
        name = f"img_{i:04d}.jpg"
        img = render_object(colour, shape, _image_seed(seed, i), size)
        # Already JPEG-degraded; store losslessly-enough at top quality to keep it.
        cv2.imwrite(str(out / name), img, [cv2.IMWRITE_JPEG_QUALITY, 97])
        rows.append((name, colour, shape))
    labels = out / "labels.csv"
    with labels.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["file", "colour", "shape"])
        w.writerows(rows)
    return labels


def dictionary_images(n: int = 150, seed: int = 0, size: int = 128) -> list[np.ndarray]:
    """The separate "handmade image set" the visual dictionary is built from: ``n`` images
    from a seed stream disjoint from every experiment set, all 18 kinds in turn."""
    combos = [(c, s) for c in COLOURS for s in SHAPES]
    return [
        render_object(*combos[i % len(combos)], [seed + DICTIONARY_SEED_OFFSET, i], size)
        for i in range(n)
    ]


def write_contact_sheet(path: Path | str, n: int = 36, seed: int = 0, size: int = 128) -> Path:
    """Write a PNG of the first ``n`` images of the built-in set (``seed``), captioned."""
    labels = dataset_labels(max(n, 1), seed)[:n]
    images = [render_object(c, s, _image_seed(seed, i), size) for i, (c, s) in enumerate(labels)]
    sheet = contact_sheet(images, [f"{c} {s}" for c, s in labels])
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), sheet):
        raise GroundingError(f"cannot write {path}")
    return path


def contact_sheet(images: Sequence[np.ndarray], captions: Sequence[str], cols: int = 9) -> np.ndarray:
    """Tile images into one BGR sheet with a caption under each."""
    if not images:
        raise GroundingError("no images for the contact sheet")
    h, w = images[0].shape[:2]
    cap = 14
    rows = math.ceil(len(images) / cols)
    sheet = np.full((rows * (h + cap), cols * w, 3), 255, np.uint8)
    for i, (img, text) in enumerate(zip(images, captions, strict=True)):
        r, c = divmod(i, cols)
        y, x = r * (h + cap), c * w
        sheet[y : y + h, x : x + w] = cv2.resize(img, (w, h))
        cv2.putText(sheet, text, (x + 2, y + h + 10), cv2.FONT_HERSHEY_SIMPLEX, 0.3, (0, 0, 0), 1, cv2.LINE_AA)
    return sheet
