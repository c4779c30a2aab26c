"""An agent's classifiers as bytes: a versioned ``.npz`` archive, never pickle.

The archive holds :meth:`grounding.classifiers.ClassifierSet.to_arrays` (weights,
intercepts, step counts, example counts, concepts and categories as plain arrays, the
settings as JSON text) and one JSON document naming the format and its version. Reading
it uses ``numpy.load(allow_pickle=False)`` and
:meth:`~grounding.classifiers.ClassifierSet.from_arrays`, which checks every kind and
shape, so a damaged or foreign blob is refused with :class:`StateError`, never executed.
Archives of version 1 (the concepts, categories and settings in the JSON document) are
still read.

Law (``test_state_round_trip``): loading what :func:`dump_classifiers` wrote gives a set
whose degrees, counts and categories equal the original's, and which learns on as the
original does.

>>> import numpy as np
>>> from grounding.classifiers import ClassifierSet
>>> cs = ClassifierSet()
>>> cs.learn("red", np.array([[1.0, 0.0]]), [True]); cs.set_category("red", "color")
>>> back = load_classifiers(dump_classifiers(cs))
>>> back.concepts, back.category("red"), back.degree("red", np.array([1.0, 0.0])) == cs.degree("red", np.array([1.0, 0.0]))
(('red',), 'color', True)
"""

from __future__ import annotations

import io
import json
import zipfile
from typing import Any

import numpy as np

from grounding.classifiers import ClassifierSet
from grounding.errors import GroundingError
from tutoring.errors import TutoringError

__all__ = ["FORMAT", "VERSION", "StateError", "dump_classifiers", "load_classifiers"]

FORMAT = "dsttr-classifiers"
VERSION = 2
_V1 = ("meta", "W", "b", "t", "pos", "neg")


class StateError(TutoringError, ValueError):
    """Classifier state that cannot be read (damaged, foreign or of another version)."""


def dump_classifiers(cs: ClassifierSet) -> bytes:
    """``cs`` as a versioned ``.npz`` archive (a set served by scikit-learn's own models
    cannot be stored without pickle and is refused)."""
    try:
        arrays = cs.to_arrays()
    except GroundingError as exc:
        raise StateError(f"the classifiers cannot be stored: {exc}") from None
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(json.dumps({"format": FORMAT, "version": VERSION})), **arrays)
    return buf.getvalue()


def _from_v1(meta: dict[str, Any], z: Any) -> dict[str, Any]:
    """A version-1 archive's arrays in :meth:`ClassifierSet.to_arrays`'s layout."""
    concepts, cats = meta.get("concepts"), meta.get("categories")
    if not isinstance(concepts, list) or not isinstance(cats, dict):
        raise StateError("classifier state: bad concept list")
    rows = [[str(k), str(v)] for k, v in cats.items()]
    return {"settings": np.array(json.dumps(meta.get("settings"))),
            "concepts": np.array([str(c) for c in concepts], dtype=str).reshape(len(concepts)),
            "categories": np.array(rows, dtype=str).reshape(len(rows), 2),
            **{k: z[k] for k in _V1[1:]}}


def load_classifiers(blob: bytes) -> ClassifierSet:
    """The classifier set :func:`dump_classifiers` wrote (:class:`StateError` if it is
    not such an archive)."""
    try:
        with np.load(io.BytesIO(blob), allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            if not isinstance(meta, dict) or meta.get("format") != FORMAT:
                raise StateError(f"classifier state is not a {FORMAT} archive")
            version = meta.get("version")
            if version == 1:
                arrays = _from_v1(meta, z)
            elif version == VERSION:
                arrays = {k: z[k] for k in z.files if k != "meta"}
            else:
                raise StateError(f"classifier state version {version!r}; "
                                 f"this program reads versions 1 and {VERSION}")
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        if isinstance(exc, StateError):
            raise
        raise StateError(f"classifier state is not a {FORMAT} archive ({exc})") from None
    try:
        return ClassifierSet.from_arrays(arrays)
    except GroundingError as exc:
        raise StateError(f"classifier state: {exc}") from None
