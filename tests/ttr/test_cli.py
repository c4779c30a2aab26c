"""ttr.cli: ``dsttr ttr subtype|meet|show``; exit 0 done, 1 input rejected, 2 usage."""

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
        (["--latex"], "\\ttrnode{}{x_{=o1} & e\\\\ p2 & red(x)}\n"),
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

    assert main(["ttr", "subtype", "[x==a : e]", "[x : e]"]) == 0
    assert capsys.readouterr().out == "true\n"
