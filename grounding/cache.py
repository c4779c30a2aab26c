"""Cache entries that cannot lie: NumPy arrays in an ``.npz`` file with a record of what
produced them and a checksum over both.

:func:`save_entry` writes the arrays and a JSON record (the fingerprint of what computed
them, the key they were computed for: whatever the caller names) with a SHA-256 checksum
over the record and every array's dtype, shape and bytes, atomically (a temporary file
renamed into place). :func:`load_entry` returns the arrays only if the file reads with
``allow_pickle=False``, holds exactly the arrays recorded, the record is the one the caller
expects and the checksum matches; otherwise ``None``, so that the caller recomputes the
value and overwrites the entry. A zero-length, truncated, altered or foreign file is never
used and never fatal (law ``test_a_damaged_entry_is_never_used``). No pickle anywhere.

>>> import tempfile, pathlib, numpy as np
>>> p = pathlib.Path(tempfile.mkdtemp()) / "e.npz"
>>> save_entry(p, {"vector": np.arange(3.0)}, {"fingerprint": "abc", "key": "img1"})
>>> load_entry(p, {"fingerprint": "abc", "key": "img1"})["vector"]
array([0., 1., 2.])
>>> load_entry(p, {"fingerprint": "other", "key": "img1"}) is None
True
>>> _ = p.write_bytes(p.read_bytes()[:40])     # truncated
>>> load_entry(p, {"fingerprint": "abc", "key": "img1"}) is None
True
"""

from __future__ import annotations

import json
import os
import tempfile
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from grounding.fingerprint import checksum

__all__ = ["FORMAT", "load_entry", "save_entry"]

FORMAT = "dsttr-cache-entry/1"
_RECORD = "__record__"


def _digest(record: Mapping[str, Any], arrays: Mapping[str, np.ndarray]) -> str:
    parts: list[bytes | str] = [json.dumps(dict(record), sort_keys=True)]
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        parts += [name, a.dtype.str, json.dumps(list(a.shape)), a.tobytes()]
    return checksum(*parts)


def save_entry(path: Path | str, arrays: Mapping[str, np.ndarray], record: Mapping[str, Any]) -> None:
    """Write ``arrays`` (numeric, no objects) with ``record`` (JSON-able) and their
    checksum to ``path`` atomically."""
    path = Path(path)
    if _RECORD in arrays:
        raise ValueError(f"{_RECORD!r} is reserved")
    full = {"format": FORMAT, **record, "arrays": sorted(arrays)}
    full["checksum"] = _digest(full, arrays)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp.npz")
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **{_RECORD: np.array(json.dumps(full, sort_keys=True))}, **arrays)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def load_entry(path: Path | str, expected: Mapping[str, Any]) -> dict[str, np.ndarray] | None:
    """The arrays of the entry at ``path`` if it is intact and its record has every
    ``expected`` item, else ``None`` (also for a missing file)."""
    try:
        with np.load(path, allow_pickle=False) as z:
            names = set(z.files)
            record = json.loads(str(z[_RECORD][()]))
            if not isinstance(record, dict) or record.get("format") != FORMAT:
                return None
            wanted = record.get("arrays")
            if not isinstance(wanted, list) or names != {_RECORD, *wanted}:
                return None
            arrays = {name: z[name] for name in wanted}
    except (OSError, ValueError, KeyError, EOFError, TypeError, AttributeError,
            zipfile.BadZipFile, UnicodeDecodeError):
        return None
    if any(record.get(k) != v for k, v in expected.items()):
        return None
    body = {k: v for k, v in record.items() if k != "checksum"}
    if record.get("checksum") != _digest(body, arrays):
        return None
    return arrays
