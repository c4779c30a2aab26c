"""The study's data: any image folder, its labels checked against the grammar's lexicon
before any feature is computed."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path
from typing import Any

import pytest

from grounding.dataset import builtin_dataset
from tutoring.studydata import (
    StudyDataError,
    check_labels,
    load_image_folder,
    load_study_data,
    vocabulary,
)


def test_vocabulary_comes_from_the_lexicon() -> None:
    v = vocabulary()
    assert set(v.values) == {"color", "shape"}
    assert {"red", "black", "purple"} <= v.values["color"]
    assert v.category_of("Colour") == v.category_of("color") == "color"
    assert v.category_of("size") is None


def test_check_labels_lists_every_problem_at_once() -> None:
    rows = [("red", "square", "big"), ("magenta", "tri", "big"), ("red", "tri", "small")]
    with pytest.raises(StudyDataError) as err:
        check_labels(["colour", "shape", "size"], rows, vocabulary(), ("color", "shape"))
    text = str(err.value)
    assert len(err.value.problems) == 3 and "\n" not in text
    assert "column 'size' is not an attribute of the grammar" in text
    assert "'magenta' (1 image)" in text and "'tri' (2 images)" in text
    assert err.value.setting == "images"
    with pytest.raises(StudyDataError, match="no column for the attribute 'shape'"):
        check_labels(["colour"], [("red",)], vocabulary(), ("color", "shape"))
    assert check_labels(["colour", "shape"], rows[:1], vocabulary()) == ("color", "shape")


def test_a_shape_word_is_not_a_colour() -> None:
    with pytest.raises(StudyDataError, match="'square' \\(1 image\\)"):
        check_labels(["colour", "shape"], [("square", "square")], vocabulary())


def folder(tmp_path: Path, n: int = 30, relabel: dict[str, str] | None = None) -> Path:
    ds = builtin_dataset()
    out = tmp_path / "images"
    out.mkdir()
    with (out / "labels.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["file", "shape", "colour"])  # columns in another order
        for f, (colour, shape) in list(zip(ds.files, ds.labels, strict=True))[:n]:
            shutil.copy(ds.root / f, out / f)
            w.writerow([f, (relabel or {}).get(shape, shape), colour])
    return out


def test_a_folder_loads_with_categories_from_its_columns(tmp_path: Path) -> None:
    data = load_image_folder(folder(tmp_path))
    assert data.groups == ("shape", "color") and len(data) == 30
    assert data.X.shape == (30, 1280)
    builtin = load_study_data()
    assert data.truth(0) == builtin.truth(0)
    assert data.source.endswith("images")


def test_a_bad_label_fails_before_any_feature(tmp_path: Path, monkeypatch: Any) -> None:
    from grounding.features import FeatureExtractor

    def never(*a: object, **k: object) -> None:
        raise AssertionError("features computed")

    monkeypatch.setattr(FeatureExtractor, "features", never)
    with pytest.raises(StudyDataError, match="'tri'"):
        load_image_folder(folder(tmp_path, relabel={"triangle": "tri"}))


def test_another_grammar_folder_is_read_for_its_lexicon(tmp_path: Path) -> None:
    from ds_grammar import DEFAULT_GRAMMAR

    g = tmp_path / "grammar"
    shutil.copytree(DEFAULT_GRAMMAR, g)
    lex = g / "lexicon.txt"
    lex.write_text("\n".join(ln for ln in lex.read_text().splitlines()
                             if not ln.startswith("purple")) + "\n")
    assert "purple" not in vocabulary(g).values["color"]
    with pytest.raises(StudyDataError, match="'purple'"):
        load_study_data(grammar=g)
