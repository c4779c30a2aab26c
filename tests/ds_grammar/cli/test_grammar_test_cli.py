"""``dsttr grammar test FILE [--grammar DIR] [--order ...]``: output, exit codes 0 / 1 / 2."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ds_grammar import DEFAULT_GRAMMAR
from tutoring.cli import main


def test_passing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "t.txt"
    path.write_text("parse: this is red .\n  acts: info(colour=red)\nfail: this are red .\n",
                    encoding="utf-8")
    assert main(["grammar", "test", str(path)]) == 0
    out, err = capsys.readouterr()
    assert out == f"{path}: 3/3 checks passed\n" and err == ""


def test_failures_are_listed_with_their_place(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "t.txt"
    path.write_text("parse: this is red .\n  acts: ask\nfail: this is red .\n", encoding="utf-8")
    assert main(["grammar", "test", str(path), "--grammar", DEFAULT_GRAMMAR]) == 1
    out, _ = capsys.readouterr()
    lines = out.splitlines()
    assert lines[0] == f"{path}:2:3: acts: not the expected acts for 'this is red .'"
    assert f"{path}:3:1: fail: 'this is red .' parses, every word" in lines
    assert lines[-1] == f"{path}: 1/3 checks passed, 2 failed"


def test_problems_in_the_test_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "t.txt"
    path.write_text("parse: a\n  complete: maybe\n  agreed: [x : e]\n", encoding="utf-8")
    assert main(["grammar", "test", str(path)]) == 1
    out, err = capsys.readouterr()
    assert out == ""
    assert f"{path}:2:13: 'complete:' is yes or no" in err
    assert f"{path}:3:3: 'agreed:' is not a check of a parse: item" in err
    assert "Traceback" not in err
    assert main(["grammar", "test", str(tmp_path / "missing.txt")]) == 1
    assert "cannot read the test file" in capsys.readouterr().err


def test_a_grammar_that_does_not_load(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    grammar = tmp_path / "g"
    shutil.copytree(DEFAULT_GRAMMAR, grammar)
    (grammar / "lexical-macros.txt").unlink()
    path = tmp_path / "t.txt"
    path.write_text("parse: this is red .\n", encoding="utf-8")
    assert main(["grammar", "test", str(path), "--grammar", str(grammar)]) == 1
    err = capsys.readouterr().err
    assert "missing file lexical-macros.txt" in err and f"dsttr lint {grammar}" in err


def test_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["grammar"]) == 2
    with pytest.raises(SystemExit) as info:
        main(["grammar", "test"])
    assert info.value.code == 2
    path = tmp_path / "t.txt"
    path.write_text("fail: blorf\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["grammar", "test", str(path), "--grammar", str(tmp_path / "nope")]) == 2
    assert capsys.readouterr().err == (
        f"dsttr grammar test: no grammar folder {str(tmp_path / 'nope')!r} (use --grammar DIR)\n")


def test_the_english_test_file_from_the_command_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["grammar", "test", str(Path(DEFAULT_GRAMMAR) / "grammar-tests.txt")]) == 0
    assert "checks passed" in capsys.readouterr().out


def test_order_dylan(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Two entries of one word, the first leaving the tree open: DyLan's order reports the
    complete parse, the oldest edge first the open one."""
    from tests.ds_grammar.engine.test_parser import COMPUTATIONAL

    (tmp_path / "lexicon.txt").write_text("w open w\nw done w\n", encoding="utf-8")
    (tmp_path / "lexical-actions.txt").write_text(
        "open(PRED)\nIF ?ty(t)\nTHEN make(\\/0)\ngo(\\/0)\nput(?ty(e))\ngo(/\\0)\n"
        "make(\\/1)\ngo(\\/1)\nput(?ty(e>t))\ngo(/\\1)\nELSE abort\n\n"
        "done(PRED)\nIF ?ty(t)\nTHEN put(ty(t))\ndelete(?ty(t))\n"
        "ttrput([e==PRED:es|head==e:es])\nELSE abort\n", encoding="utf-8")
    (tmp_path / "computational-actions.txt").write_text(COMPUTATIONAL, encoding="utf-8")
    (tmp_path / "lexical-macros.txt").write_text("", encoding="utf-8")
    path = tmp_path / "t.txt"
    path.write_text("parse: w\n  complete: yes\ndialogue: one turn\n  T: w\n"
                    "    semantics: [e==w : es|head==e : es]\n", encoding="utf-8")
    assert main(["grammar", "test", str(path), "--order", "dylan"]) == 0
    assert capsys.readouterr().out == f"{path}: 4/4 checks passed\n"
    assert main(["grammar", "test", str(path)]) == 1
    out = capsys.readouterr().out
    assert f"{path}:2:3: complete:" in out and f"{path}:5:5: semantics:" in out


def _block_after(page: str, lead: str) -> str:
    """The first fenced code block after the sentence ``lead`` on the page."""
    rest = page[page.index(lead):]
    start = rest.index("```") + len("```")
    start = rest.index("\n", start) + 1
    return rest[start:rest.index("```", start)]


def test_the_example_of_the_format_page_prints_what_the_page_shows(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    page = (Path(__file__).parents[3] / "docs" / "grammar-tests.md").read_text(encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    Path("my-tests.txt").write_text(_block_after(page, "With this `my-tests.txt`"),
                                    encoding="utf-8")
    assert main(["grammar", "test", "my-tests.txt"]) == 1
    assert capsys.readouterr().out == _block_after(page, "prints, and exits 1:")
