"""One line and exit 1 for every failure of a DS command (ds_grammar/cli/common.py)."""

from __future__ import annotations

import argparse
import errno
import io
import os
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


def test_write_file_on_a_full_disk_leaves_nothing_and_names_the_file(
        tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    from ds_grammar.cli import common

    real_open = open

    class Full(io.StringIO):
        def write(self, text: str) -> int:
            raise OSError(errno.ENOSPC, "No space left on device")

    def full_open(file, mode="r", **kwargs):  # type: ignore[no-untyped-def]
        if "w" in mode:  # the temporary file is made, then its writing fails
            real_open(file, mode, **kwargs).close()
            return Full()
        return real_open(file, mode, **kwargs)

    monkeypatch.setattr(common, "open", full_open, raising=False)
    target = tmp_path / "01-this.svg"
    with pytest.raises(OSError) as caught:
        common.write_file(str(target), "<svg/>")
    assert caught.value.filename == str(target) and caught.value.errno == errno.ENOSPC
    assert list(tmp_path.iterdir()) == []  # neither the file nor its temporary copy


def test_write_file_replaces_whole(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from ds_grammar.cli.common import write_file

    target = tmp_path / "a.txt"
    target.write_text("old and longer", encoding="utf-8")
    target.chmod(0o600)
    write_file(str(target), "new")
    assert target.read_text(encoding="utf-8") == "new" and len(list(tmp_path.iterdir())) == 1
    mask = os.umask(0)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask  # as open() makes a new file


def test_summary_stays_short_for_a_megabyte_of_words() -> None:
    from ds_grammar.cli.common import summary

    assert summary(["blorf"] * 200_000 + ["."]) == "blorf (x200000), ."
    assert len(summary([f"w{i}" for i in range(100_000)])) < 200
    assert len(summary(["x" * 1_000_000])) < 100
    assert summary([]) == ""


def test_standard_input_is_strict_utf8(monkeypatch: pytest.MonkeyPatch) -> None:
    stdin = io.TextIOWrapper(io.BytesIO(b"ok\nis this \xff red\n"), encoding="latin-1",
                             errors="surrogateescape")
    monkeypatch.setattr(sys, "stdin", stdin)
    with pytest.raises(UnicodeDecodeError):
        list(input_lines("-"))  # not read as latin-1, nor with its bytes escaped
