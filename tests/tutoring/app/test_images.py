from __future__ import annotations

import struct
import zlib
from pathlib import Path

import cv2
import numpy as np
import pytest

from tutoring.app.images import (
    MAX_PIXELS,
    MAX_UPLOAD_BYTES,
    UploadError,
    folder_source,
    image_size,
    save_upload,
)


def _png(w: int, h: int) -> bytes:
    ok, data = cv2.imencode(".png", np.full((h, w, 3), 120, np.uint8))
    assert ok
    return data.tobytes()


def test_a_good_upload_is_stored_as_png_under_a_generated_name(tmp_path: Path) -> None:
    p = save_upload(_png(900, 600), tmp_path)
    assert p.parent == tmp_path and p.suffix == ".png" and len(p.stem) == 24
    img = cv2.imread(str(p))
    assert max(img.shape[:2]) == 512


def test_bad_uploads_are_refused_before_decoding(tmp_path: Path) -> None:
    with pytest.raises(UploadError, match="empty"):
        save_upload(b"", tmp_path)
    with pytest.raises(UploadError, match="not a PNG"):
        save_upload(b"GIF89a" + b"\0" * 100, tmp_path)
    with pytest.raises(UploadError, match="bytes"):
        save_upload(b"\x89PNG" + b"\0" * (MAX_UPLOAD_BYTES + 1), tmp_path)
    # a header claiming a huge image (a decompression bomb) is refused by its size alone
    ihdr = struct.pack(">II", 20000, 20000) + b"\x08\x02\x00\x00\x00"
    bomb = b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + ihdr + \
        struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))
    assert image_size(bomb) == (20000, 20000) and 20000 * 20000 > MAX_PIXELS
    with pytest.raises(UploadError, match="pixels"):
        save_upload(bomb, tmp_path)
    with pytest.raises(UploadError, match="decoded"):
        save_upload(_png(64, 64)[:60], tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_jpeg_and_bmp_sizes_are_read_from_their_headers() -> None:
    img = np.zeros((30, 50, 3), np.uint8)
    for ext in (".jpg", ".bmp"):
        ok, data = cv2.imencode(ext, img)
        assert ok and image_size(data.tobytes()) == (50, 30)


def test_an_unlabelled_folder_is_shown_in_name_order(tmp_path: Path) -> None:
    for name in ("b.png", "a.jpg", "notes.txt"):
        (tmp_path / name).write_bytes(_png(16, 16) if name != "notes.txt" else b"x")
    src = folder_source(tmp_path)
    assert [p.name for p, _ in src.train] == ["a.jpg", "b.png"] and src.test == ()
