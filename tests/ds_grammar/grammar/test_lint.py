"""``ds_grammar.grammar.lint`` and ``dsttr lint``: every problem listed, exit codes 0 / 1."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar.grammar.lint import has_errors, lint
from tests.ds_grammar.grammar.test_loader import ACTIONS, COMPUTATIONAL, GRAMMARS, LEXICON, write
from tutoring.cli import main


def test_clean_folder(tmp_path: Path) -> None:
    problems = lint(write(tmp_path))
    # the small grammar has one lexicon line whose template is commented out
    assert [p.severity for p in problems] == ["warning"]
    assert not has_errors(problems)


def test_every_problem_is_listed_in_file_order(tmp_path: Path) -> None:
    folder = write(
        tmp_path,
        actions=ACTIONS.replace("put(ty(e))", "put(tyy(e))").replace("delete(?ty(e))", "delete(?ty(ee))"),
        computational=COMPUTATIONAL.replace("make(\\/1)", "make(/\\1)"),
        lexicon=LEXICON + "x  proper  a b c d\n",
    )
    problems = [p for p in lint(folder) if p.severity == "error"]
    where = [(Path(p.file).name, p.line) for p in problems]
    assert where == sorted(where)
    messages = " | ".join(p.message for p in problems)
    assert "unknown label 'tyy'" in messages
    assert "unknown DS type 'ee'" in messages
    assert "must be one downward step" in messages
    assert "given 4" in messages
    assert has_errors(problems)


def test_placeholder_with_spaces_is_a_warning(tmp_path: Path) -> None:
    actions = ACTIONS.replace("v_intran(PRED,TENSE)", "v_intran(PRED, TENSE)")
    problems = lint(write(tmp_path, actions=actions))
    assert any("placeholder ' TENSE'" in p.message and p.severity == "warning" for p in problems)


def test_cli_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = write(tmp_path / "good")
    assert main(["lint", str(good)]) == 0
    out, err = capsys.readouterr()
    assert "0 error(s), 1 warning(s)" in out and "warning:" in err
    assert main(["lint", "--strict", str(good)]) == 1
    capsys.readouterr()
    bad = write(tmp_path / "bad", actions=ACTIONS.replace("put(ty(e))", "put(tyy(e))"))
    assert main(["lint", str(bad)]) == 1
    out, err = capsys.readouterr()
    assert "lexical-actions.txt:7:13: unknown label 'tyy'" in err
    assert "^" in err and "1 error(s)" in out
    assert main(["lint", "-q", str(tmp_path / "missing")]) == 1
    out, err = capsys.readouterr()
    assert out == "" and "not a grammar folder" in err


def test_cli_usage_error() -> None:
    with pytest.raises(SystemExit) as info:
        main(["lint"])
    assert info.value.code == 2


@pytest.mark.parametrize("name", GRAMMARS)
def test_shared_grammars_lint_without_errors(shared_dir: Path, name: str) -> None:
    problems = lint(shared_dir / "dylan-grammars" / name)
    assert not has_errors(problems), [str(p) for p in problems if p.severity == "error"]


def test_ds_commands_are_registered() -> None:
    from tutoring.cli import build_parser

    actions = [a for a in build_parser()._actions if a.dest == "command"]
    assert {"lint", "parse"} <= set(actions[0].choices)
