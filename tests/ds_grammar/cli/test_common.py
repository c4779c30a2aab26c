"""One line and exit 1 for every failure of a DS command (ds_grammar/cli/common.py)."""

from __future__ import annotations

import argparse
import errno
import io
import sys

import pytest

from ds_grammar.cli.common import command, input_lines, os_failure
from ds_grammar.errors import GrammarError


def _raising(exc: BaseException):  # type: ignore[no-untyped-def]
    @command("demo")
    def run(args: argparse.Namespace) -> int:
        raise exc

    return run


@pytest.mark.parametrize("exc, message", [
    (IsADirectoryError(errno.EISDIR, "Is a directory", "g/lexicon.txt"),
     "dsttr demo: g/lexicon.txt: Is a directory\n"),
    (PermissionError(errno.EACCES, "Permission denied", "/out"), "dsttr demo: /out: Permission denied\n"),
    (OSError(errno.ENOSPC, "No space left on device"),
     "dsttr demo: cannot write the output: No space left on device\n"),
    (UnicodeDecodeError("utf-8", b"ab\xff", 2, 3, "invalid start byte"),
     "dsttr demo: the input is not UTF-8 text (byte b'\\xff' at offset 2)\n"),
    (GrammarError("bad", file="f.txt", line=2, column=1, text="x"), "f.txt:2:1: bad\n    x\n    ^\n"),
])
def test_failures_are_one_message_and_exit_1(exc: BaseException, message: str,
                                              capsys: pytest.CaptureFixture[str],
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("ds_grammar.cli.common._silence_stdout", lambda: None)
    assert _raising(exc)(argparse.Namespace()) == 1
    assert capsys.readouterr().err == message


def test_a_closed_pipe_is_not_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("ds_grammar.cli.common._silence_stdout", lambda: None)
    assert _raising(BrokenPipeError())(argparse.Namespace()) == 0


def test_input_lines_from_stdin_and_files(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setattr(sys, "stdin", io.StringIO("a\r\nb\u2028c\n"))
    assert list(input_lines("-")) == ["a", "b\u2028c"]
    f = tmp_path / "t.txt"
    f.write_text("x\ny\n", encoding="utf-8")
    assert list(input_lines(str(f))) == ["x", "y"]
    assert os_failure(OSError(errno.EIO, "Input/output error")) == "cannot write the output: Input/output error"
