"""Reading image files safely: the size is read from the header before anything is decoded.

A 10000 x 10000 JPEG is a few megabytes on disk but 300 MB decoded, and far more once
segmented and described; :func:`read_image` therefore reads the width and height from the
file's header (:func:`image_size`: PNG, JPEG, BMP, TIFF, WebP and PNM) and refuses an image
over ``max_pixels`` (default :data:`MAX_PIXELS`) or in a format it cannot size, before
OpenCV decodes it. Every error is an :class:`~grounding.errors.ImageError` naming the file.

>>> import cv2, numpy as np
>>> png = cv2.imencode(".png", np.zeros((20, 30, 3), np.uint8))[1].tobytes()
>>> image_size(png)
(30, 20)
>>> decode_image(png, "a.png").shape
(20, 30, 3)
>>> decode_image(png, "a.png", max_pixels=100)
Traceback (most recent call last):
...
grounding.errors.ImageError: a.png: 30 x 20 pixels, over the limit of 100 pixels
>>> image_size(b"GIF89a...") is None
True
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from pathlib import Path

import numpy as np

from grounding.errors import ImageError

__all__ = [
    "FORMATS",
    "MAX_FILE_BYTES",
    "MAX_PIXELS",
    "decode_image",
    "image_size",
    "read_bytes",
    "read_image",
    "truncated",
]

MAX_PIXELS = 4096 * 4096
"""The largest image accepted, in pixels (16.8 megapixels: a 12-megapixel phone photo
passes, a 10000 x 10000 scan does not)."""
MAX_FILE_BYTES = 256 * 1024 * 1024
"""The largest image file read, in bytes."""
FORMATS = ("PNG", "JPEG", "BMP", "TIFF", "WebP", "PNM")
"""The formats whose size :func:`image_size` reads from the header."""
_MIN_SIDE = 8


def _png(d: bytes) -> tuple[int, int] | None:
    if d[:8] != b"\x89PNG\r\n\x1a\n" or d[12:16] != b"IHDR" or len(d) < 24:
        return None
    w, h = struct.unpack(">II", d[16:24])
    return w, h


_SOF = frozenset(range(0xC0, 0xD0)) - {0xC4, 0xC8, 0xCC}


def _jpeg(d: bytes) -> tuple[int, int] | None:
    if d[:2] != b"\xff\xd8":
        return None
    i = 2
    while i + 4 <= len(d):
        if d[i] != 0xFF:
            return None
        marker = d[i + 1]
        if marker == 0xFF:  # fill byte
            i += 1
            continue
        if marker == 0x01 or 0xD0 <= marker <= 0xD9:  # standalone markers
            i += 2
            continue
        (length,) = struct.unpack(">H", d[i + 2 : i + 4])
        if marker in _SOF:
            if i + 9 > len(d):
                return None
            h, w = struct.unpack(">HH", d[i + 5 : i + 9])
            return w, h
        if length < 2:
            return None
        i += 2 + length
    return None


def _bmp(d: bytes) -> tuple[int, int] | None:
    if d[:2] != b"BM" or len(d) < 26:
        return None
    (header,) = struct.unpack("<I", d[14:18])
    if header == 12:
        w, h = struct.unpack("<HH", d[18:22])
        return w, h
    w, h = struct.unpack("<ii", d[18:26])
    return abs(w), abs(h)


def _tiff(d: bytes) -> tuple[int, int] | None:
    order = {b"II*\x00": "<", b"MM\x00*": ">"}.get(d[:4])
    if order is None or len(d) < 8:
        return None
    (ifd,) = struct.unpack(order + "I", d[4:8])
    if ifd + 2 > len(d):
        return None
    (n,) = struct.unpack(order + "H", d[ifd : ifd + 2])
    found: dict[int, int] = {}
    for k in range(n):
        e = ifd + 2 + 12 * k
        if e + 12 > len(d):
            return None
        tag, kind = struct.unpack(order + "HH", d[e : e + 4])
        if tag in (256, 257):
            fmt = order + ("H" if kind == 3 else "I")
            found[tag] = struct.unpack(fmt, d[e + 8 : e + 8 + struct.calcsize(fmt)])[0]
    if 256 in found and 257 in found:
        return found[256], found[257]
    return None


def _webp(d: bytes) -> tuple[int, int] | None:
    if d[:4] != b"RIFF" or d[8:12] != b"WEBP" or len(d) < 30:
        return None
    chunk = d[12:16]
    if chunk == b"VP8 ":
        w, h = struct.unpack("<HH", d[26:30])
        return w & 0x3FFF, h & 0x3FFF
    if chunk == b"VP8L":
        (bits,) = struct.unpack("<I", d[21:25])
        return (bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1
    if chunk == b"VP8X":
        w = int.from_bytes(d[24:27], "little") + 1
        h = int.from_bytes(d[27:30], "little") + 1
        return w, h
    return None


def _pnm(d: bytes) -> tuple[int, int] | None:
    if len(d) < 2 or d[0:1] != b"P" or d[1:2] not in b"123456":
        return None
    tokens: list[int] = []
    for line in d[2:4096].split(b"\n"):
        for tok in line.split(b"#", 1)[0].split():
            if not tok.isdigit():
                return None
            tokens.append(int(tok))
            if len(tokens) == 2:
                return tokens[0], tokens[1]
    return None


_READERS: tuple[Callable[[bytes], tuple[int, int] | None], ...] = (
    _png, _jpeg, _bmp, _tiff, _webp, _pnm,
)


def image_size(data: bytes) -> tuple[int, int] | None:
    """``(width, height)`` read from the header of an image in one of :data:`FORMATS`, or
    ``None`` (another format, or a header too damaged to read)."""
    for reader in _READERS:
        try:
            size = reader(data)
        except struct.error:
            size = None
        if size is not None:
            return size
    return None


def truncated(data: bytes) -> bool:
    """Whether a JPEG or PNG file is cut short: a JPEG's last end-of-image marker must
    follow its last start-of-scan (entropy-coded data contains neither), a PNG must end
    with its ``IEND`` chunk. Decoders fill a truncated JPEG with grey instead of failing.

    >>> import cv2, numpy as np
    >>> jpg = cv2.imencode(".jpg", np.zeros((20, 30, 3), np.uint8))[1].tobytes()
    >>> truncated(jpg), truncated(jpg[: len(jpg) // 2]), truncated(jpg[:-2])
    (False, True, True)
    """
    if data[:2] == b"\xff\xd8":
        sos = data.rfind(b"\xff\xda")
        return sos < 0 or data.rfind(b"\xff\xd9") < sos
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return data.rfind(b"IEND") < 0
    return False


def decode_image(data: bytes, source: str, max_pixels: int = MAX_PIXELS) -> np.ndarray:
    """Decode the bytes of an image file (named ``source`` in errors) to BGR ``uint8``,
    refusing it before decoding if its header gives more than ``max_pixels`` pixels."""
    import cv2

    if len(data) == 0:
        raise ImageError(f"{source}: empty file")
    size = image_size(data)
    if size is None:
        raise ImageError(
            f"{source}: not an image in a supported format ({', '.join(FORMATS)}), "
            "or its header is corrupt"
        )
    w, h = size
    if w * h > max_pixels:
        raise ImageError(f"{source}: {w} x {h} pixels, over the limit of {max_pixels} pixels")
    if truncated(data):
        raise ImageError(f"{source}: truncated (the file ends before the image does)")
    try:
        img = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)
    except cv2.error:
        img = None
    if img is None or img.ndim != 3 or img.shape[:2] != (h, w):
        raise ImageError(f"{source}: not a decodable image (corrupt)")
    if img.shape[0] < _MIN_SIDE or img.shape[1] < _MIN_SIDE:
        raise ImageError(f"{source}: {img.shape[1]} x {img.shape[0]} pixels, smaller than "
                         f"{_MIN_SIDE} x {_MIN_SIDE}")
    return img


def read_bytes(path: Path | str) -> bytes:
    """The bytes of an image file; :class:`ImageError` if it cannot be read or is larger
    than :data:`MAX_FILE_BYTES`."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ImageError(f"{path}: {size} bytes, over the limit of {MAX_FILE_BYTES}")
        return path.read_bytes()
    except OSError as exc:
        raise ImageError(f"{path}: cannot be read ({exc.strerror or exc})") from None


def read_image(path: Path | str, max_pixels: int = MAX_PIXELS) -> np.ndarray:
    """Decode an image file to BGR ``uint8`` (:func:`decode_image`); every failure is an
    :class:`ImageError` naming the file."""
    return decode_image(read_bytes(path), str(path), max_pixels)
