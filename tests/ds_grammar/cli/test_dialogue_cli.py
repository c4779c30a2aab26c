"""``dsttr generate`` / ``dsttr dialogue`` (ds_grammar/cli/dialogue_cli.py): the JSON contracts."""

from __future__ import annotations

import io
import json
import sys

import pytest

from ds_grammar.cli.dialogue_cli import dialogue_records, split_turn
from ds_grammar.dialogue.speech_acts import DEFAULT_GRAMMAR
from ttr.parse import parse as rt
from ttr.subtype import is_subtype
from tutoring.cli import main

KEYS = {"dialogue", "speaker", "text", "ok", "semantics", "context", "acts"}


def _run(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], argv: list[str],
         stdin: str = "") -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_dialogue_json(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", "--json", "-"],
                        "T: what colour is this?\nL: red.\n\nusr: is this red?\nsys: no.\n")
    recs = [json.loads(line) for line in out.splitlines()]
    assert code == 0
    assert [set(r) for r in recs] == [KEYS] * 4
    assert [(r["dialogue"], r["speaker"], r["acts"]) for r in recs] == [
        (0, "T", ["ask(colour)"]), (0, "L", ["info(colour=red)"]),
        (1, "usr", ["polar(colour=red)"]), (1, "sys", ["reject"])]
    assert recs[0]["context"] == "[]"
    assert is_subtype(rt(recs[1]["context"]), rt("[x==red : e|p==color(x) : t]"), relabel=True)
    assert is_subtype(rt(recs[3]["context"]), rt("[e : es|p==neg(e) : t]"), relabel=True)


def test_dialogue_pretokenized_and_failure_exit(monkeypatch: pytest.MonkeyPatch,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", "--pretokenized", "--json", "-"],
                        "T: what color is this ?\nL: blorp red .\n")
    recs = [json.loads(line) for line in out.splitlines()]
    assert code == 1 and [r["ok"] for r in recs] == [True, False]
    assert recs[1]["acts"] == ["info(colour=red)"]  # the unknown word is skipped


def test_dialogue_bad_line_is_usage(monkeypatch: pytest.MonkeyPatch,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(monkeypatch, capsys, ["dialogue", "--json", "-"], "no speaker\n")
    assert code == 2 and "SPEAKER" in err


def test_dialogue_interactive(monkeypatch: pytest.MonkeyPatch,
                              capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue"], "T: is this red?\nL: yes.\n")
    assert code == 0
    assert "acts:    polar(colour=red)" in out and "acts:    accept" in out
    assert "context: [" in out and "ok   red" in out


def test_dialogue_minus_cd(monkeypatch: pytest.MonkeyPatch,
                           capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", "--minus-cd", "--json", "-"],
                        "T: what shape is this?\nL: a square.\n")
    recs = [json.loads(line) for line in out.splitlines()]
    assert code == 1 and recs[1]["ok"] is False and recs[1]["context"] == "[]"


def test_generate_json(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    goal = ("[x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|"
            "p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")
    code, out, err = _run(monkeypatch, capsys, ["generate", "--json", "-"],
                          goal + "\n[x1==blorp : e|head==x1 : e]\n")
    recs = [json.loads(line) for line in out.splitlines()]
    assert code == 1 and "no sentence" in err
    assert set(recs[0]) == {"goal", "ok", "words", "text", "semantics"}
    assert recs[0]["ok"] and recs[0]["words"] == ["this", "is", "red"]
    assert recs[0]["text"] == "this is red"
    assert recs[1] == {"goal": "[x1==blorp : e|head==x1 : e]", "ok": False, "words": [],
                       "text": None, "semantics": None}


def test_generate_plain(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["generate", "[e1==yes : es|head==e1 : es]"])
    assert code == 0 and out.strip() == "yes"


def test_generate_bad_grammar_is_usage(monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(monkeypatch, capsys, ["generate", "[]", "--grammar", "/nonexistent"])
    assert code == 2 and "no grammar folder" in err


def test_split_turn() -> None:
    assert split_turn("T:  what is this?") == ("T", "what is this?")
    assert split_turn("what is this?") is None


def test_dialogue_records_participants() -> None:
    recs = list(dialogue_records(["usr: show me another one", "sys: ok."], DEFAULT_GRAMMAR))
    assert "x1==sys" in recs[0]["semantics"] or "==sys" in recs[0]["semantics"]
