"""An agent's classifiers as bytes: a versioned ``.npz`` archive, never pickle.

The archive holds the weight matrix, intercepts, step counts and example counts as plain
arrays and one JSON document (format name, version, concepts in order, categories,
settings). Reading it uses ``numpy.load(allow_pickle=False)`` and checks every shape, so
a damaged or foreign blob is refused with :class:`StateError`, never executed.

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
import math
import zipfile
from typing import Any

import attrs
import numpy as np

from grounding.classifiers import ClassifierSet, ClassifierSettings
from tutoring.errors import TutoringError

__all__ = ["FORMAT", "VERSION", "StateError", "dump_classifiers", "load_classifiers"]

FORMAT = "dsttr-classifiers"
VERSION = 1


class StateError(TutoringError, ValueError):
    """Classifier state that cannot be read (damaged, foreign or of another version)."""


def _settings_json(s: ClassifierSettings) -> dict[str, Any]:
    return attrs.asdict(s)


def _settings_from(d: Any) -> ClassifierSettings:
    if not isinstance(d, dict):
        raise StateError("classifier state: settings are not a JSON object")
    known = attrs.fields_dict(ClassifierSettings)
    try:
        return ClassifierSettings(**{k: v for k, v in d.items() if k in known})
    except (TypeError, ValueError) as exc:
        raise StateError(f"classifier state: bad settings ({exc})") from None


def dump_classifiers(cs: ClassifierSet) -> bytes:
    """``cs`` as a versioned ``.npz`` archive (the numpy engine's state; a set served by
    scikit-learn's own models cannot be stored without pickle and is refused)."""
    state = cs.__getstate__()  # the set's documented copy protocol
    if state.get("_models"):
        raise StateError("classifiers run by scikit-learn's own models cannot be stored")
    concepts = list(state["_index"])
    n = len(concepts)
    meta = {"format": FORMAT, "version": VERSION, "concepts": concepts,
            "categories": dict(state["_categories"]),
            "settings": _settings_json(state["settings"]),
            "optimal_init": float(state["_optimal_init"])}
    buf = io.BytesIO()
    W = np.asarray(state["_W"], dtype=np.float64)[:n]
    np.savez(buf, meta=np.array(json.dumps(meta)), W=W,
             b=np.asarray(state["_b"], dtype=np.float64)[:n],
             t=np.asarray(state["_t"][:n], dtype=np.float64),
             pos=np.asarray(state["_pos"][:n], dtype=np.int64),
             neg=np.asarray(state["_neg"][:n], dtype=np.int64))
    return buf.getvalue()


def load_classifiers(blob: bytes) -> ClassifierSet:
    """The classifier set :func:`dump_classifiers` wrote (:class:`StateError` if it is
    not such an archive)."""
    try:
        with np.load(io.BytesIO(blob), allow_pickle=False) as z:
            arrays = {k: z[k] for k in ("meta", "W", "b", "t", "pos", "neg")}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise StateError(f"classifier state is not a {FORMAT} archive ({exc})") from None
    try:
        meta = json.loads(str(arrays["meta"]))
    except json.JSONDecodeError as exc:
        raise StateError(f"classifier state: bad metadata ({exc})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise StateError(f"classifier state is not a {FORMAT} archive")
    if meta.get("version") != VERSION:
        raise StateError(f"classifier state version {meta.get('version')!r}; "
                         f"this program reads version {VERSION}")
    concepts = meta.get("concepts")
    cats = meta.get("categories")
    if not isinstance(concepts, list) or not all(isinstance(c, str) for c in concepts) \
            or not isinstance(cats, dict) or len(set(concepts)) != len(concepts):
        raise StateError("classifier state: bad concept list")
    n = len(concepts)
    W, b, t, pos, neg = (arrays[k] for k in ("W", "b", "t", "pos", "neg"))
    if W.ndim != 2 or W.shape[0] != n or any(a.shape != (n,) for a in (b, t, pos, neg)):
        raise StateError("classifier state: array shapes do not match the concepts")
    if not (np.isfinite(W).all() and np.isfinite(b).all() and np.isfinite(t).all()):
        raise StateError("classifier state: non-finite weights")
    settings = _settings_from(meta.get("settings"))
    cs = ClassifierSet(settings)
    state = cs.__getstate__()
    optimal = meta.get("optimal_init", state["_optimal_init"])
    if not isinstance(optimal, (int, float)) or not math.isfinite(optimal):
        raise StateError("classifier state: bad schedule start")
    state.update({
        "_index": {c: i for i, c in enumerate(concepts)},
        "_W": W.astype(np.float64),
        "_b": b.astype(np.float64),
        "_t": [float(v) for v in t],
        "_pos": [int(v) for v in pos],
        "_neg": [int(v) for v in neg],
        "_categories": {str(k): str(v) for k, v in cats.items()},
        "_optimal_init": float(optimal),
    })
    cs.__setstate__(state)
    return cs
