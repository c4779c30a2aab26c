"""The tutoring app: a person tutors the learner about images in free English, through the
study's own dialogue code (``dsttr tutor``; the walk-through and the JSON API are in
``docs/app.md``).

The layers, each over the one before:

- :class:`Tutoring` (:mod:`tutoring.app.service`): agents, their dialogues, images,
  learning steps and persistence, without HTTP; one :class:`DialogueRun`
  (:mod:`tutoring.app.session`) per dialogue, stepping the study's learner policy and
  realiser one tutor turn at a time through the adapter :mod:`tutoring.app.study`, and
  teaching new words (:mod:`tutoring.app.newwords`, :class:`Vocabulary`);
- :class:`Store`: SQLite (agents, classifiers as a versioned ``.npz`` archive by
  :func:`dump_classifiers`, lexicon extensions, dialogues, turns, images);
- :class:`ImageSource` (:func:`builtin_source`, :func:`folder_source`) and checked uploads
  (:func:`save_upload`);
- the web server :func:`make_app` (Starlette; needs the ``app`` extra) and the terminal
  loop :func:`run_terminal`.

Every error the app reports to a client is an :class:`AppError` with an HTTP status. The
names below are loaded lazily (importing ``tutoring.app`` loads nothing else).
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "AppError": "tutoring.app.errors",
    "STEP": "tutoring.app.service",
    "AgentRun": "tutoring.app.service",
    "Tutoring": "tutoring.app.service",
    "DialogueRun": "tutoring.app.session",
    "Store": "tutoring.app.store",
    "StoreError": "tutoring.app.store",
    "default_db_path": "tutoring.app.store",
    "ImageSource": "tutoring.app.images",
    "UploadError": "tutoring.app.images",
    "builtin_source": "tutoring.app.images",
    "folder_source": "tutoring.app.images",
    "save_upload": "tutoring.app.images",
    "StateError": "tutoring.app.state",
    "dump_classifiers": "tutoring.app.state",
    "load_classifiers": "tutoring.app.state",
    "Vocabulary": "tutoring.app.vocabulary",
    "VocabularyError": "tutoring.app.vocabulary",
    "make_app": "tutoring.app.server",
    "run_terminal": "tutoring.app.terminal",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'tutoring.app' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
