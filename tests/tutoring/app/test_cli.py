from __future__ import annotations

import io
import sys
from pathlib import Path

import pytest

from tutoring.cli import main


def test_the_terminal_loop_teaches_and_saves(tmp_path: Path, monkeypatch, capsys) -> None:  # type: ignore[no-untyped-def]
    db = tmp_path / "t.db"
    monkeypatch.setattr(sys, "stdin", io.StringIO("this is a red square\n:agent\n:quit\n"))
    assert main(["tutor", "--terminal", "--no-warm", "--db", str(db)]) == 0
    out = capsys.readouterr().out
    assert "Object: " in out and "info(colour=red, shape=square)" in out and "█" in out
    assert main(["agent", "list", "--db", str(db)]) == 0
    agent = capsys.readouterr().out.split()[0]
    export = tmp_path / "a.jsonl"
    assert main(["agent", "export", agent, "--db", str(db), "--out", str(export)]) == 0
    assert main(["agent", "import", str(export), "--db", str(db)]) == 0
    assert capsys.readouterr().out.strip() != agent
    # onto a fresh machine: a database of its own, made by the import
    other = tmp_path / "elsewhere" / "t.db"
    assert main(["agent", "import", str(export), "--db", str(other)]) == 0
    copy = capsys.readouterr().out.strip()
    assert main(["agent", "list", "--db", str(other)]) == 0
    assert capsys.readouterr().out.split()[0] == copy
    # a damaged bundle: one line naming the file and the entry
    lines = export.read_text().splitlines(keepends=True)
    (tmp_path / "cut.jsonl").write_text("".join(lines[:-1]))
    assert main(["agent", "import", str(tmp_path / "cut.jsonl"), "--db", str(other)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cut.jsonl" in err and "no end record" in err


def test_eval_reports_accuracy_on_a_labelled_folder(tmp_path: Path, source, capsys) -> None:  # type: ignore[no-untyped-def]
    import shutil

    folder = tmp_path / "imgs"
    folder.mkdir()
    rows = ["file,colour,shape"]
    for p, lab in source.test[:6]:
        shutil.copy(p, folder / p.name)
        rows.append(f"{p.name},{lab['color']},{lab['shape']}")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n")
    db = tmp_path / "t.db"
    sys_stdin = io.StringIO("this is a red square\n:quit\n")
    old, sys.stdin = sys.stdin, sys_stdin
    try:
        assert main(["tutor", "--terminal", "--no-warm", "--db", str(db)]) == 0
    finally:
        sys.stdin = old
    capsys.readouterr()
    main(["agent", "list", "--db", str(db)])
    agent = capsys.readouterr().out.split()[0]
    assert main(["agent", "eval", agent, "--images", str(folder), "--db", str(db)]) == 0
    assert "accuracy" in capsys.readouterr().out


def test_input_errors_are_one_line_and_exit_1(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["agent", "export", "nope", "--db", str(tmp_path / "missing.db")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert main(["tutor", "--condition", "Z", "--db", str(tmp_path / "x.db"), "--terminal"]) == 1
    with pytest.raises(SystemExit) as exc:
        main(["tutor", "--port", "notanumber"])
    assert exc.value.code == 2


def test_an_unknown_agent_or_a_port_in_use_is_one_line_and_exit_1(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    import socket

    db = str(tmp_path / "t.db")
    assert main(["tutor", "--terminal", "--no-warm", "--db", db, "--agent", "nosuch"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nosuch" in err and "Traceback" not in err
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        assert main(["tutor", "--no-warm", "--db", db, "--port", str(port)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f":{port}" in err and "--port" in err


def test_the_terminal_resumes_the_dialogue_left_open(tmp_path: Path, monkeypatch, capsys) -> None:  # type: ignore[no-untyped-def]
    db = str(tmp_path / "t.db")
    monkeypatch.setattr(sys, "stdin", io.StringIO("what colour is this ?\n:quit\n"))
    assert main(["tutor", "--terminal", "--no-warm", "--db", db, "--condition", "T+UC+CD"]) == 0
    first = capsys.readouterr().out
    agent = first.split()[1]
    monkeypatch.setattr(sys, "stdin", io.StringIO(":quit\n"))
    assert main(["tutor", "--terminal", "--no-warm", "--db", db, "--agent", agent]) == 0
    again = capsys.readouterr().out
    assert "the dialogue left open" in again and "what colour is this ?" in again
    object_first = next(x for x in first.splitlines() if x.startswith("Object: "))
    assert object_first.split()[1] in again
