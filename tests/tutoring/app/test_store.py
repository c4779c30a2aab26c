from __future__ import annotations

from pathlib import Path

import pytest

from tutoring.app.store import Store, StoreError


def test_everything_written_is_there_after_reopening(tmp_path: Path) -> None:
    db = tmp_path / "t.db"
    s = Store(db)
    s.add_agent("a", "T-UC+CD", None)
    s.save_agent("a", classifiers=b"blob", objects_seen=3, cost=4.5, positive=0.85, step_cost=1.0)
    s.add_lexicon("a", "pink", "color", ["pink concept pink color", "pink attr_adj pink color"])
    s.add_image("i", "a", "upload", "/x.png", None)
    s.add_dialogue("d", "a", "i", {"agreed": {}})
    s.add_turns("d", [{"speaker": "T", "text": "what is this ?", "ok": True, "acts": ["ask"],
                       "semantics": "[...]", "cost": 3.0}], {"agreed": {"color": "red"}}, cost=3.0)
    s.add_accuracy("a", 10, 0.4)
    s.close()
    t = Store(db)
    a = t.agent("a")
    assert a is not None and (a["condition"], a["classifiers"], a["objects_seen"]) == ("T-UC+CD", b"blob", 3)
    assert t.lexicon("a") == ["pink concept pink color", "pink attr_adj pink color"]
    assert t.dialogue("d")["state"] == {"agreed": {"color": "red"}}  # type: ignore[index]
    assert t.turns("d")[0]["acts"] == ["ask"] and t.open_dialogue("a") == "d"
    assert t.accuracy("a") == [(10, 0.4)]


def test_a_file_that_is_no_database_is_refused(tmp_path: Path) -> None:
    bad = tmp_path / "bad.db"
    bad.write_bytes(b"this is not sqlite" * 100)
    with pytest.raises(StoreError):
        Store(bad)


def test_a_transaction_inside_a_transaction_is_part_of_it(tmp_path: Path) -> None:
    s = Store(tmp_path / "t.db")
    with pytest.raises(RuntimeError), s.transaction():
        s.add_agent("a", "L+UC+CD", None)  # its own transaction, nested
        s.add_lexicon("a", "pink", "color", ["pink concept pink color"])
        raise RuntimeError("the outer one fails")
    assert s.agent("a") is None and s.lexicon("a") == []
    with s.transaction():
        s.add_agent("b", "L+UC+CD", None)
    assert s.agent("b") is not None
