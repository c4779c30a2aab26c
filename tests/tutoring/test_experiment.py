"""The study runner: folds, curves, the result file, parallel determinism and resuming.

Most tests drive the runner with a small test double of one dialogue (``FAKE``: a learner
that asks, checks or trusts its classifiers by the thresholds, on synthetic features), so
they test the runner's logic and not Part A's; ``test_real_*`` run the real dialogue on the
cached built-in features.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import attrs
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSet, ClassifierSettings
from grounding.dataset import split
from grounding.learning import update
from tutoring.conditions import (
    CONDITIONS,
    Condition,
    ConstantThreshold,
    StepObservation,
    Thresholds,
)
from tutoring.experiment import (
    Agents,
    Arm,
    Curve,
    ExperimentError,
    StudyData,
    StudyResult,
    StudySettings,
    arms_for,
    classifier_settings,
    episode_seed,
    fold_seed,
    policy_classifiers,
    policy_mismatch,
    run_fold,
    run_study,
    save_policy,
    train_adaptive,
)

COLOURS = ("red", "blue", "green")
SHAPES = ("square", "circle")


@attrs.frozen
class FakeCosts:
    inform: float = 1.0
    ack: float = 0.25
    correct: float = 1.0


class FakeLearner:
    def __init__(
        self, condition: Condition, thresholds: Thresholds, settings: ClassifierSettings
    ) -> None:
        self.condition = condition
        self.thresholds = thresholds
        self.classifiers = ClassifierSet(settings)


@attrs.frozen
class FakeRecord:
    cost: float
    updates: int


def fake_dialogue(
    learner: FakeLearner,
    tutor: object,
    x: np.ndarray,
    truth: Mapping[str, str],
    *,
    costs: FakeCosts,
    rng: np.random.Generator,
) -> FakeRecord:
    """Per group: unknown -> the tutor informs; unsure -> the tutor confirms or corrects;
    sure (+UC, over the positive threshold) -> no tutoring, no learning."""
    cs, th = learner.classifiers, learner.thresholds
    cost, learned = 0.0, []
    for group, word in truth.items():
        cs.set_category(word, group)
        known = [w for w in cs.in_category(group) if w in cs]
        best, p = None, 0.0
        if known:
            d = cs.degrees(np.atleast_2d(x), known)[0]
            best, p = known[int(d.argmax())], float(d.max())
        if best is None or (learner.condition.uncertainty and p < th.base):
            cost += costs.inform
        elif learner.condition.uncertainty and p >= th.positive:
            continue
        else:
            cost += costs.ack if best == word else costs.correct
        cost += 0.5 if learner.condition.initiative == "tutor" else 0.0
        cost += 0.0 if learner.condition.context_dependent else 0.25
        learned.append(word)
    ups = update(cs, x, learned)
    return FakeRecord(cost, len(ups))


FAKE = Agents(FakeLearner, object, fake_dialogue)


def synthetic(n: int = 120, seed: int = 0) -> StudyData:
    rng = np.random.default_rng(seed)
    labels = tuple((COLOURS[i % 3], SHAPES[(i // 3) % 2]) for i in range(n))
    centre = {w: rng.normal(0, 1, 8) for w in COLOURS + SHAPES}
    X = np.array(
        [np.concatenate([centre[c], centre[s]]) + rng.normal(0, 0.4, 16) for c, s in labels]
    )
    return StudyData(X.astype(np.float32), labels)


DATA = synthetic()
L = Condition.parse("L+UC+CD")


@attrs.define
class Recording:
    """A policy that lowers the threshold every step and remembers what it saw."""

    seen: list[StepObservation] = attrs.field(factory=list)

    def start(self) -> float:
        return 0.95

    def next(self, obs: StepObservation) -> float:
        self.seen.append(obs)
        return obs.threshold - 0.05


def fold(condition: Condition = L, **kw: Any) -> Curve:
    train, test = split(len(DATA), 40, 1)
    kw.setdefault("costs", FakeCosts())
    return run_fold(condition, DATA, train, test, agents=FAKE, **kw)


# ------------------------------------------------------------------------------ run_fold
def test_curve_has_a_starting_point_and_one_point_per_step() -> None:
    c = fold(step=10)
    assert c.seen == (0, 10, 20, 30, 40)
    assert c.accuracy[0] == 0.0 and c.cost[0] == 0.0 and c.updates[0] == 0
    assert all(b >= a for a, b in zip(c.cost, c.cost[1:], strict=False))  # cumulative
    assert c.threshold == (0.9,) * 5
    assert c.accuracy[-1] > 0.5  # the fake learner does learn the synthetic concepts


def test_last_step_may_be_short() -> None:
    assert fold(step=15).seen == (0, 15, 30, 40)


def test_policy_sees_every_step_and_sets_the_next_threshold() -> None:
    p = Recording()
    c = fold(policy=p)
    assert [o.seen for o in p.seen] == [10, 20, 30, 40]
    assert [round(o.threshold, 6) for o in p.seen] == [0.95, 0.9, 0.85, 0.8]
    assert [round(t, 6) for t in c.threshold] == [0.95, 0.95, 0.9, 0.85, 0.8]
    for k, o in enumerate(p.seen, start=1):
        assert o.accuracy == c.accuracy[k]
        assert o.delta_accuracy == pytest.approx(c.accuracy[k] - c.accuracy[k - 1])
        assert o.cost == pytest.approx(c.cost[k] - c.cost[k - 1])


def test_a_lower_threshold_costs_the_tutor_less() -> None:
    assert (
        fold(policy=ConstantThreshold(0.55)).total_cost
        < fold(policy=ConstantThreshold(0.99)).total_cost
    )


def test_every_fold_starts_a_fresh_learner() -> None:
    assert fold() == fold()


def test_performance_is_the_gradient_from_first_to_last_point() -> None:
    c = fold()
    assert c.performance == pytest.approx(
        (c.accuracy[-1] - c.accuracy[0]) / (c.cost[-1] - c.cost[0])
    )
    flat = Curve((0, 10), (0.0, 0.0), (0.0, 0.0), (0.9, 0.9), (0, 0))
    assert flat.performance == 0.0


def test_bad_step_is_rejected() -> None:
    with pytest.raises(ExperimentError, match="step"):
        fold(step=0)


@given(st.lists(st.tuples(st.floats(0, 1), st.floats(0, 50)), min_size=1, max_size=8))
def test_curve_json_round_trips(points: list[tuple[float, float]]) -> None:
    c = Curve(
        range(len(points)),
        [a for a, _ in points],
        np.cumsum([b for _, b in points]),
        [0.9] * len(points),
        range(len(points)),
    )
    assert Curve.from_json(json.loads(json.dumps(c.to_json()))) == c


def test_curve_series_must_have_equal_lengths() -> None:
    with pytest.raises(ExperimentError):
        Curve((0, 10), (0.0,), (0.0, 1.0), (0.9, 0.9), (0, 1))


# ------------------------------------------------------------------------------ arms
def test_arm_names() -> None:
    assert Arm(L).name == "L+UC+CD"
    assert Arm(L, Recording()).name == "L+UC(adaptive)+CD"
    assert Arm(Condition.parse("T-UC-CD"), ConstantThreshold(0.8)).name == "T-UC(0.8)-CD"
    assert [a.name for a in arms_for(["L+UC+CD", "T-UC-CD"], Recording())] == [
        "L+UC+CD",
        "T-UC-CD",
        "L+UC(adaptive)+CD",
    ]
    with pytest.raises(ValueError, match="unknown condition"):
        arms_for(["L+UC"])
    with pytest.raises(ExperimentError, match="twice"):
        arms_for(["L+UC+CD", "l+uc+cd"])


# ------------------------------------------------------------------------------ run_study
def study(**kw: Any) -> StudyResult:
    kw.setdefault("conditions", (L, Condition.parse("T-UC-CD")))
    kw.setdefault("folds", 3)
    kw.setdefault("n_jobs", 1)
    kw.setdefault("n_train", 40)
    return run_study(data=DATA, step=10, costs=FakeCosts(), agents=FAKE, **kw)


def test_study_runs_every_arm_and_fold_on_the_same_splits() -> None:
    r = study()
    assert r.arm_names == ("L+UC+CD", "T-UC-CD")
    assert len(r.folds) == 6 and len(r.curves("L+UC+CD")) == 3
    assert [f.seed for f in r.fold_results("L+UC+CD")] == [fold_seed(0, k) for k in range(3)]
    assert [f.seed for f in r.fold_results("L+UC+CD")] == [
        f.seed for f in r.fold_results("T-UC-CD")
    ]
    train, test = split(len(DATA), 40, fold_seed(0, 1))
    assert r.curves("L+UC+CD")[1] == run_fold(
        L, DATA, train, test, seed=fold_seed(0, 1), costs=FakeCosts(), agents=FAKE
    )
    assert r.performance("T-UC-CD").shape == (3,)


def test_folds_differ_and_the_seed_matters() -> None:
    r = study()
    assert len(set(r.curves("L+UC+CD"))) == 3
    assert study(seed=1) != r


def test_parallel_equals_sequential() -> None:
    assert study(n_jobs=2) == study(n_jobs=1)


def test_more_folds_extend_fewer() -> None:
    few, more = study(folds=2), study(folds=3)
    assert set(few.folds) <= set(more.folds)


def test_adaptive_arm_gets_a_fresh_copy_of_its_policy_per_fold() -> None:
    p = Recording()
    r = study(conditions=arms_for([L], p), folds=2)
    assert p.seen == []  # the caller's policy is not trained by the study
    assert r.curves("L+UC(adaptive)+CD")[0].threshold[-1] == pytest.approx(0.8)


def test_result_json_round_trips(tmp_path: Path) -> None:
    r = study()
    back = StudyResult.load(r.save(tmp_path / "r.json"))
    assert back == r
    assert back.versions["numpy"] == np.__version__
    d = json.loads((tmp_path / "r.json").read_text())
    assert d["summary"][0]["arm"] == "L+UC+CD" and d["settings"]["n_train"] == 40


def test_load_rejects_foreign_files(tmp_path: Path) -> None:
    (tmp_path / "x.json").write_text('{"format": "other"}')
    (tmp_path / "y.json").write_text("{not json")
    for name in ("x.json", "y.json", "missing.json"):
        with pytest.raises(ExperimentError):
            StudyResult.load(tmp_path / name)


def test_resume_equals_uninterrupted(tmp_path: Path) -> None:
    journal = tmp_path / "folds.jsonl"
    calls: list[str] = []
    study(folds=2, journal=journal)
    lines = journal.read_text().splitlines()
    assert len(lines) == 4
    # An interrupted run: the last fold's line was cut short.
    journal.write_text("\n".join(lines[:3]) + "\n" + lines[3][:25])
    resumed = study(folds=3, journal=journal, progress=lambda f, d, t: calls.append(f.arm))
    assert len(calls) == 3  # the cut fold and the new fold of both arms
    assert resumed == study(folds=3)


def test_journal_of_other_settings_is_ignored(tmp_path: Path) -> None:
    journal = tmp_path / "folds.jsonl"
    study(folds=1, journal=journal)
    calls: list[int] = []
    study(folds=1, journal=journal, seed=5, progress=lambda f, d, t: calls.append(d))
    assert calls == [1, 2]


def test_mean_curve_and_summary() -> None:
    r = study()
    m, cs = r.mean_curve("L+UC+CD"), r.curves("L+UC+CD")
    assert m.accuracy[-1] == pytest.approx(np.mean([c.accuracy[-1] for c in cs]))
    assert m.cost[-1] == pytest.approx(np.mean([c.cost[-1] for c in cs]))
    row = r.summary()[0]
    assert row["performance"] == pytest.approx(r.performance("L+UC+CD").mean())
    assert row["folds"] == 3


def test_study_rejects_bad_settings() -> None:
    with pytest.raises(ExperimentError, match="train"):
        study(n_train=len(DATA))
    with pytest.raises(ExperimentError, match="folds"):
        study(folds=0)
    with pytest.raises(ExperimentError, match="no arm"):
        study(folds=1).curves("T+UC+CD")


def test_all_eight_conditions_by_default_names() -> None:
    assert tuple(a.name for a in arms_for(CONDITIONS)) == tuple(c.name for c in CONDITIONS)


# ------------------------------------------------------------------------------ classifier settings
FAST = ClassifierSettings(eta0=2.0)


def recording_agents() -> tuple[Agents, list[ClassifierSettings]]:
    """FAKE, but every learner made records the classifier settings it was given."""
    got: list[ClassifierSettings] = []

    def learner(c: Condition, t: Thresholds, s: ClassifierSettings) -> FakeLearner:
        got.append(s)
        return FakeLearner(c, t, s)

    return Agents(learner, object, fake_dialogue), got


def test_fold_learner_gets_the_classifier_settings_with_the_fold_seed() -> None:
    agents, got = recording_agents()
    train, test = split(len(DATA), 40, 1)
    run_fold(L, DATA, train, test, seed=7, costs=FakeCosts(), agents=agents, classifiers=FAST)
    run_fold(L, DATA, train, test, seed=7, costs=FakeCosts(), agents=agents)
    assert got == [attrs.evolve(FAST, seed=7), attrs.evolve(DEFAULT_SETTINGS, seed=7)]


def test_study_learners_get_the_classifier_settings_and_the_result_records_them() -> None:
    agents, got = recording_agents()
    r = run_study(
        [L],
        DATA,
        folds=2,
        n_train=40,
        n_jobs=1,
        costs=FakeCosts(),
        agents=agents,
        classifiers=FAST,
    )
    assert got == [attrs.evolve(FAST, seed=fold_seed(0, k)) for k in range(2)]
    assert "eta0=2.0" in r.settings.classifiers
    assert r != study(conditions=[L], folds=2)  # the rate changes what is learned
    assert StudyResult.from_json(json.loads(json.dumps(r.to_json()))).settings == r.settings


def test_journal_does_not_resume_folds_of_other_classifier_settings(tmp_path: Path) -> None:
    journal = tmp_path / "folds.jsonl"
    study(folds=1, journal=journal)
    calls: list[int] = []
    fast = study(
        folds=1, journal=journal, classifiers=FAST, progress=lambda f, d, t: calls.append(d)
    )
    assert calls == [1, 2] and fast == study(folds=1, classifiers=FAST)
    again: list[int] = []
    study(folds=1, journal=journal, classifiers=FAST, progress=lambda f, d, t: again.append(d))
    study(folds=1, journal=journal, progress=lambda f, d, t: again.append(d))
    assert again == []  # each setting resumes its own folds


def test_default_classifiers_keep_the_journal_key_of_before() -> None:
    # Journals written before the setting existed (all with the default) still resume.
    s = StudySettings(100, 50, 10, 0, "x", "c")
    assert s.key() == StudySettings(100, 50, 10, 0, "x", "c", s.classifiers).key()
    assert s.key() == hashlib.sha1(repr((100, 50, 10, 0, "x", "c")).encode()).hexdigest()[:16]
    assert StudySettings(100, 50, 10, 0, "x", "c", "eta0=2.0").key() != s.key()


def test_classifier_settings_validates_eta0() -> None:
    assert classifier_settings() == DEFAULT_SETTINGS
    assert classifier_settings(1.4) == attrs.evolve(DEFAULT_SETTINGS, eta0=1.4)
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ExperimentError, match="eta0"):
            classifier_settings(bad)
    with pytest.raises(ExperimentError, match="eta0"):
        study(folds=1, classifiers=ClassifierSettings(eta0=float("inf")))


def test_train_adaptive_uses_and_records_the_classifier_settings(tmp_path: Path) -> None:
    agents, got = recording_agents()
    path = tmp_path / "policy.json"
    trained = train_adaptive(
        DATA,
        episodes=2,
        n_train=40,
        costs=FakeCosts(),
        agents=agents,
        checkpoint=path,
        checkpoint_every=1,
        classifiers=FAST,
    )
    assert got == [attrs.evolve(FAST, seed=episode_seed(0, i)) for i in range(2)]
    from tutoring.policy import AdaptiveThreshold

    assert AdaptiveThreshold.load(path) == trained.policy  # still a policy file
    assert policy_classifiers(path) == attrs.evolve(FAST, seed=0)
    assert policy_mismatch(path, FAST) is None
    warning = policy_mismatch(path, DEFAULT_SETTINGS)
    assert warning is not None and "eta0 2.0 (here 0.5)" in warning


def test_a_policy_file_without_a_record_was_trained_with_the_default(tmp_path: Path) -> None:
    from tutoring.policy import AdaptiveThreshold, SarsaSettings

    p = AdaptiveThreshold.from_array(np.zeros(SarsaSettings().shape))
    p.save(tmp_path / "old.json")
    assert policy_classifiers(tmp_path / "old.json") == DEFAULT_SETTINGS
    assert policy_mismatch(tmp_path / "old.json", DEFAULT_SETTINGS) is None
    save_policy(p, tmp_path / "new.json", classifier_settings(1.0))
    assert AdaptiveThreshold.load(tmp_path / "new.json") == p
    assert policy_classifiers(tmp_path / "new.json").eta0 == 1.0


# ------------------------------------------------------------------------------ the real thing
@pytest.fixture(scope="module")
def real_data() -> StudyData:
    from tutoring.experiment import load_study_data

    return load_study_data()


def test_real_data_is_the_builtin_set(real_data: StudyData) -> None:
    assert real_data.X.shape == (600, 1280) and real_data.groups == ("color", "shape")
    assert {c for c, _ in real_data.labels} == {"black", "blue", "green", "orange", "purple", "red"}
    assert {s for _, s in real_data.labels} == {"circle", "square", "triangle"}


def test_real_fold(real_data: StudyData) -> None:
    train, test = split(len(real_data), 30, 0)
    c = run_fold(L, real_data, train, test, step=10)
    assert c.seen == (0, 10, 20, 30)
    assert c.cost[1] > 0 and c.updates[-1] > 0
    assert all(0.0 <= a <= 1.0 for a in c.accuracy)
    assert run_fold(L, real_data, train, test, step=10) == c  # a fresh learner each time


@pytest.mark.slow
def test_real_study_parallel_equals_sequential(real_data: StudyData) -> None:
    # Tutor initiative: the tutor's question order is the fold's only randomness.
    kw: dict[str, Any] = {"folds": 2, "n_train": 6, "step": 3}
    arms = [Condition.parse("T+UC+CD")]
    assert run_study(arms, real_data, n_jobs=2, **kw) == run_study(arms, real_data, n_jobs=1, **kw)
