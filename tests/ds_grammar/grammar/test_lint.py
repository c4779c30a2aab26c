"""``ds_grammar.grammar.lint`` and ``dsttr lint``: every problem listed, exit codes 0 / 1,
and the problems the loader lets pass (ds_grammar/grammar/lint_checks.py, tree_check.py)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.grammar.lint import has_errors, lint
from ds_grammar.grammar.loader import load_grammar
from tests.ds_grammar.grammar.test_loader import ACTIONS, COMPUTATIONAL, GRAMMARS, LEXICON, write
from tutoring.cli import main

# the small grammar of test_loader with every lexicon line giving all its arguments
CLEAN_LEXICON = LEXICON.replace("it        proper     it     s3", "it  proper  it  s3  obj")


def errors(problems: list) -> list[str]:
    return [p.message for p in problems if p.severity == "error"]


@pytest.fixture
def english(tmp_path: Path) -> Path:
    """A copy of lexicon/english to change."""
    folder = tmp_path / "english"
    shutil.copytree(DEFAULT_GRAMMAR, folder)
    return folder


def change(folder: Path, name: str, old: str, new: str) -> None:
    path = folder / name
    text = path.read_text(encoding="utf-8")
    assert old in text, old
    path.write_text(text.replace(old, new, 1), encoding="utf-8")


def test_clean_folder(tmp_path: Path) -> None:
    problems = lint(write(tmp_path, lexicon=CLEAN_LEXICON))
    # the small grammar has one lexicon line whose template is commented out
    assert [p.severity for p in problems] == ["warning"]
    assert not has_errors(problems)


def test_every_problem_is_listed_in_file_order(tmp_path: Path) -> None:
    folder = write(
        tmp_path,
        actions=ACTIONS.replace("put(ty(e))", "put(tyy(e))").replace("delete(?ty(e))", "delete(?ty(ee))"),
        computational=COMPUTATIONAL.replace("make(\\/1)", "make(/\\1)"),
        lexicon=CLEAN_LEXICON + "x  proper  a b c d\n",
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
    problems = lint(write(tmp_path, actions=actions, lexicon=CLEAN_LEXICON))
    assert any("placeholder ' TENSE'" in p.message and p.severity == "warning" for p in problems)


def test_cli_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = write(tmp_path / "good", lexicon=CLEAN_LEXICON)
    assert main(["lint", str(good)]) == 0
    out, err = capsys.readouterr()
    assert "0 error(s), 1 warning(s)" in out and "warning:" in err
    assert main(["lint", "--strict", str(good)]) == 1
    capsys.readouterr()
    bad = write(tmp_path / "bad", actions=ACTIONS.replace("put(ty(e))", "put(tyy(e))"),
                lexicon=CLEAN_LEXICON)
    assert main(["lint", str(bad)]) == 1
    out, err = capsys.readouterr()
    assert "lexical-actions.txt:7:13: unknown label 'tyy'" in err
    assert "did you mean 'ty'?" in err
    assert "^" in err and "1 error(s)" in out
    assert main(["lint", "-q", str(tmp_path / "missing")]) == 1
    out, err = capsys.readouterr()
    assert out == "" and "not a grammar folder" in err


def test_cli_usage_error() -> None:
    with pytest.raises(SystemExit) as info:
        main(["lint"])
    assert info.value.code == 2


# ------------------------------------------------------------------ template arguments


def test_too_few_arguments_leaking_a_placeholder_are_an_error(english: Path) -> None:
    with open(english / "lexicon.txt", "a", encoding="utf-8") as fh:
        fh.write("\nadmired v_tran admire\n")
    (problem,) = [p for p in lint(english) if p.severity == "error"]
    assert "'v_tran' takes 3 argument(s) (PRED,TENSE,AGR), given 1" in problem.message
    assert "TENSE, AGR would stay in the action" in problem.message
    assert problem.file.endswith("lexicon.txt") and problem.column == len("admired v_tran admire") + 1
    assert problem.hint == "add TENSE and AGR to the lexicon line"


def test_small_grammar_leak_is_found(tmp_path: Path) -> None:
    # "it proper it s3" gives no CLASS, which put(class(CLASS)) then reads as a constant
    (message,) = errors(lint(write(tmp_path)))
    assert "'proper' takes 3 argument(s)" in message and "CLASS would stay" in message


def test_fewer_arguments_without_a_leak_are_fine(tmp_path: Path) -> None:
    actions = ACTIONS.replace("proper(NAME,PERSON,CLASS)", "proper(NAME,PERSON,CLASS,UNUSED)")
    assert errors(lint(write(tmp_path, actions=actions, lexicon=CLEAN_LEXICON))) == []


def test_misspelt_template_is_an_error_with_a_suggestion(english: Path) -> None:
    with open(english / "lexicon.txt", "a", encoding="utf-8") as fh:
        fh.write("\nadmired v_trans admire past any\n")
    (problem,) = [p for p in lint(english) if p.severity == "error"]
    assert "no lexical action 'v_trans'" in problem.message
    assert problem.hint == "did you mean 'v_tran'?"
    # loading keeps DyLan's behaviour: the line is skipped with a warning
    assert any("v_trans" in w.message and w.severity == "warning"
               for w in load_grammar(english).warnings)


def test_misspelt_macro_and_action_get_suggestions(english: Path) -> None:
    change(english, "lexical-actions.txt", "open_cn(", "open_cm(")
    change(english, "lexical-actions.txt", "delete(?ty(e))", "delet(?ty(e))")
    hints = {p.message.split(" '")[0]: p.hint for p in lint(english) if p.severity == "error"}
    assert hints["unknown action or macro"] == "did you mean 'open_cn'?"
    assert hints["unknown action"] == "did you mean 'delete'?"


# ------------------------------------------------------------------ files and lines


def test_empty_lexicon_or_computational_actions_are_errors(english: Path) -> None:
    (english / "lexicon.txt").write_text("// nothing yet\n", encoding="utf-8")
    (english / "computational-actions.txt").write_text("", encoding="utf-8")
    messages = errors(lint(english))
    assert "lexicon.txt has no entries: no word can be parsed" in messages
    assert any(m.startswith("computational-actions.txt has no computational actions")
               for m in messages)


def test_missing_macro_file_is_named(english: Path) -> None:
    (english / "lexical-macros.txt").unlink()
    problems = lint(english)
    assert problems[0].message.startswith("missing file lexical-macros.txt")
    unknown = [p for p in problems if p.message.startswith("unknown action or macro")]
    assert unknown and all("there is no lexical-macros.txt" in (p.hint or "") for p in unknown)


def test_whitespace_line_splitting_a_macro_is_found(english: Path) -> None:
    # a tab-only line in event_link ("not" LINKs neg(e)) cuts the macro in two
    change(english, "lexical-macros.txt", "event_link(PRED)\n\tmake(\\/L)\n\tgo(\\/L)\n",
           "event_link(PRED)\n\tmake(\\/L)\n\tgo(\\/L)\n\t\n")
    problems = lint(english)
    warning = next(p for p in problems if "only whitespace" in p.message)
    assert warning.severity == "warning" and warning.text == "\t"
    messages = errors(problems)
    assert any("macro 'put(ty(t))' is named like an atomic action" in m for m in messages)
    assert any("never gets a type" in m for m in messages)


def test_macro_hiding_the_calls_of_another(tmp_path: Path) -> None:
    macros = "v_content(run)\n\tput(ty(e>t))\n\n" + \
        "v_content(PRED)\n\tput(ty(e>t))\n\tttrput([e1==PRED:es|head==e1:es])\n\n" + \
        "event_restrictor(pres)\n\tttrput([head:es|p1==pres(head):t])\n\nunused\n\tput(+x)\n"
    problems = lint(write(tmp_path, macros=macros, lexicon=CLEAN_LEXICON))
    assert any("macro 'v_content(run)' hides the calls" in m for m in errors(problems))
    assert any(p.message == "macro 'unused' is never called" and p.severity == "warning"
               for p in problems)


def test_deleted_go_line_that_crashed_the_parser_is_found(english: Path) -> None:
    # be_functor without its go(\/0): the complement's ?ty(e) lands on the predicate
    path = english / "lexical-macros.txt"
    text = path.read_text(encoding="utf-8")
    at = text.index("\tgo(\\/0)\n\tput(?ty(e))\n", text.index("\nbe_functor("))
    path.write_text(text[:at] + text[at + len("\tgo(\\/0)\n"):], encoding="utf-8")
    messages = errors(lint(english))
    assert "this node would carry both ?ty(e>t) and ?ty(e): a node has one DS type" in messages


# ------------------------------------------------------------------ real grammars


def test_english_grammar_lints_clean() -> None:
    assert [str(p) for p in lint(DEFAULT_GRAMMAR)] == []


# What lint finds in DyLan's own grammars, each a real problem: a lexicon line whose
# missing argument leaves the placeholder in the action (class(CLASS)), a lexicon line
# naming a template that does not exist, and (2015) a lexical action cut by indented IF
# lines so that one branch puts ty(e>t) on a ?ty(e) node. They still load, as in DyLan.
SHARED_ERRORS = {
    "2015-english-ttr-robot": [("lexical-actions.txt", 983)]
    + [("lexicon.txt", n) for n in [*range(1, 14), 51]],
    "2016-english-ttr-attribute-learning": [("lexicon.txt", 49)],
    "2017-english-ttr": [("lexicon.txt", 74), ("lexicon.txt", 75)],
    "2017-english-ttr-attribute-learning": [],
}


@pytest.mark.parametrize("name", GRAMMARS)
def test_shared_grammars_lint_with_their_known_problems(shared_dir: Path, name: str) -> None:
    problems = [p for p in lint(shared_dir / "dylan-grammars" / name) if p.severity == "error"]
    assert [(Path(p.file).name, p.line) for p in problems] == SHARED_ERRORS[name], \
        [str(p) for p in problems]
    for p in problems:
        assert ("would stay in the action" in p.message or "no lexical action" in p.message
                or "a node has one DS type" in p.message)


def test_ds_commands_are_registered() -> None:
    from tutoring.cli import build_parser

    actions = [a for a in build_parser()._actions if a.dest == "command"]
    assert {"lint", "parse", "grammar"} <= set(actions[0].choices)


def test_an_empty_lexicon_is_one_error(english: Path) -> None:
    """The macros nothing calls then (open_cn(PERSON) calling agreement(PERSON)) are not
    errors: their placeholders would be filled by a call."""
    (english / "lexicon.txt").write_text("// nothing yet\n", encoding="utf-8")
    assert errors(lint(english)) == ["lexicon.txt has no entries: no word can be parsed"]


def test_an_uncalled_macro_is_checked_by_the_names_it_calls(english: Path) -> None:
    with (english / "lexical-macros.txt").open("a", encoding="utf-8") as f:
        f.write("\nnew_np(PERSON)\n\tagreement(PERSON)\n\tput(?ty(e))\n"
                "\ntypo_np(PERSON)\n\tagreemnt(PERSON)\n")
    problems = [p for p in lint(english) if p.severity == "error"]
    assert [(p.message, p.note) for p in problems] == [
        ("unknown action or macro 'agreemnt(PERSON)'", "in macro 'typo_np', which nothing calls")]


def test_a_folder_where_a_grammar_file_should_be_is_one_problem(english: Path) -> None:
    (english / "lexical-macros.txt").unlink()
    (english / "lexical-macros.txt").mkdir()
    problems = lint(english)
    assert problems[0].message == "cannot read the file: Is a directory"
    assert problems[0].file.endswith("lexical-macros.txt") and has_errors(problems)
