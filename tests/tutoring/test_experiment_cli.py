"""``dsttr experiment`` and ``dsttr train-policy`` end to end, with the real dialogue on the
cached built-in features (tiny folds), and their one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tutoring.cli import main
from tutoring.experiment import StudyResult


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--conditions", "L+UC"], "unknown condition 'L+UC'"),
        (["--policy", "no-such-policy.json"], "no-such-policy.json"),
        (["--folds", "0"], "--folds must be at least 1"),
        (["--train", "600"], "--train 600 must be between 1 and 599"),
        (["--eta0", "0"], "--eta0 must be a finite number > 0, got 0.0"),
        (["--eta0", "-0.5"], "--eta0 must be a finite number > 0"),
        (["--eta0", "nan"], "--eta0 must be a finite number > 0"),
    ],
)
def test_bad_input_is_one_line_and_exit_1(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str], message: str
) -> None:
    code, out, err = run(capsys, "experiment", "--out", str(tmp_path), *argv)
    assert code == 1 and out == ""
    assert err.startswith("error: ") and message in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


@pytest.mark.parametrize("rate", ["0", "-1", "inf"])
def test_train_policy_rejects_a_bad_eta0(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, rate: str
) -> None:
    policy = tmp_path / "p.json"
    code, out, err = run(capsys, "train-policy", "--eta0", rate, "--out", str(policy))
    assert code == 1 and out == "" and not policy.exists()
    assert err.startswith("error: --eta0 must be a finite number > 0")
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("command", ["experiment", "train-policy"])
def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str], command: str) -> None:
    for bad in (
        ["--folds" if command == "experiment" else "--episodes", "many"],
        ["--eta0", "fast"],
    ):
        with pytest.raises(SystemExit) as exc:
            main([command, *bad])
        assert exc.value.code == 2
    capsys.readouterr()


def test_policy_of_another_eta0_warns_but_does_not_fail(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from tutoring.experiment import classifier_settings, save_policy
    from tutoring.policy import AdaptiveThreshold, SarsaSettings

    policy = tmp_path / "p.json"
    save_policy(
        AdaptiveThreshold.from_array(np.zeros(SarsaSettings().shape)),
        policy,
        classifier_settings(1.0),
    )
    # --folds 0 stops the study before any dialogue, after the policy is read.
    argv = ["experiment", "--out", str(tmp_path), "--policy", str(policy), "--folds", "0"]
    code, _, err = run(capsys, *argv)
    lines = err.strip().splitlines()
    assert code == 1 and len(lines) == 2
    assert lines[0].startswith("warning: ") and "eta0 1.0 (here 0.5)" in lines[0]
    assert lines[1].startswith("error: --folds")
    code, _, err = run(capsys, *argv, "--eta0", "1.0")
    assert code == 1 and "warning" not in err  # the same rate: no warning


def test_quick_study_writes_results_anova_and_figures(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "study"
    argv = [
        "experiment",
        "--conditions",
        "L+UC+CD,T-UC-CD",
        "--folds",
        "2",
        "--train",
        "20",
        "--jobs",
        "1",
        "--out",
        str(out),
    ]
    code, text, err = run(capsys, *argv)
    assert code == 0, err
    assert "L+UC+CD" in text and "T-UC-CD" in text and "performance" in text
    assert "no factorial ANOVA" in text  # two conditions are not the 2x2x2 design
    assert "4/4" in err and "T-UC-CD fold 1: accuracy" in err  # the progress bar
    for name in ("results.json", "folds.jsonl", "anova.txt", "fig6.png", "fig6.pdf"):
        assert (out / name).is_file(), name
    r = StudyResult.load(out / "results.json")
    assert r.arm_names == ("L+UC+CD", "T-UC-CD")
    assert [len(c.seen) for c in r.curves("T-UC-CD")] == [3, 3]
    assert all(c.total_cost > 0 for a in r.arm_names for c in r.curves(a))

    # Rerun: everything comes from the journal, nothing is run again.
    code, text2, err2 = run(capsys, *argv, "--json")
    assert code == 0 and err2 == ""
    d = json.loads(text2)
    assert [row["arm"] for row in d["summary"]] == ["L+UC+CD", "T-UC-CD"]
    assert StudyResult.load(out / "results.json") == r


def test_train_policy_then_adaptive_arm(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    policy = tmp_path / "policy.json"
    code, text, err = run(
        capsys,
        "train-policy",
        "--episodes",
        "2",
        "--train",
        "20",
        "--eta0",
        "1.0",
        "--out",
        str(policy),
        "--json",
    )
    assert code == 0, err
    d = json.loads(text)
    assert d["episodes"] == 2 and policy.is_file() and len(d["rewards"]) == 2
    assert d["eta0"] == 1.0 and json.loads(policy.read_text())["classifiers"]["eta0"] == 1.0
    code, text, err = run(
        capsys,
        "experiment",
        "--conditions",
        "L+UC+CD",
        "--folds",
        "2",
        "--train",
        "20",
        "--jobs",
        "1",
        "--policy",
        str(policy),
        "--out",
        str(tmp_path / "s"),
        "--no-figures",
    )
    assert code == 0, err
    assert err.startswith("warning: ") and "eta0 1.0 (here 0.5)" in err  # trained at 1.0
    assert "L+UC(adaptive)+CD" in text
    assert "Constant vs adaptive" in text or "constant vs adaptive" in text
