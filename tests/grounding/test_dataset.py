"""Dataset folders: every problem reported at once, before any work."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from grounding.dataset import default_cache_dir, load_dataset, split
from grounding.errors import DatasetError, GroundingError


def _folder(tmp_path: Path, small_set: Path, csv: str, images: int = 3) -> Path:
    d = tmp_path / "set"
    d.mkdir()
    for i in range(images):
        shutil.copy(small_set / f"img_{i:04d}.jpg", d / f"img_{i:04d}.jpg")
    (d / "labels.csv").write_text(csv)
    return d


def test_a_good_folder_loads(small_set: Path) -> None:
    ds = load_dataset(small_set)
    assert len(ds) == 36 and ds.groups == ("colour", "shape")
    assert set(ds.words("colour")) <= {"black", "blue", "green", "orange", "purple", "red"}


def test_every_bad_row_is_listed_in_one_error(tmp_path: Path, small_set: Path) -> None:
    d = _folder(tmp_path, small_set, "file,colour,shape\n"
                "img_0000.jpg,red,square\n"      # line 2 fine
                "img_0000.jpg,red,square\n"      # 3 duplicate
                "\n"                             # 4 empty row
                "missing.jpg,red,circle\n"       # 5 missing image
                "img_0001.jpg,,circle\n"         # 6 empty value
                "corrupt.jpg,blue,circle\n"      # 7 corrupt image
                "empty.jpg,blue,circle\n"        # 8 zero-byte image
                "img_0002.jpg,blue\n")           # 9 short row
    (d / "corrupt.jpg").write_bytes(b"\xff\xd8\xff this is not a jpeg")
    (d / "empty.jpg").write_bytes(b"")
    with pytest.raises(DatasetError) as info:
        load_dataset(d)
    text = str(info.value)
    for line in (3, 4, 5, 6, 7, 8, 9):
        assert f"line {line}:" in text, text
    assert "line 2:" not in text
    assert "repeats line 2" in text and "missing" in text and "empty row" in text
    assert isinstance(info.value, GroundingError)


def test_a_file_without_a_name_column_is_rejected(tmp_path: Path, small_set: Path) -> None:
    d = _folder(tmp_path, small_set, "colour,shape\nred,square\n")
    with pytest.raises(DatasetError, match="first column must name the image file"):
        load_dataset(d)


@pytest.mark.parametrize("content, message", [
    (None, "no labels.csv"), ("", "empty"), ("file\nimg_0000.jpg\n", "no attribute group"),
    ("file,colour\n", "lists no images"),
])
def test_folder_level_problems(tmp_path: Path, small_set: Path, content: str | None,
                               message: str) -> None:
    d = _folder(tmp_path, small_set, content or "")
    if content is None:
        (d / "labels.csv").unlink()
    with pytest.raises(DatasetError, match=message):
        load_dataset(d)


def test_not_a_folder(tmp_path: Path) -> None:
    with pytest.raises(DatasetError, match="not a folder"):
        load_dataset(tmp_path / "nowhere")


def test_any_attribute_groups_work(tmp_path: Path, small_set: Path) -> None:
    d = _folder(tmp_path, small_set, "image,material\nimg_0000.jpg,felt\nimg_0001.jpg,paper\n")
    ds = load_dataset(d)
    assert ds.groups == ("material",) and ds.column("material") == ("felt", "paper")


def test_split_is_seeded_and_disjoint() -> None:
    a, b = split(600, 500, seed=1)
    assert len(a) == 500 and len(b) == 100 and not set(a) & set(b)
    assert split(600, 500, seed=1) == (a, b) and split(600, 500, seed=2) != (a, b)
    with pytest.raises(DatasetError, match="--train"):
        split(10, 10, seed=0)


def test_default_cache_is_the_environment_or_project_local(monkeypatch: pytest.MonkeyPatch,
                                                           tmp_path: Path) -> None:
    monkeypatch.setenv("DSTTR_CACHE", str(tmp_path / "c"))
    assert default_cache_dir() == tmp_path / "c"
    monkeypatch.delenv("DSTTR_CACHE")
    root = Path(__file__).resolve().parents[2]
    assert default_cache_dir() == root / ".dsttr-cache"
