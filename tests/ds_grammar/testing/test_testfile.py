"""ds_grammar/testing/testfile.py: reading grammar test files, every problem located."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar.dialogue.speech_acts import SpeechAct
from ds_grammar.errors import GrammarError, GrammarErrors, GrammarSyntaxError
from ds_grammar.testing.testfile import (
    DialogueTest,
    FailTest,
    ParseTest,
    read_test_file,
    read_test_text,
)
from ttr.parse import parse

TEXT = """\
# first line a comment
parse: this is red .
  semantics: [x==this : e
             |y==red : e]
  acts: info(colour=red), ack
  complete: no

fail: this are red .
dialogue: two turns
  T: what is this ?
    acts: none
  L: a square .
    agreed: [x : e]
    ok: yes
  Tutor: good
"""


def test_items_and_checks() -> None:
    tests = read_test_text(TEXT, "t.txt")
    parse_item, fail_item, dialogue = tests.items
    assert isinstance(parse_item, ParseTest) and parse_item.text == "this is red ."
    assert parse_item.where.line == 2 and parse_item.where.file == "t.txt"
    sem, acts, complete = parse_item.checks
    assert sem.value == parse("[x==this : e|y==red : e]") and sem.where.line == 3
    assert acts.value == (SpeechAct("info", (("colour", "red"),)), SpeechAct("ack"))
    assert complete.value is False
    assert isinstance(fail_item, FailTest) and fail_item.where.line == 8
    assert isinstance(dialogue, DialogueTest) and dialogue.title == "two turns"
    assert [(t.speaker, t.text) for t in dialogue.turns] == [
        ("T", "what is this ?"), ("L", "a square ."), ("Tutor", "good")]
    assert dialogue.turns[0].checks[0].value == ()
    assert [c.key for c in dialogue.turns[1].checks] == ["agreed", "ok"]


def problems(text: str) -> list[GrammarError]:
    with pytest.raises(GrammarError) as info:
        read_test_text(text, "t.txt")
    err = info.value
    return err.errors if isinstance(err, GrammarErrors) else [err]


@pytest.mark.parametrize("text, where, message", [
    ("parse: a\n  semantic: [x : e]", (2, 3), "unknown key 'semantic:'"),
    ("parse:\n", (1, 7), "nothing after 'parse:'"),
    ("Semantics: [x : e]", (1, 1), "a turn 'Semantics:' outside a dialogue"),
    ("  acts: ack\n", (1, 3), "'acts:' cannot come here"),
    ("  + x\n", (1, 3), "a line starts with parse:, fail:, dialogue:"),
    ("dialogue: d\nparse: x", (1, 1), "a dialogue needs turns"),
    ("parse: a\n  complete: maybe", (2, 13), "'complete:' is yes or no, not 'maybe'"),
    ("parse: a\n  agreed: [x : e]", (2, 3), "'agreed:' is not a check of a parse: item"),
    ("fail: a\n  acts: ack", (2, 3), "'acts:' is not a check of a fail: item"),
    ("parse: a\n  acts: ack\n  acts: ack", (3, 3), "'acts:' given twice"),
    ("parse: a\n  semantics: [x : e|]", (2, 20), "bad record type"),
    ("parse: a\n  semantics: [x : e\n             |y  e]", (3, 18), "bad record type"),
    ("parse: a\n  acts: info(colour=red", (2, 9), "unbalanced brackets in the acts"),
    ("parse: a\n  acts: ack, (x)", (2, 14), "not a speech act: '(x)'"),
    ("dialogue: d\n  T:\n", (2, 3), "nothing after 'T:'"),
])
def test_problems_are_located(text: str, where: tuple[int, int], message: str) -> None:
    err = problems(text)[0]
    assert isinstance(err, GrammarSyntaxError)
    assert (err.line, err.column) == where, str(err)
    assert message in err.message, str(err)
    assert err.file == "t.txt" and err.text == text.splitlines()[where[0] - 1]
    assert str(err).startswith(f"t.txt:{where[0]}:{where[1]}: ")


def test_every_problem_is_reported() -> None:
    found = problems("parse: a\n  complete: maybe\nfail: b\n  acts: ack\nparse: c\n  ok: yes\n")
    assert [e.line for e in found] == [2, 4, 6]


def test_misspelt_key_gets_a_suggestion() -> None:
    (err,) = problems("parse: a\n  agred: [x : e]")
    assert err.hint == "did you mean 'agreed:'?"


def test_read_file_and_unreadable_file(tmp_path: Path) -> None:
    path = tmp_path / "t.txt"
    path.write_text(TEXT, encoding="utf-8")
    assert len(read_test_file(path).items) == 3
    with pytest.raises(GrammarError, match="cannot read the test file"):
        read_test_file(tmp_path / "missing.txt")
    path.write_bytes(b"parse: \xff\n")
    with pytest.raises(GrammarError, match="cannot read the test file"):
        read_test_file(path)


def test_windows_line_ends_and_no_final_newline() -> None:
    tests = read_test_text("parse: this is red .\r\n  complete: yes\r\nfail: x y", "t.txt")
    assert tests.items[0].text == "this is red ." and tests.items[1].text == "x y"
