"""Extension points: loading a learner or tutor by name, its identity, and the two
examples of docs/extending.md running in real folds."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from grounding.dataset import split
from tutoring.components import (
    ComponentError,
    LearnerAgent,
    TutorAgent,
    identify,
    load_component,
    make_tutor,
)
from tutoring.conditions import Condition, Thresholds
from tutoring.experiment import plan_study, run_fold
from tutoring.fold import real_agents
from tutoring.learner import Learner
from tutoring.tutor import Tutor

ROOT = Path(__file__).resolve().parents[2]
ERRING = f"{ROOT}/examples/erring_tutor.py:ErringTutor"
JOINT = f"{ROOT}/examples/joint_check_learner.py:JointCheckLearner"


def test_the_package_components_keep_the_protocols() -> None:
    learner = Learner(Condition.parse("L+UC+CD"))
    assert isinstance(learner, LearnerAgent) and isinstance(Tutor(), TutorAgent)
    assert load_component("tutoring.tutor:Tutor", "tutor") is Tutor


@pytest.mark.parametrize("spec, kind, message", [
    ("tutoring.tutor", "tutor", "not of the form module:Class"),
    ("no_such_module_here:X", "tutor", "cannot import 'no_such_module_here'"),
    ("tutoring.tutor:Nope", "tutor", "has no 'Nope'"),
    ("tutoring.tutor:ATTRIBUTES", "tutor", "is not a class"),
    ("tutoring.tutor:Tutor", "learner", "is not a learner: it lacks learn"),
    ("missing/file.py:X", "learner", "no such file"),
])
def test_bad_components_are_one_error(spec: str, kind: Any, message: str) -> None:
    with pytest.raises(ComponentError, match=message) as err:
        load_component(spec, kind)
    assert err.value.setting == kind


def test_identity_names_version_and_code() -> None:
    a, b = identify(Learner), identify(load_component(JOINT, "learner"))
    assert a.name == "tutoring.learner:Learner" and a.code
    assert b.name.endswith(":JointCheckLearner") and b.version == "1"
    assert a != b and identify(Learner) == a


def test_a_file_component_changes_identity_with_its_code(tmp_path: Path) -> None:
    src = (ROOT / "examples" / "erring_tutor.py").read_text()
    f = tmp_path / "tutor.py"
    f.write_text(src)
    first = identify(load_component(f"{f}:ErringTutor", "tutor"))
    g = tmp_path / "tutor2.py"
    g.write_text(src.replace("error_rate = 0.2", "error_rate = 0.3"))
    second = identify(load_component(f"{g}:ErringTutor", "tutor"))
    assert first.code != second.code


def test_make_tutor_passes_the_seed_when_taken() -> None:
    cls = load_component(ERRING, "tutor")
    assert make_tutor(Tutor, 3) == Tutor()
    a, b = make_tutor(cls, 3), make_tutor(cls, 3)
    assert a._rng.random() == b._rng.random() != make_tutor(cls, 4)._rng.random()


@pytest.fixture(scope="module")
def real_data() -> Any:
    from tutoring.studydata import load_study_data

    return load_study_data()


def test_the_erring_tutor_errs_and_costs_accuracy(real_data: Any) -> None:
    cls = load_component(ERRING, "tutor")
    train, test = split(len(real_data), 40, 0)
    c = Condition.parse("T-UC+CD")  # it corrects, and some corrections are wrong
    honest = run_fold(c, real_data, train, test, step=20, seed=1)
    erring = run_fold(c, real_data, train, test, step=20, seed=1, agents=real_agents(tutor=cls))
    assert erring != honest
    assert erring == run_fold(c, real_data, train, test, step=20, seed=1,
                              agents=real_agents(tutor=cls))  # seeded: the same errors


def test_the_joint_check_learner_asks_about_both_at_once(real_data: Any) -> None:
    from tutoring.dialogue import tutoring_dialogue
    from tutoring.moves import Check

    cls = load_component(JOINT, "learner")
    learner = cls(Condition.parse("L+UC+CD"), Thresholds(0.0, 1.0))
    for i in range(3):  # something learned about both attributes
        tutoring_dialogue(learner, Tutor(), real_data.X[i], real_data.truth(i))
    move = learner.initiate(np.asarray(real_data.X[5], dtype=float), {}, {}, False)
    assert isinstance(move, Check) and len(move.values) == 2
    r = tutoring_dialogue(learner, Tutor(), real_data.X[5], real_data.truth(5))
    first = str(r.turns[0].acts[0])
    assert first.startswith("polar(colour=") and "shape=" in first


def test_a_custom_learner_does_not_reuse_the_default_folds(real_data: Any) -> None:
    cls = load_component(JOINT, "learner")
    base = plan_study(["L+UC+CD"], real_data, folds=1, n_train=10)
    custom = plan_study(["L+UC+CD"], real_data, folds=1, n_train=10, agents=real_agents(cls))
    assert base.settings.key() != custom.settings.key()
    assert custom.settings.learner.startswith(identify(cls).name)
