"""``dsttr dataset render`` and ``dsttr grounding eval`` (through grounding.cli.register)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

import grounding.features
from grounding import cli
from tests.grounding.conftest import SMALL


def run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="dsttr")
    cli.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    return int(args.func(args))


@pytest.fixture()
def small_features(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(grounding.features, "DEFAULT_SETTINGS", SMALL)


def test_render_then_eval_json_contract(tmp_path: Path, small_features: None,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "imgs"
    assert run(["dataset", "render", "--out", str(out), "--n", "24", "--seed", "2", "--size", "64"]) == 0
    assert len(list(out.glob("*.jpg"))) == 24
    assert (out / "labels.csv").read_text().splitlines()[0] == "file,colour,shape"
    capsys.readouterr()
    cache = tmp_path / "cache"
    assert run(["grounding", "eval", "--images", str(out), "--train", "18", "--seed", "1",
                "--json", "--cache", str(cache), "--jobs", "1"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) == {"images", "n_train", "n_test", "accuracy", "feature_seconds"}
    assert (result["images"], result["n_train"], result["n_test"]) == (24, 18, 6)
    assert set(result["accuracy"]) == {"colour", "shape"}
    assert all(0.0 <= a <= 1.0 for a in result["accuracy"].values())
    assert result["feature_seconds"] >= 0
    # A second run is served from the cache.
    assert run(["grounding", "eval", "--images", str(out), "--train", "18", "--json",
                "--cache", str(cache), "--jobs", "2"]) == 0
    assert json.loads(capsys.readouterr().out)["n_test"] == 6


def test_bad_folder_is_rejected_before_any_work(tmp_path: Path, small_features: None,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    d = tmp_path / "bad"
    d.mkdir()
    (d / "labels.csv").write_text("file,colour\na.jpg,red\na.jpg,red\n")
    cache = tmp_path / "cache"
    assert run(["grounding", "eval", "--images", str(d), "--cache", str(cache)]) == 1
    err = capsys.readouterr()
    assert err.out == ""
    assert "line 2: image 'a.jpg' is missing" in err.err and "line 3:" in err.err
    assert not cache.exists()  # no dictionary, no features: nothing started


def test_too_many_training_images_is_an_input_error(tmp_path: Path, small_set: Path,
                                                    small_features: None,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["grounding", "eval", "--images", str(small_set), "--train", "36",
                "--cache", str(tmp_path)]) == 1
    assert "--train 36" in capsys.readouterr().err


def test_usage_errors_exit_2() -> None:
    with pytest.raises(SystemExit) as info:
        run(["dataset", "render"])  # --out is required
    assert info.value.code == 2


def test_an_unknown_preset_is_an_input_error(tmp_path: Path, small_set: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["grounding", "eval", "--images", str(small_set), "--preset", "nope",
                "--cache", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "'nope' is not one of default, calibrated" in err and "Traceback" not in err


def test_an_oversized_image_is_an_input_error_naming_it(tmp_path: Path, small_set: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    import cv2
    import numpy as np

    d = tmp_path / "big"
    d.mkdir()
    data = bytearray(cv2.imencode(".png", np.zeros((8, 8, 3), np.uint8))[1].tobytes())
    data[16:24] = (10000).to_bytes(4, "big") * 2  # a 10000 x 10000 header
    (d / "huge.png").write_bytes(bytes(data))
    (d / "labels.csv").write_text("file,colour\nhuge.png,red\n")
    assert run(["grounding", "eval", "--images", str(d), "--cache", str(tmp_path / "c")]) == 1
    err = capsys.readouterr().err
    assert "huge.png" in err and "10000 x 10000 pixels, over the limit" in err
    assert "Traceback" not in err
