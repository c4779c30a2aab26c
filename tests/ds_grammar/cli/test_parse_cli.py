"""``dsttr parse`` (ds_grammar.cli.parse_cli) on a small grammar folder."""

from __future__ import annotations

import argparse
import io
import json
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
