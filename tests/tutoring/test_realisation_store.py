"""The realiser's disk memo: keyed by all the code that computes what it stores, checked
on load, JSON only; a stale, damaged or altered entry never changes a result."""

from __future__ import annotations

import json
import shutil
import sqlite3
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tutoring.realiser as R
from tutoring.memo import checksum
from tutoring.moves import Ask, Check, Tell
from tutoring.realisation_store import RealisationStore, StoredRealisation, history_key
from tutoring.realiser import Language

ROOT = Path(__file__).resolve().parents[2]
RED = (("color", "red"),)


def dialogue(lang: Language, cd: bool = False) -> list[Any]:
    q = lang.say((), "L", Ask(("color",)), cd=cd)
    a = lang.say(q.history, "T", Tell(RED), cd=cd)
    c = lang.say(a.history, "L", Check((("shape", "square"),)), cd=cd)
    return [(n.words, n.acts, n.lessons, n.agreed) for n in (q, a, c)]


@pytest.fixture(scope="module")
def fresh() -> list[Any]:
    return dialogue(Language())


def test_stored_realisation_round_trips() -> None:
    s = StoredRealisation([["no"], ["it", "is", "red"]], "", [1, ["in context", "x"]])
    assert StoredRealisation.from_json(json.loads(json.dumps(s.to_json()))) == s
    assert s.words == ("no", "it", "is", "red")
    h = (("L", Ask(("color",))),)
    assert history_key(True, h) != history_key(False, h)


def test_the_key_holds_the_modules_that_make_lessons() -> None:
    names = {p.relative_to(ROOT).as_posix() for p in R.key_sources()}
    assert {"grounding/learning.py", "grounding/scene.py", "tutoring/grounded.py",
            "tutoring/goals.py", "tutoring/moves.py", "tutoring/realiser.py"} <= names


def test_realisations_are_reused_from_disk(tmp_path: Path, fresh: list[Any]) -> None:
    a = Language.on_disk(cache_dir=tmp_path)
    assert dialogue(a) == fresh and a.misses >= 3
    a.save()
    b = Language.on_disk(cache_dir=tmp_path)
    assert b.stored() == a.misses and dialogue(b) == fresh and b.misses == 0
    assert not list(tmp_path.glob("*.pkl"))


def test_an_edited_dependency_misses(tmp_path: Path, monkeypatch: Any,
                                     fresh: list[Any]) -> None:
    learning = ROOT / "grounding" / "learning.py"
    copy = tmp_path / "grounding" / "learning.py"  # a copy the fingerprint reads instead
    copy.parent.mkdir()
    shutil.copy(learning, copy)
    sources = tuple(copy if p == learning else p for p in R.key_sources())
    monkeypatch.setattr(R, "key_sources", lambda: sources)
    a = Language.on_disk(cache_dir=tmp_path)
    dialogue(a)
    a.save()
    assert Language.on_disk(cache_dir=tmp_path).stored() == a.misses  # the same code: hits
    copy.write_text(copy.read_text() + "\n_EDITED = True\n")  # what computes lessons changed
    b = Language.on_disk(cache_dir=tmp_path)
    assert a.store is not None and b.fingerprint() != a.store.producer
    assert b.stored() == 0 and dialogue(b) == fresh and b.misses == a.misses


def _rows(path: Path) -> list[tuple[str, str, str]]:
    c = sqlite3.connect(path)
    rows = c.execute("SELECT key, producer, value FROM memo").fetchall()
    c.close()
    return rows


def _rewrite(path: Path, key: str, value: str, producer: str, check: str | None = None) -> None:
    c = sqlite3.connect(path)
    c.execute("UPDATE memo SET value = ?, checksum = ? WHERE key = ?",
              (value, check if check is not None else checksum(key, producer, value), key))
    c.commit()
    c.close()


def _stored(tmp_path: Path) -> tuple[Path, Language]:
    a = Language.on_disk(cache_dir=tmp_path)
    dialogue(a)
    a.save()
    assert a.store is not None
    return a.store.path, a


@pytest.mark.parametrize("edit", ["words", "checksum", "json", "plan"])
def test_a_damaged_or_altered_entry_is_recomputed(tmp_path: Path, fresh: list[Any],
                                                  edit: str) -> None:
    path, a = _stored(tmp_path)
    for key, producer, value in _rows(path):
        d = json.loads(value)
        if edit == "words":  # consistent checksum, wrong words: caught by the check
            d["segments"] = [["this", "is", "blue"]]
            _rewrite(path, key, json.dumps(d), producer)
        elif edit == "checksum":
            _rewrite(path, key, value, producer, check="0" * 64)
        elif edit == "json":
            _rewrite(path, key, value[:-3], producer)
        else:
            d["plan"] = [7, []]
            _rewrite(path, key, json.dumps(d), producer)
    b = Language.on_disk(cache_dir=tmp_path)
    assert dialogue(b) == fresh and b.misses == a.misses


def test_a_planted_file_runs_no_code(tmp_path: Path, fresh: list[Any]) -> None:
    import pickle

    a = Language.on_disk(cache_dir=tmp_path)
    assert a.store is not None
    a.store.path.parent.mkdir(parents=True, exist_ok=True)
    a.store.path.write_bytes(pickle.dumps({"x": print}))
    b = Language.on_disk(cache_dir=tmp_path)
    assert dialogue(b) == fresh
    b.save()
    assert Language.on_disk(cache_dir=tmp_path).stored() == b.misses > 0


WORDS = ["this", "is", "a", "red", "blue", "square", "circle", "no", "yes", "what", "colour",
         "?", "it", "not", "shape"]


@pytest.fixture(scope="module")
def template() -> Path:
    """A cache folder holding the stored realisations of :func:`dialogue`."""
    tmp = Path(tempfile.mkdtemp())
    _stored(tmp)
    return tmp


@settings(max_examples=8, deadline=None)
@given(segments=st.lists(st.lists(st.sampled_from(WORDS), min_size=1, max_size=5),
                         min_size=1, max_size=2), which=st.integers(0, 2))
def test_a_stored_realisation_is_checked_before_use(template: Path, fresh: list[Any],
                                                    segments: list[list[str]],
                                                    which: int) -> None:
    tmp = Path(tempfile.mkdtemp())
    shutil.copytree(template, tmp, dirs_exist_ok=True)
    (path,) = tmp.glob("*.sqlite")
    key, producer, value = sorted(_rows(path))[which]
    d = json.loads(value)
    d["segments"] = segments
    _rewrite(path, key, json.dumps(d), producer)
    assert dialogue(Language.on_disk(cache_dir=tmp)) == fresh


def test_the_store_api(tmp_path: Path) -> None:
    s = RealisationStore(tmp_path / "r.sqlite", "p")
    h = (("L", Ask(("color",))),)
    assert s.get(True, h) is None
    s.put(True, h, StoredRealisation([["what", "colour", "?"]], "", [0, ["in context"]]))
    assert s.unsaved == 1
    s.save()
    got = RealisationStore(tmp_path / "r.sqlite", "p").get(True, h)
    assert got is not None and got.words == ("what", "colour", "?")
    assert RealisationStore(tmp_path / "r.sqlite", "q").get(True, h) is None
