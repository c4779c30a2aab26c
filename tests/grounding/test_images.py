"""Reading image files: the size from the header before decoding, clear errors naming the
file for broken, truncated, oversized and foreign files."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from grounding.errors import GroundingError, ImageError
from grounding.images import decode_image, image_size, read_image, truncated

_FORMATS = (".png", ".jpg", ".bmp", ".tiff", ".webp", ".ppm")


def _noise(h: int, w: int, seed: int = 0) -> np.ndarray:
    return (np.random.default_rng(seed).random((h, w, 3)) * 255).astype(np.uint8)


def _encoded(ext: str, h: int, w: int) -> bytes:
    ok, buf = cv2.imencode(ext, _noise(h, w))
    assert ok
    return buf.tobytes()


@given(st.sampled_from(_FORMATS), st.integers(8, 90), st.integers(8, 90))
def test_the_header_gives_the_decoded_size(ext: str, h: int, w: int) -> None:
    data = _encoded(ext, h, w)
    assert image_size(data) == (w, h)
    assert decode_image(data, f"x{ext}").shape == (h, w, 3)


def test_an_image_over_the_pixel_limit_is_refused_before_decoding(tmp_path: Path) -> None:
    # A 10000 x 10000 PNG header on a few bytes: decoding would need 300 MB, the header
    # alone is read.
    data = bytearray(_encoded(".png", 8, 8))
    data[16:24] = (10000).to_bytes(4, "big") * 2
    path = tmp_path / "huge.png"
    path.write_bytes(bytes(data))
    with pytest.raises(ImageError, match=r"huge\.png: 10000 x 10000 pixels, over the limit"):
        read_image(path)
    with pytest.raises(ImageError, match="over the limit of 63 pixels"):
        read_image(tmp_path / "huge.png", max_pixels=63)


@pytest.mark.parametrize("ext", [".png", ".jpg"])
def test_a_truncated_image_is_an_error_naming_the_file(tmp_path: Path, ext: str) -> None:
    data = _encoded(ext, 60, 60)
    assert not truncated(data)
    path = tmp_path / f"cut{ext}"
    path.write_bytes(data[: len(data) * 2 // 3])
    with pytest.raises(ImageError, match=rf"cut\{ext}: truncated"):
        read_image(path)


@pytest.mark.parametrize("content, message", [
    (b"", "empty file"),
    (b"GIF89a" + bytes(40), "not an image in a supported format"),
    (b"\xff\xd8\xff this is not a jpeg", "not an image in a supported format"),
    (b"hello", "not an image in a supported format"),
])
def test_broken_files_are_errors_naming_the_file(tmp_path: Path, content: bytes,
                                                 message: str) -> None:
    path = tmp_path / "broken.jpg"
    path.write_bytes(content)
    with pytest.raises(ImageError, match=rf"broken\.jpg: {message}") as info:
        read_image(path)
    assert isinstance(info.value, GroundingError)


def test_a_missing_file_is_an_image_error(tmp_path: Path) -> None:
    with pytest.raises(ImageError, match="nowhere.png: cannot be read"):
        read_image(tmp_path / "nowhere.png")


def test_a_corrupt_body_behind_a_good_header_is_refused(tmp_path: Path) -> None:
    data = bytearray(_encoded(".png", 40, 40))
    data[60:200] = bytes(140)  # zeroed compressed data
    with pytest.raises(ImageError, match="x.png: not a decodable image"):
        decode_image(bytes(data), "x.png")


def test_tiny_images_are_refused() -> None:
    with pytest.raises(ImageError, match="smaller than 8 x 8"):
        decode_image(_encoded(".png", 4, 30), "t.png")
