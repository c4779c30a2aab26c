"""Where the layers meet: the learner and the simulated tutor talking through DS-TTR in one
shared dialogue context, tutoring costs, the study, the adaptive threshold, and the app in
which a person tutors the agent.

Imports ``ttr``, ``ds_grammar`` and ``grounding``; nothing imports ``tutoring``. The
names below are loaded lazily (importing ``tutoring`` loads nothing else); each module
lists all its public names in its own ``__all__``:

- the conditions of the study: :class:`Condition` (``Condition.parse("L+UC+CD")``, the
  eight of :data:`CONDITIONS`), its :class:`Thresholds` and threshold policies
  (:class:`ConstantThreshold`, the SARSA-trained :class:`AdaptiveThreshold`,
  :func:`train_policy`);
- the agents: :class:`Learner` (its classifiers, :meth:`Learner.belief`, its moves,
  :meth:`Learner.learn`) and the simulated :class:`Tutor`;
- one dialogue: :func:`tutoring_dialogue` -> :class:`DialogueRecord`, the learner's words
  from :class:`Language` (:func:`default_language`: the process's shared realiser);
- the paper's Table 1: :class:`CostTable`, :data:`DEFAULT_COSTS`, :func:`turn_cost`;
- the root exception :class:`TutoringError`.

The study itself is :mod:`tutoring.experiment` (``dsttr experiment``), its statistics
:mod:`tutoring.stats` and figures :mod:`tutoring.figures`; the moves and the goals they
are realised from are :mod:`tutoring.moves` and :mod:`tutoring.goals`; the tutoring app
(``dsttr tutor``) is :mod:`tutoring.app`.

>>> import tutoring
>>> tutoring.Condition.parse("L+UC+CD").initiative
'learner'
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "TutoringError": "tutoring.errors",
    "CONDITIONS": "tutoring.conditions",
    "Condition": "tutoring.conditions",
    "ConstantThreshold": "tutoring.conditions",
    "StepObservation": "tutoring.conditions",
    "ThresholdPolicy": "tutoring.conditions",
    "Thresholds": "tutoring.conditions",
    "DEFAULT_COSTS": "tutoring.costs",
    "CostTable": "tutoring.costs",
    "proposal": "tutoring.costs",
    "turn_cost": "tutoring.costs",
    "Belief": "tutoring.learner",
    "Learner": "tutoring.learner",
    "Tutor": "tutoring.tutor",
    "DialogueRecord": "tutoring.dialogue",
    "TurnRecord": "tutoring.dialogue",
    "dialogue_evidence": "tutoring.dialogue",
    "next_best": "tutoring.dialogue",
    "tutoring_dialogue": "tutoring.dialogue",
    "Language": "tutoring.realiser",
    "Node": "tutoring.realiser",
    "default_language": "tutoring.realiser",
    "key_sources": "tutoring.realiser",
    "AdaptiveThreshold": "tutoring.policy",
    "CurveLike": "tutoring.policy_training",
    "EpisodeResult": "tutoring.policy_training",
    "PolicyError": "tutoring.policy",
    "SarsaSettings": "tutoring.policy",
    "SarsaThreshold": "tutoring.policy",
    "TrainingResult": "tutoring.policy_training",
    "train_policy": "tutoring.policy_training",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'tutoring' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
