"""From a :class:`~tutoring.settings.StudyConfig` to what its folds run on: the data (the
built-in set or an image folder, labels checked against the grammar) and the agents (the
learner and tutor components, the dialogue in the grammar folder), and a plan.

Data are loaded once per (images, grammar) pair in a process: a sweep over classifier
settings reads its features once.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

from tutoring.components import load_component
from tutoring.conditions import Thresholds
from tutoring.experiment import Arm, StudyPlan, plan_study
from tutoring.fold import Agents, real_agents
from tutoring.settings import StudyConfig
from tutoring.studydata import StudyData, load_image_folder, load_study_data

__all__ = ["agents_for", "data_for", "plan_for"]

_DATA: dict[tuple[str | None, str | None], StudyData] = {}


def data_for(config: StudyConfig, *, n_jobs: int = -1) -> StudyData:
    """The study data of ``config``: its image folder (None: the built-in set) with the
    labels checked against its grammar (cached per process)."""
    key = (config.images, config.grammar)
    data = _DATA.get(key)
    if data is None:
        if config.images is None:
            data = load_study_data(grammar=config.grammar, n_jobs=n_jobs)
        else:
            data = load_image_folder(Path(config.images), grammar=config.grammar,
                                     n_jobs=n_jobs)
        _DATA[key] = data
    return data


def agents_for(config: StudyConfig) -> Agents:
    """The agents of ``config``: its learner and tutor classes (``module:Class``; None:
    the package's), talking in its grammar folder."""
    learner = load_component(config.learner, "learner") if config.learner else None
    tutor = load_component(config.tutor, "tutor") if config.tutor else None
    return real_agents(learner, tutor, config.grammar)


def plan_for(config: StudyConfig, arms: Iterable[Arm], *, folds: int,
             journal: Path | str | None = None, costs: Any = None,
             n_jobs: int = -1) -> StudyPlan:
    """The plan of a study of ``arms`` with ``config``'s settings."""
    return plan_study(arms, data_for(config, n_jobs=n_jobs), folds=folds,
                      n_train=config.n_train, step=config.step, seed=config.seed,
                      costs=costs, agents=agents_for(config), classifiers=config.classifiers,
                      thresholds=Thresholds(config.base, config.positive), journal=journal)
