"""The study journal: checksummed lines; a line cut short or altered is never used."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tutoring.journal import JournalWriter, journal_line, read_journal
from tutoring.results import Curve, FoldResult, Transcript


def fold(k: int, arm: str = "L+UC+CD") -> FoldResult:
    c = Curve((0, 10, 20), (0.0, 0.4 + k / 100, 0.6), (0.0, 9.0, 13.5 + k), (0.9,) * 3,
              (0, 4, 8))
    t = (Transcript(0, [("L", "what colour is this ?", ("ask(colour)",), 2.0)], 2.0),)
    return FoldResult(arm, k, 100 + k, c, 1.5, 0.5, t if k == 0 else ())


def write(path: Path, n: int, key: str = "s") -> None:
    with JournalWriter(path) as w:
        for k in range(n):
            w.append(key, "p", fold(k))


def test_round_trip_keeps_everything_but_the_timings_in_equality(tmp_path: Path) -> None:
    path = tmp_path / "j.jsonl"
    write(path, 3)
    state = read_journal(path, "s")
    assert state.done == {("p", "L+UC+CD", k): fold(k) for k in range(3)}
    assert state.done[("p", "L+UC+CD", 0)].transcripts == fold(0).transcripts
    assert (state.damaged, state.other) == (0, 0)


def test_lines_of_other_studies_are_kept_apart(tmp_path: Path) -> None:
    path = tmp_path / "j.jsonl"
    write(path, 2, key="a")
    write(path, 1, key="b")
    assert len(read_journal(path, "a").done) == 2 and read_journal(path, "a").other == 1
    assert list(read_journal(path, "b").done) == [("p", "L+UC+CD", 0)]
    assert read_journal(tmp_path / "none.jsonl", "a").done == {}


def test_an_altered_line_is_damaged(tmp_path: Path) -> None:
    path = tmp_path / "j.jsonl"
    write(path, 2)
    lines = path.read_text().splitlines()
    d = json.loads(lines[0])
    d["result"]["curve"]["accuracy"][-1] = 0.99  # well-formed, but not what was computed
    path.write_text(json.dumps(d) + "\n" + lines[1] + "\n")
    state = read_journal(path, "s")
    assert list(state.done) == [("p", "L+UC+CD", 1)] and state.damaged == 1


def test_appending_after_a_cut_line_starts_a_new_line(tmp_path: Path) -> None:
    path = tmp_path / "j.jsonl"
    write(path, 2)
    text = path.read_text()
    path.write_text(text[:-30])  # the second line cut short
    write(path, 1)
    state = read_journal(path, "s")
    assert state.damaged == 1 and list(state.done) == [("p", "L+UC+CD", 0)]
    assert path.read_text().endswith("\n")


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000))
def test_a_journal_cut_anywhere_gives_only_whole_folds(cut: int) -> None:
    path = Path(tempfile.mkdtemp()) / "j.jsonl"
    write(path, 3)
    data = path.read_bytes()
    cut %= len(data) + 1
    path.write_bytes(data[:cut])
    state = read_journal(path, "s")
    whole = data[:cut].count(b"\n")
    assert state.done == {("p", "L+UC+CD", k): fold(k) for k in range(whole)}
    assert state.damaged == (0 if cut in (0, len(data)) or data[cut - 1:cut] == b"\n" else 1)


def test_journal_line_is_one_line() -> None:
    line = journal_line("s", "p", fold(0))
    assert line.endswith("\n") and line.count("\n") == 1
