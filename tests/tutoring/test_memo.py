"""The disk memo: JSON in SQLite, every entry checked; whatever is damaged is a miss."""

from __future__ import annotations

import pickle
import sqlite3
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tutoring.memo import DiskMemo, checksum

VALUE = {"words": ["a", "square"], "acts": ["info(shape=square)"], "n": 3}


def stored(tmp_path: Path, producer: str = "p1") -> Path:
    path = tmp_path / "memo.sqlite"
    m = DiskMemo(path, producer)
    m.put("k", VALUE)
    m.put("j", [1, 2])
    m.flush()
    m.close()
    return path


def test_round_trip_and_first_value_stays(tmp_path: Path) -> None:
    path = stored(tmp_path)
    m = DiskMemo(path, "p1")
    assert m.get("k") == VALUE and m.get("j") == [1, 2] and m.get("absent") is None
    assert (m.hits, m.misses, m.damaged) == (2, 1, 0)
    m.put("k", "other")
    m.flush()
    assert DiskMemo(path, "p1").get("k") == VALUE
    assert len(DiskMemo(path, "p1")) == 2


def test_another_producer_misses_and_replaces(tmp_path: Path) -> None:
    path = stored(tmp_path)
    m = DiskMemo(path, "p2")
    assert m.get("k") is None and m.damaged == 0
    m.put("k", "new")
    m.flush()
    assert DiskMemo(path, "p2").get("k") == "new" and DiskMemo(path, "p1").get("k") is None


def _edit(path: Path, sql: str) -> None:
    c = sqlite3.connect(path)
    c.execute(sql)
    c.commit()
    c.close()


@pytest.mark.parametrize("sql", [
    "UPDATE memo SET value = '{\"words\": [\"a\", \"circle\"]}' WHERE key = 'k'",
    "UPDATE memo SET checksum = 'x' WHERE key = 'k'",
    "UPDATE memo SET value = 'not json' WHERE key = 'k'",
    "UPDATE memo SET value = 7 WHERE key = 'k'",
])
def test_an_altered_entry_is_a_miss_and_is_dropped(tmp_path: Path, sql: str) -> None:
    path = stored(tmp_path)
    _edit(path, sql)
    m = DiskMemo(path, "p1")
    assert m.get("k") is None and m.damaged == 1
    assert m.get("j") == [1, 2]  # the others are still good
    assert DiskMemo(path, "p1").get("k") is None and len(DiskMemo(path, "p1")) == 1


def test_a_recomputed_entry_is_checksummed_again(tmp_path: Path) -> None:
    path = stored(tmp_path)
    _edit(path, "UPDATE memo SET checksum = 'x' WHERE key = 'k'")
    m = DiskMemo(path, "p1")
    assert m.get("k") is None
    m.put("k", VALUE)
    m.flush()
    assert DiskMemo(path, "p1").get("k") == VALUE


@pytest.mark.parametrize("damage", ["truncate", "garbage", "zero", "empty"])
def test_a_damaged_file_is_set_aside_and_rebuilt(tmp_path: Path, damage: str) -> None:
    path = stored(tmp_path)
    data = path.read_bytes()
    path.write_bytes({"truncate": data[: len(data) // 3], "garbage": b"\x93NUMPY" * 999,
                      "zero": b"\0" * len(data), "empty": b""}[damage])
    m = DiskMemo(path, "p1")
    assert m.get("k") is None
    m.put("k", VALUE)
    m.flush()
    assert DiskMemo(path, "p1").get("k") == VALUE


class _Planted:
    def __reduce__(self) -> tuple[object, ...]:
        return (Path.touch, (Path(tempfile.gettempdir()) / "dsttr-planted-ran",))


def test_a_planted_pickle_runs_no_code(tmp_path: Path) -> None:
    marker = Path(tempfile.gettempdir()) / "dsttr-planted-ran"
    marker.unlink(missing_ok=True)
    path = tmp_path / "memo.sqlite"
    path.write_bytes(pickle.dumps({"k": _Planted()}))
    m = DiskMemo(path, "p1")
    assert m.get("k") is None and not marker.exists()
    m.put("k", 1)
    m.flush()
    assert DiskMemo(path, "p1").get("k") == 1 and not marker.exists()


def test_an_unwritable_place_only_loses_the_work(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("x")
    m = DiskMemo(tmp_path / "file" / "memo.sqlite", "p1")  # its folder is a file
    m.put("k", 1)
    m.flush()
    assert m.get("k") is None


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 200), st.integers(0, 255))
def test_a_damaged_entry_is_a_miss(position: int, byte: int) -> None:
    path = stored(Path(tempfile.mkdtemp()))
    c = sqlite3.connect(path)
    (value,) = c.execute("SELECT value FROM memo WHERE key = 'k'").fetchone()
    raw = bytearray(value.encode())
    raw[position % len(raw)] = byte
    c.execute("UPDATE memo SET value = ? WHERE key = 'k'", (raw.decode("latin-1"),))
    c.commit()
    c.close()
    assert DiskMemo(path, "p1").get("k") in (VALUE, None)  # never another value


def test_checksum_separates_its_parts() -> None:
    assert checksum("ab", "c", "d") != checksum("a", "bc", "d")


def test_a_memo_used_from_another_thread_keeps_its_file(tmp_path: Path) -> None:
    """The server answers requests from a pool of threads: a memo opened in one and read
    in another is no damaged file."""
    import threading

    path = tmp_path / "memo.sqlite"
    memo = DiskMemo(path, producer="p")
    memo.put("k", [1, 2])
    memo.flush()  # opened in this thread
    got: list[object] = []
    t = threading.Thread(target=lambda: got.append(memo.get("k")))
    t.start()
    t.join()
    assert got == [[1, 2]] and memo.damaged == 0 and path.exists()
    assert not path.with_name(path.name + ".damaged").exists()
