"""A study's configuration, one value, and the named settings a sweep varies.

:class:`StudyConfig` holds everything a user chooses about a study's folds: sizes and
seed, the classifier settings, the thresholds, the learner and tutor components, the
image folder and the grammar folder. :data:`SETTINGS` names every setting a sweep can
vary (``dsttr sweep --set NAME=V1,V2``): the study's own (``seed``, ``train``, ``step``,
``base``, ``positive``, ``learner``, ``tutor``, ``images``, ``grammar``) and every field
of :class:`grounding.classifiers.ClassifierSettings` but its seed (``eta0``, ``alpha``,
``negatives``, ...). :meth:`StudyConfig.with_setting` sets one from its text.

>>> c = StudyConfig().with_setting("eta0", "1.5").with_setting("negatives", "category")
>>> c.classifiers.eta0, c.classifiers.negatives, c.positive
(1.5, 'category', 0.9)
>>> StudyConfig().with_setting("positive", "0.8").setting("positive")
0.8
"""

from __future__ import annotations

import math
import typing
from collections.abc import Callable
from typing import Any

import attrs

from grounding.classifiers import DEFAULT_SETTINGS, ClassifierSettings
from grounding.errors import GroundingError
from tutoring.results import ExperimentError

__all__ = ["SETTINGS", "StudyConfig", "classifier_settings", "classifier_text", "parse_value"]

_STUDY = {"seed": int, "train": int, "step": int, "base": float, "positive": float,
          "learner": str, "tutor": str, "images": str, "grammar": str}
_FIELD = {"train": "n_train"}


def _classifier_types() -> dict[str, type]:
    hints = typing.get_type_hints(ClassifierSettings)
    return {f.name: hints[f.name] for f in attrs.fields(ClassifierSettings) if f.name != "seed"}


_CLASSIFIER = _classifier_types()
SETTINGS: tuple[str, ...] = tuple(_STUDY) + tuple(_CLASSIFIER)
"""Every setting a sweep can vary, by name."""


def parse_value(name: str, text: str, kind: type) -> Any:
    """``text`` as a value of ``kind`` (int, float, bool or str) for the setting ``name``.

    >>> parse_value("average", "yes", bool), parse_value("eta0", "2", float)
    (True, 2.0)
    """
    t = text.strip()
    try:
        if kind is bool:
            low = t.lower()
            if low in ("1", "true", "yes", "on"):
                return True
            if low in ("0", "false", "no", "off"):
                return False
            raise ValueError
        if kind is int:
            return int(t)
        if kind is float:
            v = float(t)
            if not math.isfinite(v):
                raise ValueError
            return v
    except ValueError:
        what = {bool: "true or false", int: "an integer", float: "a finite number"}[kind]
        raise ExperimentError(f"setting {name}: {text!r} is not {what}", setting=name) from None
    if not t:
        raise ExperimentError(f"setting {name}: empty value", setting=name)
    return t


def classifier_text(s: ClassifierSettings) -> str:
    """The classifier settings a study shares over its folds (all but the seed, which is
    each fold's own), as text.

    >>> classifier_text(DEFAULT_SETTINGS).startswith("alpha=")
    True
    """
    d = attrs.asdict(s)
    del d["seed"]
    return ", ".join(f"{k}={v!r}" for k, v in d.items())


def classifier_settings(eta0: float | None = None, base: ClassifierSettings = DEFAULT_SETTINGS
                        ) -> ClassifierSettings:
    """``base`` (default :data:`grounding.classifiers.DEFAULT_SETTINGS`) with the learning
    rate ``eta0`` (a finite number > 0; None keeps ``base``'s).

    >>> classifier_settings(1.0).eta0, classifier_settings() == DEFAULT_SETTINGS
    (1.0, True)
    """
    if eta0 is None:
        return base
    if not (math.isfinite(eta0) and eta0 > 0):
        raise ExperimentError(f"eta0 must be a finite number > 0, got {eta0}", setting="eta0")
    return _evolve_classifiers(base, eta0=float(eta0))


def _evolve_classifiers(s: ClassifierSettings, **changes: Any) -> ClassifierSettings:
    try:
        return attrs.evolve(s, **changes)
    except GroundingError as exc:
        name = next(iter(changes))
        raise ExperimentError(f"setting {name}: {exc}", setting=name) from None


def _unit(name: str) -> Callable[[Any, Any, float], None]:
    def check(_: Any, __: Any, v: float) -> None:
        if not (math.isfinite(v) and 0.0 <= v <= 1.0):
            raise ExperimentError(f"{name} threshold must be in [0, 1], got {v}", setting=name)

    return check


@attrs.frozen
class StudyConfig:
    """What a user chooses about a study's folds (defaults: the paper's protocol).

    ``positive`` is the constant arms' positive threshold; ``learner`` and ``tutor`` are
    ``module:Class`` names (None: the package's own); ``images`` an image folder (None:
    the built-in set) and ``grammar`` a grammar folder (None: ``lexicon/english``).
    """

    n_train: int = 500
    step: int = 10
    seed: int = 0
    classifiers: ClassifierSettings = DEFAULT_SETTINGS
    base: float = attrs.field(default=0.5, validator=_unit("base"))
    positive: float = attrs.field(default=0.9, validator=_unit("positive"))
    learner: str | None = None
    tutor: str | None = None
    images: str | None = None
    grammar: str | None = None

    def __attrs_post_init__(self) -> None:
        if self.n_train < 1:
            raise ExperimentError(f"train must be at least 1, got {self.n_train}", setting="train")
        if self.step < 1:
            raise ExperimentError(f"step must be at least 1, got {self.step}", setting="step")
        if self.positive < self.base:
            raise ExperimentError(f"the positive threshold {self.positive} is below the base "
                                  f"threshold {self.base}", setting="positive")

    def setting(self, name: str) -> Any:
        """The value of the setting ``name`` (one of :data:`SETTINGS`)."""
        if name in _CLASSIFIER:
            return getattr(self.classifiers, name)
        if name in _STUDY:
            return getattr(self, _FIELD.get(name, name))
        raise ExperimentError(f"unknown setting {name!r}; the settings are "
                              f"{', '.join(SETTINGS)}", setting=name)

    def with_setting(self, name: str, text: str) -> StudyConfig:
        """This configuration with the setting ``name`` set from ``text``."""
        if name in _CLASSIFIER:
            value = parse_value(name, text, _CLASSIFIER[name])
            return attrs.evolve(self, classifiers=_evolve_classifiers(self.classifiers,
                                                                      **{name: value}))
        if name in _STUDY:
            return attrs.evolve(self, **{_FIELD.get(name, name): parse_value(name, text,
                                                                              _STUDY[name])})
        self.setting(name)  # raises: unknown
        raise AssertionError(name)
