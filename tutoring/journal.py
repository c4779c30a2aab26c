"""The study journal: every finished fold, one checksummed JSON line each, so that an
interrupted study resumes where it stopped.

A line holds the study's settings key (:meth:`tutoring.results.StudySettings.key`), the
arm's threshold-policy key, the fold's result and a SHA-256 checksum of the three. When
read (:func:`read_journal`), a line is used only if it is complete (ends in a newline),
parses, and its checksum holds; a line cut short by a crash or otherwise damaged is
counted in :attr:`JournalState.damaged` and its fold is run again. Lines of other
settings are kept but not used (a journal can hold several studies: a sweep's grid
points share one). :class:`JournalWriter` appends and flushes each line to disk at once,
starting on a fresh line if the file ended inside one.

>>> import tempfile, pathlib
>>> from tutoring.results import Curve, FoldResult
>>> path = pathlib.Path(tempfile.mkdtemp()) / "folds.jsonl"
>>> f = FoldResult("L+UC+CD", 0, 7, Curve((0, 10), (0.0, 0.5), (0.0, 9.0), (0.9, 0.9), (0, 4)))
>>> with JournalWriter(path) as w:
...     w.append("study-key", "policy-key", f)
>>> state = read_journal(path, "study-key")
>>> state.done[("policy-key", "L+UC+CD", 0)] == f, state.damaged
(True, 0)
>>> _ = path.write_text(path.read_text()[:-9])        # a crash in the middle of the line
>>> read_journal(path, "study-key").damaged
1
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from types import TracebackType
from typing import IO, Any, Self

import attrs

from tutoring.results import ExperimentError, FoldResult

__all__ = ["JournalState", "JournalWriter", "journal_line", "read_journal"]

_VERSION = 1
FoldKey = tuple[str, str, int]
"""(policy key, arm name, fold index)."""


def _check(key: str, policy: str, result: Any) -> str:
    payload = json.dumps([_VERSION, key, policy, result], sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(payload.encode()).hexdigest()


def journal_line(key: str, policy: str, result: FoldResult) -> str:
    """One journal line (with its newline)."""
    r = result.to_json()
    return json.dumps({"v": _VERSION, "key": key, "policy": policy, "result": r,
                       "check": _check(key, policy, r)}, allow_nan=False) + "\n"


@attrs.frozen
class JournalState:
    """What a journal holds for one study: its folds by key, the lines cut short or
    damaged, and the lines of other studies."""

    done: dict[FoldKey, FoldResult]
    damaged: int = 0
    other: int = 0


def _parse(line: str, key: str) -> tuple[FoldKey, FoldResult] | str:
    """The fold of a good line of study ``key``; ``"other"`` for another study's line,
    ``"damaged"`` for a line that is not a whole, unaltered journal line."""
    try:
        d = json.loads(line)
        if not isinstance(d, dict) or d.get("v") != _VERSION:
            return "damaged"
        if d.get("check") != _check(d["key"], d["policy"], d["result"]):
            return "damaged"
        if d["key"] != key:
            return "other"
        f = FoldResult.from_json(d["result"])
        return (str(d["policy"]), f.arm, f.fold), f
    except (ValueError, KeyError, TypeError, ExperimentError):
        return "damaged"


def read_journal(path: Path | str | None, key: str) -> JournalState:
    """The folds of study ``key`` in the journal at ``path`` (none if it does not exist)."""
    if path is None or not Path(path).is_file():
        return JournalState({})
    try:
        text = Path(path).read_bytes().decode("utf-8", errors="replace")
    except OSError as exc:
        raise ExperimentError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    lines = text.split("\n")
    tail = lines.pop()  # after the last newline: "" or a line cut short
    done: dict[FoldKey, FoldResult] = {}
    damaged = int(bool(tail.strip()))
    other = 0
    for line in lines:
        if not line.strip():
            continue
        got = _parse(line, key)
        if got == "damaged":
            damaged += 1
        elif got == "other":
            other += 1
        elif isinstance(got, tuple):
            done[got[0]] = got[1]
    return JournalState(done, damaged, other)


class JournalWriter:
    """Appends fold lines to a journal, each flushed and synced to disk at once (a context
    manager; the file is opened at the first line)."""

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        self._out: IO[str] | None = None

    def _open(self) -> IO[str]:
        if self._out is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            ends_inside_a_line = False
            if self.path.is_file() and self.path.stat().st_size > 0:
                with self.path.open("rb") as fh:
                    fh.seek(-1, os.SEEK_END)
                    ends_inside_a_line = fh.read(1) != b"\n"
            self._out = self.path.open("a", encoding="utf-8")
            if ends_inside_a_line:
                self._out.write("\n")
        return self._out

    def append(self, key: str, policy: str, result: FoldResult) -> None:
        out = self._open()
        out.write(journal_line(key, policy, result))
        out.flush()
        os.fsync(out.fileno())

    def close(self) -> None:
        if self._out is not None:
            self._out.close()
            self._out = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
