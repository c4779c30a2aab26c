"""``dsttr generate --corpus FILE`` (ds_grammar/cli/dialogue_cli.py): the wording of a grammar
folder without example utterances, from a file of them."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import pytest

from ds_grammar.dialogue.context import parser_for
from ds_grammar.engine.tokenize import tokenize
from tutoring.cli import main


def _run(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
         argv: list[str]) -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_dylan_2017_with_the_burchak_utterances(monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str],
                                                shared_dir: Path) -> None:
    folder = shared_dir / "dylan-grammars" / "2017-english-ttr"
    burchak = shared_dir / "corpora" / "burchak"
    goal = parser_for(folder, ("usr", "sys")).parse(tokenize("this is a red square")).state
    code, out, _ = _run(monkeypatch, capsys, [
        "generate", str(goal.semantics()), "--grammar", str(folder),
        "--corpus", str(burchak / "dialogues.txt"), "--corpus", str(burchak / "slot-values.txt")])
    assert code == 0 and out == "this is a red square\n"


def test_an_unreadable_corpus_is_rejected(monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str],
                                          tmp_path: Path) -> None:
    code, out, err = _run(monkeypatch, capsys, ["generate", "[e1==yes : es|head==e1 : es]",
                                                 "--corpus", str(tmp_path / "none.txt")])
    assert code == 1 and out == ""
    assert "cannot read the example utterances" in err and "--corpus" in err
    assert err.count("\n") == 1
