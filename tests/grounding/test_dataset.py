"""Dataset folders: every problem reported at once, before any work."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from grounding.dataset import (
    builtin_dataset,
    check_vocabulary,
    default_cache_dir,
    load_dataset,
    load_folder,
    split,
)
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
    with pytest.raises(DatasetError, match="training images must be between"):
        split(10, 10, seed=0)


def test_default_cache_is_the_environment_or_project_local(monkeypatch: pytest.MonkeyPatch,
                                                           tmp_path: Path) -> None:
    monkeypatch.setenv("DSTTR_CACHE", str(tmp_path / "c"))
    assert default_cache_dir() == tmp_path / "c"
    monkeypatch.delenv("DSTTR_CACHE")
    root = Path(__file__).resolve().parents[2]
    assert default_cache_dir() == root / ".dsttr-cache"


def test_the_categories_are_the_columns(tmp_path: Path, small_set: Path) -> None:
    d = _folder(tmp_path, small_set, "file,material,size\nimg_0000.jpg,felt,big\n"
                "img_0001.jpg,paper,small\n")
    ds = load_folder(d)
    assert ds.categories == ("material", "size")
    assert ds.truth(1) == {"material": "paper", "size": "small"}


@pytest.mark.parametrize("name", ["../img_0000.jpg", "/etc/passwd", "sub/../../x.jpg",
                                  "link.jpg"])
def test_labels_may_not_name_files_outside_the_folder(tmp_path: Path, small_set: Path,
                                                      name: str) -> None:
    d = _folder(tmp_path, small_set, f"file,colour\nimg_0000.jpg,red\n{name},blue\n")
    shutil.copy(small_set / "img_0000.jpg", tmp_path / "img_0000.jpg")
    (d / "link.jpg").symlink_to(tmp_path / "img_0000.jpg")
    with pytest.raises(DatasetError, match=r"line 3: .* is not inside the folder"):
        load_folder(d)


def test_an_image_in_a_subfolder_is_inside(tmp_path: Path, small_set: Path) -> None:
    d = _folder(tmp_path, small_set, "file,colour\nsub/a.jpg,red\n", images=0)
    (d / "sub").mkdir()
    shutil.copy(small_set / "img_0000.jpg", d / "sub" / "a.jpg")
    assert load_folder(d).files == ("sub/a.jpg",)


def test_an_oversized_image_is_listed_before_any_work(tmp_path: Path, small_set: Path) -> None:
    d = _folder(tmp_path, small_set, "file,colour\nimg_0000.jpg,red\nimg_0001.jpg,blue\n")
    with pytest.raises(DatasetError, match=r"line 2: image 'img_0000.jpg' unreadable: .*over "
                       r"the limit of 100 pixels") as info:
        load_folder(d, max_pixels=100)
    assert len(info.value.problems) == 2


def test_labels_are_checked_against_the_words_in_one_error(tmp_path: Path,
                                                           small_set: Path) -> None:
    d = _folder(tmp_path, small_set, "file,colour,shape\nimg_0000.jpg,red,tri\n"
                "img_0001.jpg,mauve,tri\nimg_0002.jpg,red,square\n")
    ds = load_folder(d)
    words = {"red", "blue", "square", "circle", "triangle"}
    with pytest.raises(DatasetError) as info:
        check_vocabulary(ds, words)
    assert info.value.problems == (
        "column 'colour': 'mauve' (1 image, img_0001.jpg) is not a word of the grammar",
        "column 'shape': 'tri' (2 images, img_0000.jpg...) is not a word of the grammar",
    )
    check_vocabulary(ds, lambda w: w != "nothing")  # a predicate works too


# ---- the built-in set cannot be silently damaged ------------------------------------


def _builtin(cache: Path) -> object:
    return builtin_dataset(n=12, seed=5, size=64, cache_dir=cache)


def _damage_labels_truncated(folder: Path) -> None:
    lines = (folder / "labels.csv").read_text().splitlines()
    (folder / "labels.csv").write_text("\n".join(lines[:6]) + "\ntri")


def _damage_label_altered(folder: Path) -> None:
    text = (folder / "labels.csv").read_text()
    (folder / "labels.csv").write_text(text.replace("triangle", "circle", 1))


def _damage_image(folder: Path) -> None:
    img = folder / "img_0003.jpg"
    img.write_bytes(img.read_bytes()[:-200])


def _damage_manifest(folder: Path) -> None:
    (folder / "manifest.json").write_text("{}")


@pytest.mark.parametrize("damage", [_damage_labels_truncated, _damage_label_altered,
                                    _damage_image, _damage_manifest])
def test_a_damaged_builtin_set_is_rendered_again(tmp_path: Path, damage: object) -> None:
    first = _builtin(tmp_path)
    original = {p.name: p.read_bytes() for p in first.root.iterdir()}
    damage(first.root)
    again = _builtin(tmp_path)
    assert again.labels == first.labels and len(again) == 12
    assert {p.name: p.read_bytes() for p in again.root.iterdir()} == original
    assert [p.name for p in again.root.parent.iterdir()] == [again.root.name]  # no leftovers


def test_an_intact_builtin_set_is_not_rendered_again(tmp_path: Path) -> None:
    first = _builtin(tmp_path)
    stamp = (first.root / "labels.csv").stat().st_mtime_ns
    assert _builtin(tmp_path) == first
    assert (first.root / "labels.csv").stat().st_mtime_ns == stamp
