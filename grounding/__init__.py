"""Visual grounding: images, the paper's visual features, incremental classifiers that act
as TTR judges, scene description and question answering by unification.

Imports ``ttr`` only. Names are loaded lazily (``dsttr --help`` must not pay for OpenCV
and scikit-learn). What a tutoring layer calls:

- features: ``FeatureExtractor().features(paths)`` / ``.image_features(bgr_image)`` ->
  1280-d vectors (cached on disk);
- concepts: ``ClassifierSet(settings)`` (``ClassifierSettings``, named presets in
  ``PRESETS``), ``learn(classifiers, x, record_type, positive=...)`` (an instance from
  dialogue), ``evidence(clauses, focus=obj)`` (what a dialogue's established clauses say),
  ``update(classifiers, x, positives, negatives)``, ``classifiers.degree(concept, x)``;
- judgement: ``ClassifierJudge(classifiers, {obj: x})`` plugged into ``ttr.Model``;
- scenes: ``describe(scene, judge, concepts, threshold=...)`` and ``answer(question,
  scene_type, focus=obj)``;
- data: ``load_folder(folder)`` (any folder with a ``labels.csv``; ``.categories`` are its
  columns), ``check_vocabulary(dataset, words)``, ``builtin_dataset()``,
  ``render_dataset(out)``; ``read_image(path)`` refuses oversized and broken images;
  ``grounding.evaluate.evaluate(...)`` is ``dsttr grounding eval`` (not re-exported: it
  shares its module's name, and a loaded submodule would shadow it).
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "GroundingError": "grounding.errors",
    "DatasetError": "grounding.errors",
    "ImageError": "grounding.errors",
    "Dataset": "grounding.dataset",
    "load_dataset": "grounding.dataset",
    "load_folder": "grounding.dataset",
    "check_vocabulary": "grounding.dataset",
    "builtin_dataset": "grounding.dataset",
    "read_image": "grounding.images",
    "MAX_PIXELS": "grounding.images",
    "default_cache_dir": "grounding.dataset",
    "render_object": "grounding.render",
    "render_dataset": "grounding.render",
    "COLOURS": "grounding.render",
    "SHAPES": "grounding.render",
    "FeatureExtractor": "grounding.features",
    "FeatureSettings": "grounding.features",
    "ClassifierSet": "grounding.classifiers",
    "ClassifierSettings": "grounding.classifiers",
    "ClassifierJudge": "grounding.judge",
    "PRESETS": "grounding.classifiers",
    "Judgement": "grounding.learning",
    "Evidence": "grounding.learning",
    "evidence": "grounding.learning",
    "atomic_judgements": "grounding.learning",
    "learn": "grounding.learning",
    "update": "grounding.learning",
    "describe": "grounding.scene",
    "answer": "grounding.scene",
    "Answer": "grounding.scene",
    "EvalResult": "grounding.evaluate",
}

__all__ = [
    "COLOURS",
    "MAX_PIXELS",
    "PRESETS",
    "SHAPES",
    "Answer",
    "ClassifierJudge",
    "ClassifierSet",
    "ClassifierSettings",
    "Dataset",
    "DatasetError",
    "EvalResult",
    "Evidence",
    "FeatureExtractor",
    "FeatureSettings",
    "GroundingError",
    "ImageError",
    "Judgement",
    "answer",
    "atomic_judgements",
    "builtin_dataset",
    "check_vocabulary",
    "default_cache_dir",
    "describe",
    "evidence",
    "learn",
    "load_dataset",
    "load_folder",
    "read_image",
    "render_dataset",
    "render_object",
    "update",
]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'grounding' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return __all__
