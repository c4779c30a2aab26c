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

KEYS = {"dialogue", "speaker", "text", "ok", "failed", "semantics", "added", "retracted", "acts"}


def _run(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], argv: list[str],
         stdin: str = "") -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_dialogue_json(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", "--json", "--context", "-"],
                        "T: what colour is this?\nL: red.\n\nusr: is this red?\nsys: no.\n")
    recs = [json.loads(line) for line in out.splitlines()]
    assert code == 0
    assert [set(r) for r in recs] == [KEYS | {"context"}] * 4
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
    assert [r["failed"] for r in recs] == [[], [{"word": "blorp", "position": 1, "unknown": True}]]


def test_dialogue_bad_line_is_bad_input(monkeypatch: pytest.MonkeyPatch,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(monkeypatch, capsys, ["dialogue", "--json", "-"], "no speaker\n")
    assert code == 1 and "SPEAKER" in err and err.count("\n") == 1
    code, _, err = _run(monkeypatch, capsys, ["dialogue", "--json", "-"], "x " * 500_000 + "\n")
    assert code == 1 and len(err) < 300


def test_dialogue_for_people(monkeypatch: pytest.MonkeyPatch,
                             capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue"], "T: is this red?\nL: yes.\n")
    assert code == 0
    lines = out.splitlines()
    assert lines[:2] == ["T: is this red?", "   acts    polar(colour=red)"]
    assert lines[2:4] == ["L: yes.", "   acts    accept"]
    assert lines[4].startswith("   + [x2==red : e|") and lines[-1].startswith("agreed: [")


def test_dialogue_words_pretty_and_order(monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", "--pretty", "--words", "--order",
                                               "dylan"], "T: is this red?\nL: yes.\n")
    assert code == 0 and "   ok   red " in out and "agreed: ⎡" in out


def test_a_failed_word_does_not_swallow_the_next_turn(monkeypatch: pytest.MonkeyPatch,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue"],
                        "T: what is this?\nL: this is a squre.\nT: is it red?\n")
    assert code == 1
    assert "   failed  squre (not in the lexicon), ." in out
    assert "   dropped the clause the failed word left open" in out
    assert out.splitlines()[-2:] == ["   acts    polar(colour=red)", "agreed: []"]


def test_commands_undo_reset_tree_help(monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(monkeypatch, capsys, ["dialogue"],
                          "T: what colour is this?\nL: red.\n:undo\n:agreed\nL: blue.\n"
                          ":tree\n:help\n:reset\n:undo\n:nope\n")
    assert code == 1 and ":nope" in err
    assert "   (took back L: red.)" in out and "agreed: []" in out
    assert "info(colour=blue)" in out and "\n0 " in out and "◊" in out
    assert ":undo                take back the last turn" in out
    assert "-- new dialogue" in out and "   (nothing to undo)" in out


def test_participants_are_the_first_two_speakers(monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue"], "usr: is this red?\nsys: yes.\n")
    assert code == 0 and "   acts    accept" in out


def test_dialogue_reads_a_file(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
                               tmp_path) -> None:  # type: ignore[no-untyped-def]
    turns = tmp_path / "turns.txt"
    turns.write_text("T: what is this?\nL: a square.\n")
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", str(turns), "--json"])
    assert code == 0 and len(out.splitlines()) == 2
    code, _, err = _run(monkeypatch, capsys, ["dialogue", str(tmp_path / "none.txt")])
    assert code == 1 and err.endswith("none.txt: No such file or directory\n")


def test_dialogue_minus_cd(monkeypatch: pytest.MonkeyPatch,
                           capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", "--minus-cd", "--json", "--context", "-"],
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
    # the first record is answered before the second speaker is known; the second turn's
    # record reads the dialogue again with the real participants
    recs = list(dialogue_records(["usr: show me another one", "sys: ok."], DEFAULT_GRAMMAR,
                                 context=True))
    assert "==sys" in recs[1]["context"] and "==usr" in recs[1]["context"]


def test_dialogue_json_words(monkeypatch: pytest.MonkeyPatch,
                             capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(monkeypatch, capsys, ["dialogue", "--json", "--words", "-"],
                        "T: what is this?\nL: a blorf.\n")
    recs = [json.loads(line) for line in out.splitlines()]
    assert code == 1 and [set(r) for r in recs] == [KEYS | {"words"}] * 2
    assert [(w["word"], w["ok"]) for w in recs[1]["words"]] == [
        ("a", True), ("blorf", False), (".", False)]
    assert recs[1]["words"][0]["semantics"].startswith("[")
