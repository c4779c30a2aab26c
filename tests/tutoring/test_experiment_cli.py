"""``dsttr experiment`` and ``dsttr train-policy`` end to end, with the real dialogue on the
cached built-in features (tiny folds), and their one-line errors."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from grounding.classifiers import DEFAULT_SETTINGS
from tutoring.cli import main
from tutoring.experiment import StudyResult

ROOT = Path(__file__).resolve().parents[2]
TINY = ["--folds", "2", "--train", "10", "--step", "5", "--jobs", "1", "--no-figures"]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_error(code: int, out: str, err: str) -> str:
    assert code == 1 and out == "", err
    assert err.startswith("error: ") and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    return err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--conditions", "L+UC"], "unknown condition 'L+UC'"),
        (["--conditions", "all,L+UC(adaptive)+CD"],
         "needs a trained threshold policy (see --policy)"),
        (["--policy", "no-such-policy.json"], "no-such-policy.json"),
        (["--folds", "0"], "folds must be at least 1, got 0 (see --folds)"),
        (["--train", "600"], "train 600 must be between 1 and 599 for 600 images (see --train)"),
        (["--eta0", "0"], "eta0 must be a finite number > 0, got 0.0 (see --eta0)"),
        (["--eta0", "nan"], "eta0 must be a finite number > 0"),
        (["--set", "negatives=some"], "negatives 'some' is not one of"),
        (["--set", "colour=red"], "unknown setting 'colour'"),
        (["--set", "eta0"], "'eta0' is not NAME=VALUE (see --set)"),
        (["--positive-thresholds", "0.7,x"], "'x' is not a finite number"),
        (["--positive-thresholds", "0.7,1.5"], "in [0, 1], got 1.5 (see --positive-thresholds)"),
        (["--learner", "nowhere:X"],
         "cannot import 'nowhere' (No module named 'nowhere') (see --learner)"),
        (["--tutor", "tutoring.learner:Learner"], "is not a tutor: it lacks order"),
        (["--images", "/no/such/folder"], "not a folder"),
        (["--grammar", "/no/such/grammar"], "/no/such/grammar"),
    ],
)
def test_bad_input_is_one_line_and_exit_1(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str], message: str
) -> None:
    err = one_error(*run(capsys, "experiment", "--out", str(tmp_path / "o"), *TINY, *argv))
    assert message in err


def test_an_out_that_is_a_file_or_not_writable_is_rejected(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    err = one_error(*run(capsys, "experiment", "--out", str(f), *TINY))
    assert "exists and is not a folder (see --out)" in err
    err = one_error(*run(capsys, "experiment", "--out", str(f / "sub"), *TINY))
    assert "cannot write to" in err
    err = one_error(*run(capsys, "train-policy", "--out", str(tmp_path), "--episodes", "1"))
    assert "is a folder, not a file" in err


@pytest.mark.parametrize("command", ["experiment", "train-policy", "sweep"])
def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str], command: str) -> None:
    for bad in (["--train", "many"], ["--eta0", "fast"],
                ["--scheduler", "tcp://h:1", "--dask-local", "2"]):
        if command == "train-policy" and bad[0] == "--scheduler":
            continue
        with pytest.raises(SystemExit) as exc:
            main([command, "--out", "x", *bad])
        assert exc.value.code == 2
    capsys.readouterr()


def test_policy_of_another_eta0_warns_but_does_not_fail(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from tutoring.policy import AdaptiveThreshold, SarsaSettings
    from tutoring.settings import classifier_settings
    from tutoring.training import save_policy

    policy = tmp_path / "p.json"
    save_policy(AdaptiveThreshold.from_array(np.zeros(SarsaSettings().shape)), policy,
                classifier_settings(1.0))
    argv = ["experiment", "--out", str(tmp_path), "--policy", str(policy), "--folds", "0"]
    code, _, err = run(capsys, *argv)
    lines = err.strip().splitlines()
    assert code == 1 and len(lines) == 2
    assert lines[0].startswith("warning: ") and f"eta0 1.0 (here {DEFAULT_SETTINGS.eta0})" in lines[0]
    assert lines[1].startswith("error: folds")
    code, _, err = run(capsys, *argv, "--eta0", "1.0")
    assert code == 1 and "warning" not in err  # the same rate: no warning


def test_a_study_writes_every_file_and_resumes(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "study"
    argv = ["experiment", "--conditions", "L+UC+CD,T-UC-CD", "--folds", "2", "--train", "20",
            "--jobs", "1", "--out", str(out)]
    code, text, err = run(capsys, *argv)
    assert code == 0, err
    assert "L+UC+CD" in text and "T-UC-CD" in text and "performance" in text
    assert "no factorial ANOVA" in text  # two conditions are not the 2x2x2 design
    assert "4/4" in err and "T-UC-CD fold 1: accuracy" in err  # the progress bar
    for name in ("results.json", "folds.jsonl", "steps.csv", "summary.csv", "anova.csv",
                 "anova.txt", "dialogues.txt", "fig6.png", "fig6.pdf"):
        assert (out / name).is_file(), name
    r = StudyResult.load(out / "results.json")
    assert r.arm_names == ("L+UC+CD", "T-UC-CD")
    assert [len(c.seen) for c in r.curves("T-UC-CD")] == [3, 3]
    with (out / "steps.csv").open() as fh:
        steps = list(csv.DictReader(fh))
    assert len(steps) == 2 * 2 * 3 and steps[-1]["condition"] == "T-UC-CD"
    dialogues = (out / "dialogues.txt").read_text()
    assert "== L+UC+CD, fold 0, dialogue 1 of 20" in dialogues and "T: " in dialogues
    # Rerun: everything comes from the journal, nothing is run again.
    code, text2, err2 = run(capsys, *argv, "--json")
    assert code == 0 and err2 == ""
    d = json.loads(text2)
    assert [row["arm"] for row in d["summary"]] == ["L+UC+CD", "T-UC-CD"]
    assert StudyResult.load(out / "results.json") == r


def test_conditions_all_with_the_adaptive_arm(capsys: pytest.CaptureFixture[str],
                                              tmp_path: Path) -> None:
    policy = tmp_path / "policy.json"
    code, text, err = run(capsys, "train-policy", "--episodes", "2", "--train", "10",
                          "--eta0", "1.0", "--out", str(policy), "--json")
    assert code == 0, err
    d = json.loads(text)
    assert d["episodes"] == 2 and policy.is_file() and len(d["rewards"]) == 2
    assert d["eta0"] == 1.0 and json.loads(policy.read_text())["classifiers"]["eta0"] == 1.0
    code, text, err = run(capsys, "experiment", "--conditions", "all,L+UC(adaptive)+CD",
                          "--policy", str(policy), "--out", str(tmp_path / "s"), *TINY,
                          "--folds", "1", "--json")
    assert code == 0, err
    assert err.startswith("warning: ") and f"eta0 1.0 (here {DEFAULT_SETTINGS.eta0})" in err  # trained at 1.0
    arms = [row["arm"] for row in json.loads(text)["summary"]]
    assert len(arms) == 9 and arms[-1] == "L+UC(adaptive)+CD"


def test_positive_thresholds_run_the_threshold_experiment(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code, text, err = run(capsys, "experiment", "--positive-thresholds", "0.7,0.95",
                          "--out", str(tmp_path), *TINY)
    assert code == 0, err
    assert "L+UC(0.7)+CD" in text and "L+UC(0.95)+CD" in text
    assert "Positive threshold" in text
    with (tmp_path / "anova.csv").open() as fh:
        assert any(r["effect"] == "Positive threshold" for r in csv.DictReader(fh))


def test_images_folder_with_a_bad_label(capsys: pytest.CaptureFixture[str],
                                        tmp_path: Path) -> None:
    from grounding.dataset import builtin_dataset

    ds = builtin_dataset()
    images = tmp_path / "images"
    images.mkdir()
    lines = ["file,colour,shape"]
    for f, (c, s) in list(zip(ds.files, ds.labels, strict=True))[:12]:
        (images / f).write_bytes((ds.root / f).read_bytes())
        lines.append(f"{f},{c},{'tri' if s == 'triangle' else s}")
    (images / "labels.csv").write_text("\n".join(lines) + "\n")
    err = one_error(*run(capsys, "experiment", "--images", str(images), "--out",
                         str(tmp_path / "o"), *TINY))
    assert "not in the lexicon as a shape word: 'tri'" in err and "(see --images)" in err
    (images / "labels.csv").write_text("\n".join(lines).replace(",tri", ",triangle") + "\n")
    code, _, err = run(capsys, "experiment", "--images", str(images), "--conditions",
                          "L-UC+CD", "--out", str(tmp_path / "o"), *TINY)
    assert code == 0, err
    r = StudyResult.load(tmp_path / "o" / "results.json")
    assert r.settings.images == str(images.resolve()) and r.settings.n_images == 12


def test_a_custom_tutor_from_the_docs(capsys: pytest.CaptureFixture[str],
                                      tmp_path: Path) -> None:
    spec = f"{ROOT}/examples/erring_tutor.py:ErringTutor"
    code, _, err = run(capsys, "experiment", "--tutor", spec, "--conditions", "T-UC+CD",
                       "--out", str(tmp_path), *TINY)
    assert code == 0, err
    r = StudyResult.load(tmp_path / "results.json")
    assert ":ErringTutor 1 " in r.settings.tutor


@pytest.mark.slow
def test_kill_and_resume_give_the_same_results(tmp_path: Path) -> None:
    argv = [sys.executable, "-m", "tutoring.cli", "experiment", "--conditions",
            "L+UC+CD,T+UC-CD", "--folds", "3", "--train", "30", "--step", "10", "--jobs", "1",
            "--no-figures", "--json"]
    killed = tmp_path / "killed"
    proc = subprocess.Popen([*argv, "--out", str(killed)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, cwd=ROOT)
    journal = killed / "folds.jsonl"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.is_file() and journal.read_text().count("\n") >= 2:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = journal.read_text().count("\n")
    assert 2 <= done < 6, "the study should be killed half-way"
    env = {**os.environ}
    resumed = subprocess.run([*argv, "--out", str(killed)], capture_output=True, text=True,
                             cwd=ROOT, env=env, check=False)
    assert resumed.returncode == 0, resumed.stderr
    fresh = subprocess.run([*argv, "--out", str(tmp_path / "fresh"), "--jobs", "2"],
                           capture_output=True, text=True, cwd=ROOT, env=env, check=False)
    assert fresh.returncode == 0, fresh.stderr
    assert StudyResult.load(killed / "results.json") == \
        StudyResult.load(tmp_path / "fresh" / "results.json")
