"""Atomic writes: the old file or the new one, never half of one, nothing left behind."""

from __future__ import annotations

from pathlib import Path

import pytest

from tutoring.atomic import atomic_path, write_text_atomic


def test_a_failed_write_keeps_the_old_file(tmp_path: Path) -> None:
    target = write_text_atomic(tmp_path / "f.txt", "old\n")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("crash in the middle")
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_a_write_replaces_and_is_readable(tmp_path: Path) -> None:
    target = write_text_atomic(tmp_path / "a" / "f.txt", "one")
    write_text_atomic(target, "two")
    assert target.read_text() == "two" and (target.stat().st_mode & 0o777) == 0o644
