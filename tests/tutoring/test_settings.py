"""A study's configuration and the settings a sweep varies."""

from __future__ import annotations

import pytest

from grounding.classifiers import DEFAULT_SETTINGS
from tutoring.results import ExperimentError
from tutoring.settings import (
    SETTINGS,
    StudyConfig,
    classifier_settings,
    classifier_text,
    parse_value,
)


def test_every_classifier_setting_but_the_seed_is_a_setting() -> None:
    assert {"eta0", "alpha", "negatives", "class_weighting", "learning_rate"} <= set(SETTINGS)
    assert "seed" in SETTINGS  # the study's seed, not the classifiers'
    assert {"train", "step", "base", "positive", "learner", "tutor", "images", "grammar"} <= \
        set(SETTINGS)


@pytest.mark.parametrize("name, text, value", [
    ("eta0", "0.25", 0.25), ("alpha", "1e-3", 1e-3),
    ("class_weighting", str(not DEFAULT_SETTINGS.class_weighting),
     not DEFAULT_SETTINGS.class_weighting),
    ("negatives", "category", "category"), ("seed", "7", 7), ("train", "40", 40),
    ("base", "0.4", 0.4), ("positive", "0.95", 0.95), ("learner", "a.b:C", "a.b:C"),
])
def test_with_setting_sets_one_setting(name: str, text: str, value: object) -> None:
    c = StudyConfig().with_setting(name, text)
    assert c.setting(name) == value
    assert c != StudyConfig()


@pytest.mark.parametrize("name, text, message", [
    ("eta0", "fast", "is not a finite number"),
    ("eta0", "inf", "is not a finite number"),
    ("eta0", "0", "eta0 must be > 0"),
    ("negatives", "all", "negatives 'all' is not one of"),
    ("train", "1.5", "is not an integer"),
    ("train", "0", "train must be at least 1"),
    ("positive", "1.2", "must be in [0, 1]"),
    ("positive", "0.3", "below the base threshold"),
    ("colour", "red", "unknown setting 'colour'"),
])
def test_bad_settings_name_the_setting(name: str, text: str, message: str) -> None:
    with pytest.raises(ExperimentError) as err:
        StudyConfig().with_setting(name, text)
    assert message in str(err.value) and "--" not in str(err.value)
    assert err.value.setting == name


def test_parse_value() -> None:
    assert parse_value("x", " yes ", bool) is True and parse_value("x", "off", bool) is False
    with pytest.raises(ExperimentError, match="true or false"):
        parse_value("x", "maybe", bool)


def test_classifier_settings_and_text() -> None:
    assert classifier_settings() == DEFAULT_SETTINGS
    assert classifier_settings(1.4).eta0 == 1.4
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ExperimentError, match="eta0 must be a finite number > 0"):
            classifier_settings(bad)
    assert "seed" not in classifier_text(DEFAULT_SETTINGS)
    assert "negatives='dialogue'" in classifier_text(DEFAULT_SETTINGS)
