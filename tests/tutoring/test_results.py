"""The study's values: curves, fold results, settings keys, the result file."""

from __future__ import annotations

import json
import pickle

import attrs
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tutoring.results import Curve, ExperimentError, FoldResult, StudySettings, Transcript


def test_performance_is_the_gradient_from_first_to_last_point() -> None:
    c = Curve((0, 10, 20), (0.0, 0.3, 0.5), (0.0, 20.0, 25.0), (0.9,) * 3, (0, 4, 6))
    assert c.performance == pytest.approx(0.5 / 25.0)
    flat = Curve((0, 10), (0.0, 0.0), (0.0, 0.0), (0.9, 0.9), (0, 0))
    assert flat.performance == 0.0


@given(st.lists(st.tuples(st.floats(0, 1), st.floats(0, 50)), min_size=1, max_size=8))
def test_curve_json_round_trips(points: list[tuple[float, float]]) -> None:
    c = Curve(range(len(points)), [a for a, _ in points], np.cumsum([b for _, b in points]),
              [0.9] * len(points), range(len(points)))
    assert Curve.from_json(json.loads(json.dumps(c.to_json()))) == c


def test_curve_series_must_have_equal_lengths() -> None:
    with pytest.raises(ExperimentError):
        Curve((0, 10), (0.0,), (0.0, 1.0), (0.9, 0.9), (0, 1))


def test_fold_result_round_trips_with_transcripts() -> None:
    t = Transcript(3, [("T", "what colour is this ?", ("ask(colour)",), 5.0)], 5.0)
    f = FoldResult("L+UC+CD", 0, 9, Curve((0,), (0.0,), (0.0,), (0.9,), (0,)), 1.0, 2.0, (t,))
    back = FoldResult.from_json(json.loads(json.dumps(f.to_json())))
    assert back == f and back.transcripts[0].turns[0][2] == ("ask(colour)",)
    assert FoldResult("L+UC+CD", 0, 9, f.curve, 5.0, 6.0, (t,)) == f  # timings aside


def test_settings_key_changes_with_every_field() -> None:
    base = StudySettings(100, 50, 10, 0, "x", "c")
    keys = {base.key()}
    for field, value in [("n_train", 40), ("seed", 1), ("classifiers", "eta0=2"),
                         ("base", 0.4), ("images", "other"), ("grammar", "g 1"),
                         ("learner", "m:L 1 abc"), ("tutor", "m:T 1 abc"),
                         ("dialogue", "d"), ("runner", "r")]:
        keys.add(attrs.evolve(base, **{field: value}).key())
    assert len(keys) == 11


def test_errors_keep_their_setting_across_processes() -> None:
    err = pickle.loads(pickle.dumps(ExperimentError("folds must be at least 1", setting="folds")))
    assert str(err) == "folds must be at least 1" and err.setting == "folds"
