"""How grammar files are cut into lines (ds_grammar/grammar/files.py): only ``\\n`` ends a
line, so the line numbers of errors are an editor's."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.files import read_lines, text_lines
from ds_grammar.grammar.lint import lint
from ds_grammar.testing.testfile import read_test_text
from tests.ds_grammar.engine.test_parser import ACTIONS, COMPUTATIONAL, LEXICON

ODD = ["\f", "\v", "\x1c", "\x85", "\u2028", "\u2029"]


@pytest.mark.parametrize("odd", ODD)
def test_only_a_newline_ends_a_line(odd: str) -> None:
    text = f"a{odd}b\r\nc\rd\n"
    assert text_lines(text) == [f"a{odd}b", "c", "d"]
    assert [ln.number for ln in read_lines(text, "f.txt", []) if ln] == [1, 2, 3]


@pytest.mark.parametrize("odd", ODD)
def test_lint_gives_the_editors_line_and_column(odd: str, tmp_path: Path) -> None:
    for name, text in [("lexical-actions.txt", ACTIONS), ("computational-actions.txt",
                       COMPUTATIONAL), ("lexical-macros.txt", "")]:
        (tmp_path / name).write_text(text, encoding="utf-8")
    n = len(text_lines(LEXICON)) + 1
    (tmp_path / "lexicon.txt").write_bytes((LEXICON + f"blue{odd} ajd blue\n").encode())
    folder = tmp_path
    problems = [p for p in lint(folder) if p.severity == "error"]
    assert [(p.line, p.column) for p in problems] == [(n, 7)]
    shown, caret = str(problems[0]).splitlines()[1:3]
    assert caret.index("^") == shown.index("ajd")


@pytest.mark.parametrize("odd", ODD)
def test_a_test_file_error_quotes_its_own_line(odd: str) -> None:
    text = f"parse: this is red{odd} .\r\nparse: this is red .\r  acts: info(colour=\n"
    with pytest.raises(GrammarError) as caught:
        read_test_text(text, "t.txt")
    assert caught.value.line == 3 and caught.value.text == "  acts: info(colour="
