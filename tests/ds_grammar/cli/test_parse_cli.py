"""``dsttr parse`` (ds_grammar.cli.parse_cli) on a small grammar folder."""

from __future__ import annotations

import argparse
import errno
import io
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from ds_grammar.cli import parse_cli
from tests.ds_grammar.engine.test_parser import ACTIONS, COMPUTATIONAL, LEXICON


@pytest.fixture()
def folder(tmp_path: Path) -> Path:
    (tmp_path / "lexicon.txt").write_text(LEXICON)
    (tmp_path / "lexical-actions.txt").write_text(ACTIONS)
    (tmp_path / "computational-actions.txt").write_text(COMPUTATIONAL)
    (tmp_path / "lexical-macros.txt").write_text("")
    return tmp_path


def run(argv: list[str]) -> int:
    ap = argparse.ArgumentParser()
    parse_cli.register(ap.add_subparsers())
    args = ap.parse_args(argv)
    return int(args.func(args))


def test_text_output(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "John snores.", "--grammar", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "snores" in out and "complete: True" in out


def test_json_contract_and_rejection(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "john blorp", "--grammar", str(folder), "--json"]) == 1
    cap = capsys.readouterr()
    j = json.loads(cap.out)
    assert j["tokens"] == ["john", "blorp"] and j["ok"] is False and j["final"] is None
    assert "blorp" in cap.err


def test_batch_from_stdin(folder: Path, capsys: pytest.CaptureFixture[str],
                          monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("sys.stdin", io.StringIO("john snores\nmary runs .\n"))
    assert run(["parse", "-", "--grammar", str(folder), "--json", "--pretokenized"]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [x["ok"] for x in lines] == [True, True]


def test_missing_grammar_is_a_usage_error(tmp_path: Path) -> None:
    assert run(["parse", "x", "--grammar", str(tmp_path / "nope")]) == 2


def test_tree_derivation_and_order(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "john snores", "--grammar", str(folder), "--tree", "--derivation",
                "--order", "dylan"]) == 0
    out = capsys.readouterr().out
    assert "final tree:\n0 " in out and "├── 00 " in out and "◊" in out
    assert "derivation:" in out and "entry    proper: " in out
    assert "lexicon.txt:1 (john proper john)" in out and "lexical-actions.txt:" in out
    assert "computational actions:" in out


def test_trace_with_tree_prints_the_tree_after_every_word(folder: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "john snores", "--grammar", str(folder), "--trace", "--tree"]) == 0
    out = capsys.readouterr().out
    assert out.count("     0 ") == 2


def test_explain_says_which_condition_failed(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "john john jhon", "--grammar", str(folder), "--explain"]) == 1
    cap = capsys.readouterr()
    assert "john: no entry applies" in cap.out and "IF condition 1 ?ty(e) fails at node" in cap.out
    assert "jhon: not in the lexicon (did you mean john?)" in cap.out
    assert "unknown word 'jhon'" in cap.err


def test_json_with_derivation_and_explain(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "john john", "--grammar", str(folder), "--json", "--derivation",
                "--explain"]) == 1
    j = json.loads(capsys.readouterr().out)
    assert [s["entry"] for s in j["derivation"]] == ["proper", None]
    assert j["explain"][0]["word"] == "john" and "fails at node" in j["explain"][0]["entries"][0]["failure"]


def test_svg_one_picture_per_word(folder: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                  monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "pictures"
    assert run(["parse", "john snores", "--grammar", str(folder), "--svg", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["01-john.svg", "02-snores.svg"]
    assert ET.parse(out / "02-snores.svg").getroot().tag.endswith("svg")
    monkeypatch.setattr("sys.stdin", io.StringIO("john\njohn snores\n"))
    assert run(["parse", "-", "--grammar", str(folder), "--svg", str(out), "--json"]) == 0
    assert (out / "002-02-snores.svg").is_file()


def test_operating_system_failures_are_one_line(folder: Path, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str],
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    a_file = tmp_path / "file"
    a_file.write_text("")
    assert run(["parse", "john", "--grammar", str(folder), "--svg", str(a_file)]) == 1
    assert capsys.readouterr().err == f"dsttr parse: --svg {a_file}: not a folder\n"
    assert run(["parse", "john", "--grammar", str(folder), "--svg", str(a_file / "x")]) == 1
    assert capsys.readouterr().err.count("\n") == 1

    def full(*args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp_path / "p" / "01-john.svg"))

    monkeypatch.setattr(parse_cli._Run, "picture", full)
    assert run(["parse", "john", "--grammar", str(folder), "--svg", str(tmp_path / "p")]) == 1
    err = capsys.readouterr().err
    assert err.endswith("01-john.svg: No space left on device\n") and err.count("\n") == 1


def test_a_folder_where_a_grammar_file_should_be(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (folder / "lexicon.txt").unlink()
    (folder / "lexicon.txt").mkdir()
    assert run(["parse", "john", "--grammar", str(folder)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "lexicon.txt" in err and "Traceback" not in err


def test_a_full_disk_on_standard_output(folder: Path) -> None:
    with open(os.devnull if not os.path.exists("/dev/full") else "/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "tutoring.cli", "parse", "john snores",
                            "--grammar", str(folder)], stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=120, check=False)
    if os.path.exists("/dev/full"):
        assert r.returncode == 1 and r.stderr == (
            "dsttr parse: cannot write the output: No space left on device\n")


def test_a_megabyte_of_input_gives_a_short_error(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "john " + "x" * 1_000_000, "--grammar", str(folder)]) == 1
    assert len(capsys.readouterr().err) < 300


def test_a_real_write_failure_of_a_picture_names_its_file(folder: Path, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str],
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    from ds_grammar.cli import common

    def full(src: str, dst: str) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(common.os, "replace", full)
    out = tmp_path / "p"
    assert run(["parse", "john", "--grammar", str(folder), "--svg", str(out)]) == 1
    err = capsys.readouterr().err
    assert err == f"dsttr parse: {out / '01-john.svg'}: No space left on device\n"
    assert list(out.iterdir()) == []


def test_unknown_words_are_named_once_per_utterance(folder: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["parse", "jhon " * 50_000 + "blorp", "--grammar", str(folder)]) == 1
    assert capsys.readouterr().err == "dsttr parse: unknown words 'jhon' (x50000), 'blorp'\n"


def test_explain_names_the_lexicon_line_that_was_left_out(folder: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    with (folder / "lexicon.txt").open("a") as f:
        f.write("jon propr jon\n")
    n = len((folder / "lexicon.txt").read_text().splitlines())
    assert run(["parse", "jon snores", "--grammar", str(folder), "--explain"]) == 1
    out = capsys.readouterr().out
    assert "jon: not in the lexicon\n" in out
    assert (f"lexicon.txt:{n} (jon propr jon) was left out: no lexical action 'propr' in "
            "lexical-actions.txt (did you mean 'proper'?)") in out
    assert run(["parse", "jon", "--grammar", str(folder), "--explain", "--json"]) == 1
    [why] = json.loads(capsys.readouterr().out)["explain"]
    assert why["unknown"] and len(why["left_out"]) == 1 and "'propr'" in why["left_out"][0]
