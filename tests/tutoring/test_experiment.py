"""The study runner: arms, plans, journaled folds, parallel determinism and resuming.

Most tests drive the runner with the test doubles of ``fakes`` (a learner on synthetic
features), so they test the runner's logic, not the dialogue's; ``test_real_*`` run the
real dialogue on the cached built-in features.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import attrs
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from grounding.dataset import split
from tests.tutoring.fakes import (
    FAKE,
    FakeCosts,
    FakeLearner,
    OtherFakeLearner,
    Recording,
    synthetic,
)
from tutoring.conditions import (
    CONDITIONS,
    Condition,
    ConstantThreshold,
    Thresholds,
)
from tutoring.experiment import (
    ADAPTIVE,
    Agents,
    Arm,
    ExperimentError,
    StudyResult,
    arms_for,
    conditions_from,
    fold_seed,
    plan_study,
    run_fold,
    run_plans,
    run_study,
)

DATA = synthetic()
L = Condition.parse("L+UC+CD")


def study(**kw: Any) -> StudyResult:
    kw.setdefault("conditions", (L, Condition.parse("T-UC-CD")))
    kw.setdefault("folds", 3)
    kw.setdefault("n_jobs", 1)
    kw.setdefault("n_train", 40)
    kw.setdefault("agents", FAKE)
    kw.setdefault("costs", FakeCosts())
    return run_study(data=DATA, step=10, **kw)


# ------------------------------------------------------------------------------ arms
def test_arm_names() -> None:
    assert Arm(L).name == "L+UC+CD"
    assert Arm(L, Recording()).name == "L+UC(adaptive)+CD"
    assert Arm(Condition.parse("T-UC-CD"), ConstantThreshold(0.8), tagged=True).name == \
        "T-UC(0.8)-CD"
    assert Arm(L, ConstantThreshold(0.8)).name == "L+UC+CD"  # one threshold: not tagged
    assert [a.name for a in arms_for(["L+UC+CD", "T-UC-CD"], Recording())] == [
        "L+UC+CD", "T-UC-CD", "L+UC(adaptive)+CD"]
    with pytest.raises(ValueError, match="unknown condition"):
        arms_for(["L+UC"])
    with pytest.raises(ExperimentError, match="twice"):
        arms_for(["L+UC+CD", "l+uc+cd"])


def test_positive_thresholds_make_one_arm_each_for_uc_conditions() -> None:
    arms = arms_for(["L+UC+CD", "L-UC+CD"], positives=(0.7, 0.9))
    assert [a.name for a in arms] == ["L+UC(0.7)+CD", "L+UC(0.9)+CD", "L-UC+CD"]
    assert [a.threshold for a in arms] == ["0.7", "0.9", "0.7"]
    with pytest.raises(ExperimentError, match="in \\[0, 1\\]") as err:
        arms_for(["L+UC+CD"], positives=(0.7, 1.5))
    assert err.value.setting == "positive"


def test_conditions_accept_all_mixed_with_the_adaptive_arm() -> None:
    names, adaptive = conditions_from("all", None)
    assert names == [c.name for c in CONDITIONS] and not adaptive
    names, adaptive = conditions_from("all, L+UC(adaptive)+CD", Recording())
    assert len(names) == 8 and adaptive
    assert conditions_from("T-UC-CD,all", None)[0][0] == "T-UC-CD"  # no repeats
    assert conditions_from(ADAPTIVE, Recording()) == ([], True)
    with pytest.raises(ExperimentError, match="needs a trained threshold policy") as err:
        conditions_from("L+UC+CD,L+UC(adaptive)+CD", None)
    assert err.value.setting == "policy"
    with pytest.raises(ExperimentError, match="twice"):
        conditions_from("L+UC+CD,L+UC+CD", None)


def test_all_eight_conditions_by_default_names() -> None:
    assert tuple(a.name for a in arms_for(CONDITIONS)) == tuple(c.name for c in CONDITIONS)


def test_policy_key_depends_on_the_policy_state() -> None:
    assert Arm(L, ConstantThreshold(0.8)).policy_key() != Arm(L).policy_key()
    assert Arm(L).policy_key() == Arm(L, ConstantThreshold(0.9)).policy_key()


# ------------------------------------------------------------------------------ run_study
def test_study_runs_every_arm_and_fold_on_the_same_splits() -> None:
    r = study()
    assert r.arm_names == ("L+UC+CD", "T-UC-CD")
    assert len(r.folds) == 6 and len(r.curves("L+UC+CD")) == 3
    assert [f.seed for f in r.fold_results("L+UC+CD")] == [fold_seed(0, k) for k in range(3)]
    assert [f.seed for f in r.fold_results("L+UC+CD")] == [
        f.seed for f in r.fold_results("T-UC-CD")]
    train, test = split(len(DATA), 40, fold_seed(0, 1))
    assert r.curves("L+UC+CD")[1] == run_fold(
        L, DATA, train, test, seed=fold_seed(0, 1), costs=FakeCosts(), agents=FAKE)
    assert r.performance("T-UC-CD").shape == (3,)


def test_folds_differ_and_the_seed_matters() -> None:
    r = study()
    assert len(set(r.curves("L+UC+CD"))) == 3
    assert study(seed=1) != r


@pytest.mark.parametrize("jobs", [2, -1])
def test_parallel_equals_sequential(jobs: int) -> None:
    assert study(n_jobs=jobs) == study(n_jobs=1)


def test_more_folds_extend_fewer() -> None:
    few, more = study(folds=2), study(folds=3)
    assert set(few.folds) <= set(more.folds)


def test_adaptive_arm_gets_a_fresh_copy_of_its_policy_per_fold() -> None:
    p = Recording()
    r = study(conditions=arms_for([L], p), folds=2)
    assert p.seen == []  # the caller's policy is not trained by the study
    assert r.curves("L+UC(adaptive)+CD")[0].threshold[-1] == pytest.approx(0.8)


def test_base_threshold_is_a_study_setting() -> None:
    low = study(conditions=[L], folds=1, thresholds=Thresholds(base=0.1))
    assert low.settings.base == 0.1 and low != study(conditions=[L], folds=1)


def test_result_json_round_trips(tmp_path: Path) -> None:
    r = study()
    back = StudyResult.load(r.save(tmp_path / "r.json"))
    assert back == r
    assert back.versions["numpy"] == np.__version__
    d = json.loads((tmp_path / "r.json").read_text())
    assert d["summary"][0]["arm"] == "L+UC+CD" and d["settings"]["n_train"] == 40
    assert d["settings"]["learner"].startswith("tests.tutoring.fakes:FakeLearner")


def test_load_rejects_foreign_files(tmp_path: Path) -> None:
    (tmp_path / "x.json").write_text('{"format": "other"}')
    (tmp_path / "y.json").write_text("{not json")
    for name in ("x.json", "y.json", "missing.json"):
        with pytest.raises(ExperimentError):
            StudyResult.load(tmp_path / name)


def test_mean_curve_and_summary() -> None:
    r = study()
    m, cs = r.mean_curve("L+UC+CD"), r.curves("L+UC+CD")
    assert m.accuracy[-1] == pytest.approx(np.mean([c.accuracy[-1] for c in cs]))
    assert m.cost[-1] == pytest.approx(np.mean([c.cost[-1] for c in cs]))
    row = r.summary()[0]
    assert row["performance"] == pytest.approx(r.performance("L+UC+CD").mean())
    assert row["folds"] == 3


def test_study_rejects_bad_settings() -> None:
    with pytest.raises(ExperimentError, match="train") as err:
        study(n_train=len(DATA))
    assert err.value.setting == "train" and "--" not in str(err.value)
    with pytest.raises(ExperimentError, match="folds") as err:
        study(folds=0)
    assert err.value.setting == "folds"
    with pytest.raises(ExperimentError, match="no arm"):
        study(folds=1).curves("T+UC+CD")
    with pytest.raises(ExperimentError, match="step"):
        run_study([L], DATA, folds=1, n_train=40, step=0, agents=FAKE, costs=FakeCosts())


def test_fold_zero_keeps_sampled_dialogues() -> None:
    r = study(folds=2)
    f0, f1 = r.fold_results("L+UC+CD")
    assert [t.index for t in f0.transcripts] == [0, 1, 2, 20, 39] and f1.transcripts == ()
    assert all(t.turns == () and t.cost >= 0 for t in f0.transcripts)  # the fakes say nothing


# ------------------------------------------------------------------------------ journal
def test_resume_equals_uninterrupted(tmp_path: Path) -> None:
    journal = tmp_path / "folds.jsonl"
    calls: list[str] = []
    notes: list[str] = []
    study(folds=2, journal=journal)
    lines = journal.read_text().splitlines()
    assert len(lines) == 4
    # An interrupted run: the last fold's line was cut short.
    journal.write_text("\n".join(lines[:3]) + "\n" + lines[3][:25])
    resumed = study(folds=3, journal=journal, notice=notes.append,
                    progress=lambda f, d, t: calls.append(f.arm))
    assert len(calls) == 3  # the cut fold and the new fold of both arms
    assert resumed == study(folds=3)
    assert len(notes) == 1 and "1 line cut short or damaged" in notes[0]
    # the cut line left alone, the next lines start afresh: nothing more to run
    again: list[str] = []
    assert study(folds=3, journal=journal, progress=lambda f, d, t: again.append(f.arm)) == \
        resumed
    assert again == []


class _Interrupted(Exception):
    pass


@settings(max_examples=8, deadline=None)
@given(st.integers(1, 5))
def test_kill_after_any_fold_then_resume_gives_the_same_result(stop: int) -> None:
    import tempfile

    journal = Path(tempfile.mkdtemp()) / "folds.jsonl"

    def crash(f: Any, done: int, total: int) -> None:
        if done == stop:
            raise _Interrupted

    with pytest.raises(_Interrupted):
        study(journal=journal, progress=crash)
    assert len(journal.read_text().splitlines()) == stop
    assert study(journal=journal) == study()


def test_journal_of_other_settings_is_ignored(tmp_path: Path) -> None:
    journal = tmp_path / "folds.jsonl"
    study(folds=1, journal=journal)
    calls: list[int] = []
    study(folds=1, journal=journal, seed=5, progress=lambda f, d, t: calls.append(d))
    assert calls == [1, 2]


FAST = ClassifierSettings(eta0=2.0)


def _runs(journal: Path, **kw: Any) -> int:
    calls: list[int] = []
    study(folds=1, journal=journal, progress=lambda f, d, t: calls.append(d), **kw)
    return len(calls)


@pytest.mark.parametrize("change", [
    {"classifiers": FAST},
    {"classifiers": attrs.evolve(DEFAULT_SETTINGS, negatives="category")},
    {"thresholds": Thresholds(base=0.4)},
    {"agents": Agents(OtherFakeLearner, FAKE.tutor, FAKE.dialogue)},
    {"costs": FakeCosts(inform=2.0)},
])
def test_journal_key_holds_every_setting_and_component(tmp_path: Path,
                                                       change: dict[str, Any]) -> None:
    journal = tmp_path / "folds.jsonl"
    assert _runs(journal) == 2
    assert _runs(journal, **change) == 2  # nothing reused from the default's folds
    assert _runs(journal, **change) == 0 and _runs(journal) == 0  # each resumes its own


def test_journal_key_holds_the_data_and_its_source() -> None:
    a = plan_study([L], DATA, folds=1, n_train=40, agents=FAKE, costs=FakeCosts())
    other = synthetic(seed=1)
    b = plan_study([L], other, folds=1, n_train=40, agents=FAKE, costs=FakeCosts())
    assert a.settings.key() != b.settings.key()
    assert a.settings.images == "synthetic" and a.settings.grammar.startswith("english ")


def test_plans_sharing_folds_run_them_once() -> None:
    p = plan_study([L], DATA, folds=2, n_train=40, agents=FAKE, costs=FakeCosts())
    q = plan_study([L, Condition.parse("T-UC-CD")], DATA, folds=2, n_train=40, agents=FAKE,
                   costs=FakeCosts())
    calls: list[int] = []
    a, b = run_plans([p, q], progress=lambda f, d, t: calls.append(t))
    assert len(calls) == 4 and calls[-1] == 4  # L+UC+CD's two folds once
    assert a.folds == tuple(f for f in b.folds if f.arm == "L+UC+CD")


# ------------------------------------------------------------------------------ classifier settings
def test_study_learners_get_the_classifier_settings_and_the_result_records_them() -> None:
    got: list[ClassifierSettings] = []

    def learner(c: Condition, t: Thresholds, s: ClassifierSettings) -> FakeLearner:
        got.append(s)
        return FakeLearner(c, t, s)

    agents = Agents(learner, FAKE.tutor, FAKE.dialogue)
    r = run_study([L], DATA, folds=2, n_train=40, n_jobs=1, costs=FakeCosts(), agents=agents,
                  classifiers=FAST)
    assert got == [attrs.evolve(FAST, seed=fold_seed(0, k)) for k in range(2)]
    assert "eta0=2.0" in r.settings.classifiers
    assert r != study(conditions=[L], folds=2)  # the rate changes what is learned
    assert StudyResult.from_json(json.loads(json.dumps(r.to_json()))).settings == r.settings


# ------------------------------------------------------------------------------ the real thing
@pytest.fixture(scope="module")
def real_data() -> Any:
    from tutoring.studydata import load_study_data

    return load_study_data()


def test_real_fold(real_data: Any) -> None:
    train, test = split(len(real_data), 30, 0)
    c = run_fold(L, real_data, train, test, step=10)
    assert c.seen == (0, 10, 20, 30)
    assert c.cost[1] > 0 and c.updates[-1] > 0
    assert all(0.0 <= a <= 1.0 for a in c.accuracy)
    assert run_fold(L, real_data, train, test, step=10) == c  # a fresh learner each time


def test_real_study_keeps_transcripts_and_parallel_equals_sequential(real_data: Any) -> None:
    # Tutor initiative: the tutor's question order is the fold's only randomness.
    kw: dict[str, Any] = {"folds": 2, "n_train": 6, "step": 3}
    arms = [Condition.parse("T+UC+CD")]
    r = run_study(arms, real_data, n_jobs=1, **kw)
    assert run_study(arms, real_data, n_jobs=2, **kw) == r
    t = r.fold_results("T+UC+CD")[0].transcripts[0]
    assert t.index == 0 and t.turns[0][0] == "T" and t.turns[0][2][0].startswith("ask")
    assert t.cost == pytest.approx(sum(turn[3] for turn in t.turns))
