"""Fingerprints of what computes a cached value: its settings, the source of the modules that
compute it and the versions of the libraries they call.

A cache entry is only used if its fingerprint is the one the running code computes, so an
edit to a module that computes features, or an upgraded OpenCV, is a cache miss, never a
stale value (law ``test_editing_a_module_changes_the_fingerprint``).

>>> a = fingerprint({"n_words": 1024}, modules=("grounding.colour",))
>>> a == fingerprint({"n_words": 1024}, modules=("grounding.colour",))
True
>>> a != fingerprint({"n_words": 512}, modules=("grounding.colour",))
True
>>> len(a)
64
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import importlib.util
import json
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = ["LIBRARIES", "checksum", "fingerprint", "source_digest"]

LIBRARIES = ("numpy", "opencv-python-headless", "scikit-learn")
"""The libraries whose version is part of every fingerprint (OpenCV draws, encodes and
describes images; scikit-learn clusters the dictionary; NumPy computes the rest)."""


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "absent"


def source_digest(modules: Iterable[str]) -> str:
    """SHA-256 over the source files of ``modules`` (dotted names), in the order given."""
    h = hashlib.sha256()
    for name in modules:
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise ModuleNotFoundError(name)
        h.update(name.encode() + b"\0")
        h.update(Path(spec.origin).read_bytes())
    return h.hexdigest()


def checksum(*parts: bytes | str) -> str:
    """SHA-256 over ``parts`` (strings as UTF-8), each length-prefixed so that no two
    different sequences of parts collide by concatenation."""
    h = hashlib.sha256()
    for p in parts:
        b = p.encode() if isinstance(p, str) else bytes(p)
        h.update(len(b).to_bytes(8, "little"))
        h.update(b)
    return h.hexdigest()


def fingerprint(settings: Mapping[str, Any], *, modules: Sequence[str]) -> str:
    """The fingerprint of a value computed by ``modules`` with ``settings`` (JSON-able):
    SHA-256 of the settings, the modules' source and the versions of :data:`LIBRARIES`."""
    record = {
        "settings": settings,
        "source": source_digest(modules),
        "libraries": {d: _version(d) for d in LIBRARIES},
    }
    return checksum(json.dumps(record, sort_keys=True, default=str))
