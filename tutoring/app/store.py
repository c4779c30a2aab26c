"""The tutoring app's database: one SQLite file (standard library ``sqlite3``).

Tables: ``agents`` (condition, threshold policy, classifier state as a versioned
``.npz`` blob, counters), ``lexicon`` (each agent's added lexicon lines), ``images``
(every image an agent was shown: where its file is, its labels if any), ``dialogues``
(one per object, with the dialogue's own state as JSON), ``turns`` (speaker, text, acts,
semantics, cost, and whether it parsed) and ``accuracy`` (held-out accuracy after every
learning step). Every write is a transaction of its own, so stopping the server at any
moment loses at most the request in flight. No pickle anywhere.

>>> s = Store(":memory:")
>>> s.add_agent("a1", "L+UC+CD", None)
>>> s.agent("a1")["condition"]
'L+UC+CD'
>>> s.add_lexicon("a1", "pink", "color", ["pink concept pink color"])
>>> s.lexicon("a1")
['pink concept pink color']
"""

from __future__ import annotations

import json
import os
import sqlite3
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from tutoring.errors import TutoringError

__all__ = ["SCHEMA_VERSION", "Store", "StoreError", "default_db_path"]

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS agents (
    id TEXT PRIMARY KEY, created REAL NOT NULL, condition TEXT NOT NULL, policy TEXT,
    classifiers BLOB, objects_seen INTEGER NOT NULL DEFAULT 0,
    cost REAL NOT NULL DEFAULT 0, next_image INTEGER NOT NULL DEFAULT 0,
    positive REAL, step_cost REAL NOT NULL DEFAULT 0);
CREATE TABLE IF NOT EXISTS lexicon (
    agent TEXT NOT NULL REFERENCES agents(id), seq INTEGER NOT NULL, word TEXT NOT NULL,
    category TEXT NOT NULL, line TEXT NOT NULL, created REAL NOT NULL,
    PRIMARY KEY (agent, seq));
CREATE TABLE IF NOT EXISTS images (
    id TEXT PRIMARY KEY, agent TEXT NOT NULL REFERENCES agents(id), kind TEXT NOT NULL,
    path TEXT NOT NULL, labels TEXT, created REAL NOT NULL);
CREATE TABLE IF NOT EXISTS dialogues (
    id TEXT PRIMARY KEY, agent TEXT NOT NULL REFERENCES agents(id), seq INTEGER NOT NULL,
    image TEXT NOT NULL REFERENCES images(id), created REAL NOT NULL,
    done INTEGER NOT NULL DEFAULT 0, cost REAL NOT NULL DEFAULT 0,
    updates INTEGER NOT NULL DEFAULT 0, state TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS turns (
    dialogue TEXT NOT NULL REFERENCES dialogues(id), seq INTEGER NOT NULL,
    speaker TEXT NOT NULL, text TEXT NOT NULL, ok INTEGER NOT NULL, acts TEXT NOT NULL,
    semantics TEXT NOT NULL, cost REAL NOT NULL, note TEXT NOT NULL, created REAL NOT NULL,
    PRIMARY KEY (dialogue, seq));
CREATE TABLE IF NOT EXISTS accuracy (
    agent TEXT NOT NULL REFERENCES agents(id), dialogues INTEGER NOT NULL,
    accuracy REAL NOT NULL, PRIMARY KEY (agent, dialogues));
CREATE INDEX IF NOT EXISTS dialogues_by_agent ON dialogues (agent, seq);
"""


class StoreError(TutoringError):
    """A database that cannot be opened or is not one of ours."""


def default_db_path() -> Path:
    """``$DSTTR_DATA/tutor.db``, else the user data directory
    (``$XDG_DATA_HOME/dsttr`` or ``~/.local/share/dsttr``)."""
    env = os.environ.get("DSTTR_DATA")
    if env:
        return Path(env) / "tutor.db"
    base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(base) / "dsttr" / "tutor.db"


def _j(value: Any) -> str:
    return json.dumps(value, ensure_ascii=False, allow_nan=False)


class Store:
    """The database (thread-safe: one connection behind a lock)."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = os.fspath(path)
        if self.path != ":memory:":
            Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
            self._db.row_factory = sqlite3.Row
            self._db.execute("PRAGMA foreign_keys = ON")
            if self.path != ":memory:":
                self._db.execute("PRAGMA journal_mode = WAL")
            self._db.executescript(_SCHEMA)
            row = self._db.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: not a tutoring database ({exc})") from None
        if row is None:
            self._db.execute("INSERT INTO meta VALUES ('schema', ?)", (str(SCHEMA_VERSION),))
        elif row["value"] != str(SCHEMA_VERSION):
            raise StoreError(f"{self.path}: database schema {row['value']}, "
                             f"this program reads {SCHEMA_VERSION}")
        self._lock = threading.RLock()
        self._depth = 0

    def close(self) -> None:
        with self._lock:
            self._db.close()

    @contextmanager
    def transaction(self) -> Iterator[sqlite3.Connection]:
        """One transaction; the writes of a transaction opened inside it (by any method
        of the store, in the same thread) are part of the outer one."""
        with self._lock:
            if self._depth:
                self._depth += 1
                try:
                    yield self._db
                finally:
                    self._depth -= 1
                return
            self._db.execute("BEGIN IMMEDIATE")
            self._depth = 1
            try:
                yield self._db
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            else:
                self._db.execute("COMMIT")
            finally:
                self._depth = 0

    def _one(self, sql: str, args: Sequence[Any]) -> dict[str, Any] | None:
        with self._lock:
            row = self._db.execute(sql, args).fetchone()
        return dict(row) if row is not None else None

    def _all(self, sql: str, args: Sequence[Any]) -> list[dict[str, Any]]:
        with self._lock:
            return [dict(r) for r in self._db.execute(sql, args).fetchall()]

    # ------------------------------------------------------------ agents
    def add_agent(self, agent: str, condition: str, policy: str | None) -> None:
        with self.transaction() as db:
            db.execute("INSERT INTO agents (id, created, condition, policy) VALUES (?, ?, ?, ?)",
                       (agent, time.time(), condition, policy))

    def agent(self, agent: str) -> dict[str, Any] | None:
        return self._one("SELECT * FROM agents WHERE id = ?", (agent,))

    def agents(self) -> list[dict[str, Any]]:
        return self._all("SELECT id, condition, objects_seen, cost FROM agents ORDER BY created", ())

    def save_agent(self, agent: str, *, classifiers: bytes, objects_seen: int, cost: float,
                   positive: float, step_cost: float) -> None:
        with self.transaction() as db:
            db.execute("UPDATE agents SET classifiers = ?, objects_seen = ?, cost = ?, "
                       "positive = ?, step_cost = ? WHERE id = ?",
                       (classifiers, objects_seen, cost, positive, step_cost, agent))

    def set_next_image(self, agent: str, next_image: int) -> None:
        with self.transaction() as db:
            db.execute("UPDATE agents SET next_image = ? WHERE id = ?", (next_image, agent))

    # ------------------------------------------------------------ lexicon
    def add_lexicon(self, agent: str, word: str, category: str, lines: Sequence[str]) -> None:
        with self.transaction() as db:
            (n,) = db.execute("SELECT COUNT(*) FROM lexicon WHERE agent = ?", (agent,)).fetchone()
            for i, line in enumerate(lines):
                db.execute("INSERT INTO lexicon VALUES (?, ?, ?, ?, ?, ?)",
                           (agent, n + i, word, category, line, time.time()))

    def lexicon(self, agent: str) -> list[str]:
        return [r["line"] for r in self._all(
            "SELECT line FROM lexicon WHERE agent = ? ORDER BY seq", (agent,))]

    def lexicon_rows(self, agent: str) -> list[dict[str, Any]]:
        return self._all("SELECT word, category, line FROM lexicon WHERE agent = ? ORDER BY seq",
                         (agent,))

    # ------------------------------------------------------------ images
    def add_image(self, image: str, agent: str, kind: str, path: str,
                  labels: dict[str, str] | None) -> None:
        with self.transaction() as db:
            db.execute("INSERT INTO images VALUES (?, ?, ?, ?, ?, ?)",
                       (image, agent, kind, path, _j(labels) if labels else None, time.time()))

    def image(self, image: str) -> dict[str, Any] | None:
        row = self._one("SELECT * FROM images WHERE id = ?", (image,))
        if row is not None:
            row["labels"] = json.loads(row["labels"]) if row["labels"] else None
        return row

    # ------------------------------------------------------------ dialogues
    def add_dialogue(self, dialogue: str, agent: str, image: str, state: dict[str, Any]) -> int:
        with self.transaction() as db:
            (n,) = db.execute("SELECT COUNT(*) FROM dialogues WHERE agent = ?", (agent,)).fetchone()
            db.execute("INSERT INTO dialogues (id, agent, seq, image, created, state) "
                       "VALUES (?, ?, ?, ?, ?, ?)",
                       (dialogue, agent, n, image, time.time(), _j(state)))
        return int(n)

    def dialogue(self, dialogue: str) -> dict[str, Any] | None:
        row = self._one("SELECT * FROM dialogues WHERE id = ?", (dialogue,))
        if row is not None:
            row["state"] = json.loads(row["state"])
            row["done"] = bool(row["done"])
        return row

    def dialogues(self, agent: str) -> list[dict[str, Any]]:
        rows = self._all("SELECT * FROM dialogues WHERE agent = ? ORDER BY seq", (agent,))
        for r in rows:
            r["state"] = json.loads(r["state"])
            r["done"] = bool(r["done"])
        return rows

    def open_dialogue(self, agent: str) -> str | None:
        row = self._one("SELECT id FROM dialogues WHERE agent = ? AND done = 0 "
                        "ORDER BY seq DESC LIMIT 1", (agent,))
        return row["id"] if row else None

    def add_turns(self, dialogue: str, turns: Sequence[dict[str, Any]],
                  state: dict[str, Any], *, cost: float, done: bool = False,
                  updates: int = 0) -> None:
        """Append ``turns`` to ``dialogue`` and save its state, in one transaction."""
        with self.transaction() as db:
            (n,) = db.execute("SELECT COUNT(*) FROM turns WHERE dialogue = ?",
                              (dialogue,)).fetchone()
            for i, t in enumerate(turns):
                db.execute("INSERT INTO turns VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                           (dialogue, n + i, t["speaker"], t["text"], int(t["ok"]),
                            _j(list(t["acts"])), t["semantics"], float(t["cost"]),
                            t.get("note", ""), time.time()))
            db.execute("UPDATE dialogues SET state = ?, cost = ?, done = ?, updates = ? "
                       "WHERE id = ?", (_j(state), cost, int(done), updates, dialogue))

    def turns(self, dialogue: str) -> list[dict[str, Any]]:
        rows = self._all("SELECT speaker, text, ok, acts, semantics, cost, note FROM turns "
                         "WHERE dialogue = ? ORDER BY seq", (dialogue,))
        for r in rows:
            r["acts"] = json.loads(r["acts"])
            r["ok"] = bool(r["ok"])
        return rows

    # ------------------------------------------------------------ accuracy
    def add_accuracy(self, agent: str, dialogues: int, accuracy: float) -> None:
        with self.transaction() as db:
            db.execute("INSERT OR REPLACE INTO accuracy VALUES (?, ?, ?)",
                       (agent, dialogues, accuracy))

    def accuracy(self, agent: str) -> list[tuple[int, float]]:
        return [(r["dialogues"], r["accuracy"]) for r in self._all(
            "SELECT dialogues, accuracy FROM accuracy WHERE agent = ? ORDER BY dialogues",
            (agent,))]
