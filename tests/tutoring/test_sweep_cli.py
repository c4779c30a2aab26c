"""``dsttr sweep`` end to end (tiny folds, real dialogues) and its one-line errors."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from tutoring.cli import main

TINY = ["--folds", "1", "--train", "10", "--step", "5", "--jobs", "1"]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("argv, message", [
    ([], "nothing to sweep"),
    (["--set", "eta0=1,fast"], "setting eta0: 'fast' is not a finite number (see --set eta0=...)"),
    (["--set", "colour=a,b"], "unknown setting 'colour'"),
    (["--set", "eta0=1,2", "--conditions", "L+UC(adaptive)+CD"], "(see --policy)"),
])
def test_bad_input_is_one_line(capsys: pytest.CaptureFixture[str], tmp_path: Path,
                               argv: list[str], message: str) -> None:
    code, out, err = run(capsys, "sweep", "--out", str(tmp_path), *TINY, *argv)
    assert code == 1 and out == "" and len(err.strip().splitlines()) == 1
    assert err.startswith("error: ") and message in err


def test_a_sweep_writes_sweep_csv_and_resumes(capsys: pytest.CaptureFixture[str],
                                              tmp_path: Path) -> None:
    argv = ["sweep", "--set", "positive=0.8,0.95", "--set", "negatives=category",
            "--conditions", "L+UC+CD,T-UC-CD", "--out", str(tmp_path), *TINY]
    code, _, err = run(capsys, *argv)
    assert code == 0, err
    with (tmp_path / "sweep.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["positive"], r["condition"]) for r in rows] == [
        ("0.8", "L+UC+CD"), ("0.8", "T-UC-CD"), ("0.95", "L+UC+CD"), ("0.95", "T-UC-CD")]
    assert all(float(r["cost"]) > 0 for r in rows)
    doc = json.loads((tmp_path / "sweep.json").read_text())
    assert "negatives='category'" in doc["points"][0]["study"]["classifiers"]
    code, text2, err2 = run(capsys, *argv, "--json")
    assert code == 0 and err2 == ""  # all from the journal
    assert json.loads(text2)["rows"][0][0] == "0.8"


@pytest.mark.slow
def test_a_sweep_on_a_local_dask_cluster(capsys: pytest.CaptureFixture[str],
                                         tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    argv = ["sweep", "--set", "seed=0,1", "--conditions", "T+UC+CD", "--folds", "1",
            "--train", "6", "--step", "3", "--jobs", "1"]
    code, _, err = run(capsys, *argv, "--out", str(tmp_path / "local"))
    assert code == 0, err
    code, _, err = run(capsys, *argv, "--dask-local", "2", "--out", str(tmp_path / "dask"))
    assert code == 0, err
    assert (tmp_path / "local" / "sweep.csv").read_text() == \
        (tmp_path / "dask" / "sweep.csv").read_text()
