"""A persistent memo that cannot lie: JSON values in SQLite, each entry with the
fingerprint of what produced it and a checksum.

:class:`DiskMemo` maps text keys to JSON values in one SQLite file. Every entry stores
``producer`` (the fingerprint of the code and data that computed it: a caller passes
everything its values depend on) and a SHA-256 checksum over key, producer and value. An
entry is used only when its producer is the memo's and its checksum holds; anything else
(a damaged value, an entry of other code, a file that is not a database at all) is a
miss: the caller recomputes, and the bad entry is dropped or the file replaced. Nothing is
ever unpickled: a value is JSON text, and loading it runs no code (law
``test_a_damaged_entry_is_a_miss``).

Writes are buffered (:meth:`DiskMemo.put`) and committed by :meth:`DiskMemo.flush` in one
transaction; several processes may share the file (SQLite's locking), and a write that
cannot get the lock in time is dropped (a memo only saves work). Within a process any
thread may use a memo (one at a time: the server answers requests from a pool of threads).

>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "memo.sqlite"
>>> memo = DiskMemo(path, producer="code-v1")
>>> memo.get("k") is None
True
>>> memo.put("k", {"words": ["a", "square"]}); memo.flush()
>>> DiskMemo(path, producer="code-v1").get("k")
{'words': ['a', 'square']}
>>> DiskMemo(path, producer="code-v2").get("k") is None   # other code: a miss
True
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sqlite3
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

__all__ = ["DiskMemo", "checksum"]

_SCHEMA = "dsttr-memo/1"
_TIMEOUT = 10.0  # seconds a writer waits for another process's lock


def checksum(key: str, producer: str, value: str) -> str:
    """The SHA-256 of an entry (key, producer and JSON value text, separated).

    >>> checksum("k", "p", "1") != checksum("k", "p", "2")
    True
    """
    h = hashlib.sha256()
    for part in (key, producer, value):
        b = part.encode("utf-8")
        h.update(len(b).to_bytes(8, "big"))
        h.update(b)
    return h.hexdigest()


class DiskMemo:
    """Text keys to JSON values, in the SQLite file ``path`` (created on first write).

    ``get`` counts :attr:`hits`, :attr:`misses` and :attr:`damaged` (entries found but
    not used: checksum wrong, value not JSON, or the file unreadable).
    """

    def __init__(self, path: Path | str, producer: str) -> None:
        self.path = Path(path)
        self.producer = producer
        self.hits = 0
        self.misses = 0
        self.damaged = 0
        self._pending: dict[str, str] = {}
        self._conn: sqlite3.Connection | None = None
        self._broken = False
        self._lock = threading.RLock()

    # ------------------------------------------------------------ the file
    def _connect(self) -> sqlite3.Connection:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        conn = sqlite3.connect(self.path, timeout=_TIMEOUT, isolation_level=None,
                               check_same_thread=False)  # any thread, one at a time (_lock)
        try:
            conn.execute(
                "CREATE TABLE IF NOT EXISTS memo (key TEXT PRIMARY KEY, producer TEXT NOT NULL,"
                " value TEXT NOT NULL, checksum TEXT NOT NULL)"
            )
            conn.execute("CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, value TEXT)")
            row = conn.execute("SELECT value FROM meta WHERE name = 'schema'").fetchone()
            if row is None:
                conn.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (_SCHEMA,))
                row = conn.execute("SELECT value FROM meta WHERE name = 'schema'").fetchone()
            if row is None or row[0] != _SCHEMA:
                raise sqlite3.DatabaseError(f"not a {_SCHEMA} file")
        except BaseException:
            conn.close()
            raise
        return conn

    def _open(self, create: bool) -> sqlite3.Connection | None:
        with self._lock:
            if self._conn is not None:
                return self._conn
            if self._broken or (not create and not self.path.exists()):
                return None
            try:
                self._conn = self._connect()
            except sqlite3.OperationalError:
                self._broken = True  # locked or unwritable: go on without the file
            except (sqlite3.DatabaseError, OSError):
                self.damaged += 1
                self._set_aside()
                try:
                    self._conn = self._connect()
                except (sqlite3.Error, OSError):
                    self._broken = True
            return self._conn

    def _set_aside(self) -> None:
        """The file is not a memo (damaged, or something else): move it out of the way."""
        if self._conn is not None:
            with contextlib.suppress(sqlite3.Error):
                self._conn.close()
            self._conn = None
        with contextlib.suppress(OSError):
            os.replace(self.path, self.path.with_name(self.path.name + ".damaged"))
        for suffix in ("-journal", "-wal", "-shm"):
            with contextlib.suppress(OSError):
                self.path.with_name(self.path.name + suffix).unlink(missing_ok=True)

    def close(self) -> None:
        """Commit what is pending and close the file."""
        with self._lock:
            self.flush()
            if self._conn is not None:
                self._conn.close()
                self._conn = None

    # ------------------------------------------------------------ entries
    def get(self, key: str) -> Any | None:
        """The value stored under ``key`` by this producer, or None (a miss)."""
        with self._lock:
            pending = self._pending.get(key)
            if pending is not None:
                self.hits += 1
                return json.loads(pending)
            row = self._row(key)
            if row is None:
                self.misses += 1
                return None
            producer, value, check = row
            if producer != self.producer:
                self.misses += 1
                return None
            try:
                if not isinstance(value, str) or check != checksum(key, producer, value):
                    raise ValueError("checksum")
                out = json.loads(value)
            except ValueError:
                self.damaged += 1
                self.misses += 1
                self._drop(key)
                return None
            self.hits += 1
            return out

    def _row(self, key: str) -> tuple[Any, Any, Any] | None:
        with self._lock:
            conn = self._open(create=False)
            if conn is None:
                return None
            try:
                row = conn.execute(
                    "SELECT producer, value, checksum FROM memo WHERE key = ?", (key,)
                ).fetchone()
            except sqlite3.OperationalError:
                return None
            except sqlite3.DatabaseError:
                self.damaged += 1
                self._set_aside()
                return None
            return None if row is None else (row[0], row[1], row[2])

    def _drop(self, key: str) -> None:
        with self._lock:
            conn = self._open(create=False)
            if conn is not None:
                with contextlib.suppress(sqlite3.Error):
                    conn.execute("DELETE FROM memo WHERE key = ?", (key,))

    def put(self, key: str, value: Any) -> None:
        """Store ``value`` (JSON-able) under ``key`` at the next :meth:`flush`."""
        text = json.dumps(value, separators=(",", ":"), allow_nan=False)
        with self._lock:
            self._pending[key] = text

    @property
    def pending(self) -> int:
        return len(self._pending)

    def flush(self) -> None:
        """Write the pending entries in one transaction (an entry already stored by this
        producer is kept: the first value stays) and drop the entries of other
        producers."""
        with self._lock:
            if not self._pending:
                return
            conn = self._open(create=True)
            if conn is None:
                self._pending.clear()
                return
            rows = [(k, self.producer, v, checksum(k, self.producer, v))
                    for k, v in self._pending.items()]
            try:
                with _transaction(conn):
                    conn.executemany(
                        "INSERT INTO memo VALUES (?, ?, ?, ?) ON CONFLICT(key) DO UPDATE SET "
                        "producer = excluded.producer, value = excluded.value, "
                        "checksum = excluded.checksum WHERE memo.producer != excluded.producer",
                        rows,
                    )
                    # entries of other code are never used again: drop them
                    conn.execute("DELETE FROM memo WHERE producer != ?", (self.producer,))
            except sqlite3.OperationalError:
                pass  # locked by another process for too long: the entries are only work saved
            except sqlite3.DatabaseError:
                self.damaged += 1
                self._set_aside()
            self._pending.clear()

    def __len__(self) -> int:
        """The entries of this producer (stored and pending)."""
        with self._lock:
            conn = self._open(create=False)
            stored = 0
            if conn is not None:
                with contextlib.suppress(sqlite3.Error):
                    (stored,) = conn.execute("SELECT COUNT(*) FROM memo WHERE producer = ? AND "
                                             "key NOT IN (SELECT value FROM json_each(?))",
                                             (self.producer, json.dumps(list(self._pending)))
                                             ).fetchone()
            return int(stored) + len(self._pending)


@contextlib.contextmanager
def _transaction(conn: sqlite3.Connection) -> Iterator[None]:
    conn.execute("BEGIN IMMEDIATE")
    try:
        yield
    except BaseException:
        conn.execute("ROLLBACK")
        raise
    conn.execute("COMMIT")
