"""ttr.cli: ``dsttr ttr subtype|meet|join|merge|relabel|judge|check|show``; exit 0 done,
1 input rejected (one message on stderr, never a traceback), 2 usage."""

from __future__ import annotations

import argparse
import io
import json
from pathlib import Path

import pytest

from ttr import cli
from ttr.parse import parse


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    parser = argparse.ArgumentParser(prog="dsttr")
    cli.register(parser.add_subparsers(dest="command"))
    try:
        args = parser.parse_args(argv)
        code = int(args.func(args))
    except SystemExit as exc:  # argparse usage errors
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def test_subtype_true_and_false(capsys: pytest.CaptureFixture[str]) -> None:
    a, b = "[x==john : e|p==man(x) : t]", "[x : e]"
    assert run(["ttr", "subtype", a, b], capsys) == (0, "true\n", "")
    assert run(["ttr", "subtype", b, a], capsys) == (0, "false\n", "")


def test_subtype_up_to_relabelling(capsys: pytest.CaptureFixture[str]) -> None:
    a, b = "[y : e|q==red(y) : t]", "[x : e|p==red(x) : t]"
    assert run(["ttr", "subtype", a, b], capsys)[1] == "false\n"
    assert run(["ttr", "subtype", "--relabel", a, b], capsys)[1] == "true\n"


def test_meet_prints_dylan_notation(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["ttr", "meet", "[x : e]", "[y==john : e]"], capsys)
    assert code == 0
    assert parse(out) == parse("[x : e|y==john : e]")


@pytest.mark.parametrize(
    ("flag", "expected"),
    [
        ([], "[x==o1 : e|p2==red(x) : t]\n"),
        (["--dylan"], "[x==o1 : e|p2==red(x) : t]\n"),
        (["--latex"], "\\ttrnode{}{x_{=\\mathit{o1}} & e\\\\ \\mathit{p2} & \\mathit{red}(x)}\n"),
        (["--cooper"], "[x = o1 : e, p2 : red(x)]\n"),
        (["--pretty"], "⎡ x  = o1 : e ⎤\n⎣ p2 : red(x) ⎦\n"),
        (["--readable"], "[ x  = o1 : e\n  p2 : red(x) ]\n"),
    ],
)
def test_show_forms(flag: list[str], expected: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["ttr", "show", "[x==o1:e|p2==red(x):t]", *flag], capsys) == (0, expected, "")


def test_show_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["ttr", "show", "[x : e]", "--json"], capsys)
    assert code == 0 and json.loads(out)["kind"] == "record"


def test_bad_input_exits_1_with_the_error_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["ttr", "show", "[x e]"], capsys)
    assert (code, out) == (1, "")
    assert "<argument>:1:4: expected ':'" in err and "hint:" in err
    assert run(["ttr", "subtype", "[x : e]", "[y"], capsys)[0] == 1
    assert run(["ttr", "meet", "[", "[]"], capsys)[0] == 1


def test_usage_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["ttr"], capsys)[0] == 2
    assert run(["ttr", "show"], capsys)[0] == 2
    assert run(["ttr", "show", "[]", "--latex", "--json"], capsys)[0] == 2


def test_stdin_and_file_arguments(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setattr("sys.stdin", io.StringIO("[ x = john : e\n  p : man(x) ]\n"))
    assert run(["ttr", "show", "-"], capsys)[1] == "[x==john : e|p==man(x) : t]\n"
    f = tmp_path / "t.ttr"
    f.write_text("[x : e\n y : e\n", encoding="utf-8")
    code, _, err = run(["ttr", "show", f"@{f}"], capsys)
    assert code == 1 and f"{f}:1:1: unclosed '['" in err


def test_registered_in_the_dsttr_command(capsys: pytest.CaptureFixture[str]) -> None:
    from tutoring.cli import main

    assert main(["ttr", "subtype", "[x==john : e]", "[x : e]"]) == 0
    assert capsys.readouterr().out == "true\n"


def test_join_merge_and_symmetric_merge(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["ttr", "join", "[x==o1 : e|p==red(x) : t]", "[x==o1 : e]"], capsys)
    assert (code, out) == (0, "[x==o1 : e]\n")
    out = run(["ttr", "merge", "[x : e|y : e]", "[x==john : e]"], capsys)[1]
    assert parse(out) == parse("[y : e|x==john : e]")
    out = run(["ttr", "merge", "--symmetric", "[x : e|y==x : e]", "[x==john : e]"], capsys)[1]
    assert out == "[x==john : e|y==john : e]\n"


def test_relabel_finds_or_applies_a_relabelling(capsys: pytest.CaptureFixture[str]) -> None:
    a, b = "[x==o1 : e|p==red(x) : t]", "[y : e|c==red(y) : t]"
    assert run(["ttr", "relabel", a, b], capsys) == (0, "c -> p\ny -> x\n", "")
    assert run(["ttr", "relabel", a, "[y : e|c==blue(y) : t]"], capsys)[1] == "none\n"
    assert run(["ttr", "relabel", a, "--map", "x=z"], capsys)[1] == "[z==o1 : e|p==red(z) : t]\n"
    code, _, err = run(["ttr", "relabel", a], capsys)
    assert code == 1 and "either B" in err


def test_judge_prints_the_probability(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    model = tmp_path / "model.json"
    model.write_text(json.dumps({"facts": ["red(o1)"], "degrees": {"square(o1)": 0.25}}))
    t = "[x : e|p==red(x) : t|q==square(x) : t]"
    assert run(["ttr", "judge", "[x=o1|p=e1|q=e2]", t, "--model", f"@{model}"], capsys) == (
        0,
        "0.25\n",
        "",
    )
    out = run(["ttr", "judge", "--json", "[x=o1|p=e1|q=e2]", t, "--model", f"@{model}"], capsys)[1]
    assert json.loads(out) == {"probability": 0.25, "of_type": False}
    code, _, err = run(["ttr", "judge", "[x=o1", t], capsys)
    assert code == 1 and err.count("\n") == 1 and "not a record" in err
    code, _, err = run(["ttr", "judge", "[x=o1]", t, "--model", "{nope"], capsys)
    assert code == 1 and "not JSON" in err


def test_check_reports_problems_one_a_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["ttr", "check", "[x : e|p==red(x) : t]"], capsys) == (0, "well-formed\n", "")
    code, out, _ = run(["ttr", "check", "[x : e|p==red(y) : t|q==near(x, z) : t]"], capsys)
    assert code == 1
    assert out.splitlines() == [
        "p: the path y is bound by no record type or lambda around it",
        "q: the path z is bound by no record type or lambda around it",
    ]


def test_unbound_labels_are_rejected_unless_open(capsys: pytest.CaptureFixture[str]) -> None:
    a, b = "[x : e|p : red(y)]", "[x : e]"
    code, out, err = run(["ttr", "subtype", a, b], capsys)
    assert (code, out) == (1, "") and "the path y is bound by no" in err and "--open" in err
    assert run(["ttr", "subtype", "--open", a, b], capsys) == (0, "true\n", "")


def test_dylan_t_fields_on_the_command_line(capsys: pytest.CaptureFixture[str]) -> None:
    a, b = "[x==john : e|p==man(x) : t]", "[x : e|p : t]"
    assert run(["ttr", "subtype", a, b], capsys)[1] == "true\n"


@pytest.mark.parametrize(
    "arg", ["@/dev/zero", "@/nonexistent/file", "@", "@{dir}", "@{binary}", "@{latin}"]
)
def test_unreadable_file_arguments_give_one_line(
    arg: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    (tmp_path / "binary").write_bytes(b"[x : e]\0")
    (tmp_path / "latin").write_bytes("[x==caf\xe9 : e]".encode("latin-1"))
    arg = arg.format(dir=tmp_path, binary=tmp_path / "binary", latin=tmp_path / "latin")
    code, out, err = run(["ttr", "show", arg], capsys)
    assert (code, out) == (1, "")
    assert err.count("\n") == 1 and err.startswith("dsttr ttr show: ") and "Traceback" not in err
