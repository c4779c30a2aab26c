"""Where the app's objects come from: the built-in rendered set, any folder of images
(labels optional), or a photo uploaded from the browser; and their feature vectors.

A labelled source (the built-in set, a folder with ``labels.csv``) is split once, by a
fixed seed, into the images shown to the agent and a held-out test set on which its
accuracy is measured after every learning step. An unlabelled folder has no test set (a
human tutor needs no labels).

Uploads are checked before anything is decoded: at most :data:`MAX_UPLOAD_BYTES`, a PNG,
JPEG or BMP header naming at most :data:`MAX_PIXELS` pixels, then decoded by OpenCV; the
image is stored re-encoded as PNG (at most :data:`STORED_SIDE` pixels a side) under a
generated name, so no name or path from the client reaches the file system.

>>> png_size(b"\\x89PNG\\r\\n\\x1a\\n" + b"\\x00\\x00\\x00\\rIHDR" + (640).to_bytes(4, "big") + (480).to_bytes(4, "big"))
(640, 480)
"""

from __future__ import annotations

import secrets
import struct
from collections.abc import Sequence
from pathlib import Path

import attrs
import numpy as np

from tutoring.errors import TutoringError

__all__ = [
    "MAX_PIXELS",
    "MAX_UPLOAD_BYTES",
    "ImageSource",
    "UploadError",
    "builtin_source",
    "category_name",
    "folder_source",
    "image_size",
    "png_size",
    "save_upload",
]

MAX_UPLOAD_BYTES = 8 * 1024 * 1024
MAX_PIXELS = 24_000_000
STORED_SIDE = 512
TEST_SHARE = 0.2
SPLIT_SEED = 0
_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")
_GROUP_OF_COLUMN = {"colour": "color"}


class UploadError(TutoringError, ValueError):
    """An uploaded file that is not an acceptable image (too large, not decodable);
    ``too_large`` for one over the byte or pixel limits."""

    def __init__(self, message: str, *, too_large: bool = False) -> None:
        super().__init__(message)
        self.too_large = too_large


@attrs.frozen
class ImageSource:
    """Images to show (``train``: paths and their labels, ``None`` unlabelled) and a
    held-out ``test`` set (paths and labels; empty without labels). Label keys are the
    grammar's category names (a ``colour`` column is ``color``)."""

    name: str
    train: tuple[tuple[Path, dict[str, str] | None], ...]
    test: tuple[tuple[Path, dict[str, str]], ...] = ()

    @property
    def groups(self) -> tuple[str, ...]:
        return tuple(self.test[0][1]) if self.test else ()


def category_name(column: str) -> str:
    """The grammar's category name of a ``labels.csv`` column (``colour`` is ``color``)."""
    return _GROUP_OF_COLUMN.get(column, column)


def _labels(groups: Sequence[str], row: Sequence[str]) -> dict[str, str]:
    return {category_name(g): v for g, v in zip(groups, row, strict=True)}


def _split(dataset: object, name: str, n_test: int | None = None) -> ImageSource:
    from grounding.dataset import split

    paths = dataset.paths  # type: ignore[attr-defined]
    labels = [_labels(dataset.groups, row) for row in dataset.labels]  # type: ignore[attr-defined]
    n = len(paths)
    if n_test is None:
        n_test = int(n * TEST_SHARE) if n >= 10 else 0
    if n_test == 0:
        return ImageSource(name, tuple(zip(paths, labels, strict=True)))
    train, test = split(n, n - n_test, SPLIT_SEED)
    return ImageSource(name, tuple((paths[i], labels[i]) for i in train),
                       tuple((paths[i], labels[i]) for i in test))


def builtin_source(n: int = 600, n_test: int = 100) -> ImageSource:
    """The built-in rendered set (:func:`grounding.dataset.builtin_dataset`), ``n_test``
    of its images held out as the study holds them out."""
    from grounding.dataset import builtin_dataset

    return _split(builtin_dataset(n=n), "built-in", n_test)


def folder_source(folder: str | Path) -> ImageSource:
    """The images of ``folder``: with ``labels.csv`` validated and split like the built-in
    set, without it every image file in name order, unlabelled."""
    from grounding.dataset import load_dataset

    root = Path(folder)
    if not root.is_dir():
        raise UploadError(f"{root}: not a folder")
    if (root / "labels.csv").is_file():
        return _split(load_dataset(root), str(root))
    files = sorted(p for p in root.iterdir() if p.suffix.lower() in _SUFFIXES and p.is_file())
    if not files:
        raise UploadError(f"{root}: no image files ({', '.join(_SUFFIXES)}) and no labels.csv")
    return ImageSource(str(root), tuple((p, None) for p in files))


# ------------------------------------------------------------------ uploads


def png_size(data: bytes) -> tuple[int, int] | None:
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR" or len(data) < 24:
        return None
    w, h = struct.unpack(">II", data[16:24])
    return int(w), int(h)


def _jpeg_size(data: bytes) -> tuple[int, int] | None:
    if data[:2] != b"\xff\xd8":
        return None
    i = 2
    while i + 9 < len(data):
        if data[i] != 0xFF:
            return None
        marker = data[i + 1]
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        (length,) = struct.unpack(">H", data[i + 2:i + 4])
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            h, w = struct.unpack(">HH", data[i + 5:i + 9])
            return int(w), int(h)
        i += 2 + length
    return None


def _bmp_size(data: bytes) -> tuple[int, int] | None:
    if data[:2] != b"BM" or len(data) < 26:
        return None
    w, h = struct.unpack("<ii", data[18:26])
    return abs(int(w)), abs(int(h))


def image_size(data: bytes) -> tuple[int, int] | None:
    """Width and height from a PNG, JPEG or BMP header, without decoding (``None``: not
    one of these)."""
    return png_size(data) or _jpeg_size(data) or _bmp_size(data)


def decode_upload(data: bytes, max_bytes: int = MAX_UPLOAD_BYTES,
                  max_pixels: int = MAX_PIXELS) -> np.ndarray:
    """The BGR image of an uploaded file, checked against the limits (:data:`MAX_UPLOAD_BYTES`
    and :data:`MAX_PIXELS` unless given) before it is decoded (:class:`UploadError`
    otherwise)."""
    import cv2

    if not data:
        raise UploadError("the upload is empty")
    if len(data) > max_bytes:
        raise UploadError(f"the upload has {len(data)} bytes; at most {max_bytes} allowed",
                          too_large=True)
    size = image_size(data)
    if size is None:
        raise UploadError("the upload is not a PNG, JPEG or BMP image")
    w, h = size
    if w < 8 or h < 8 or w * h > max_pixels:
        raise UploadError(f"the image is {w}x{h} pixels; between 8x8 and {max_pixels} "
                          "pixels allowed", too_large=w * h > max_pixels)
    try:
        img = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)
    except cv2.error:
        img = None
    if img is None or img.ndim != 3:
        raise UploadError("the upload cannot be decoded as an image")
    return img


def save_upload(data: bytes, folder: str | Path) -> Path:
    """Check, shrink and store an uploaded image under a generated name in ``folder``;
    returns the stored PNG's path."""
    import cv2

    img = decode_upload(data)
    h, w = img.shape[:2]
    scale = STORED_SIDE / max(h, w)
    if scale < 1:
        img = cv2.resize(img, (max(8, round(w * scale)), max(8, round(h * scale))),
                         interpolation=cv2.INTER_AREA)
    ok, encoded = cv2.imencode(".png", img)
    if not ok:
        raise UploadError("the image cannot be stored")
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{secrets.token_hex(12)}.png"
    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(encoded.tobytes())
    tmp.replace(path)
    return path
