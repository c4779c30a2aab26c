"""The people's dialogue loop (ds_grammar/cli/dialogue_loop.py)."""

from __future__ import annotations

import argparse
import io

import pytest

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.cli.dialogue_loop import participants, run_loop, split_turn, terminal_lines


def _args(**kw: object) -> argparse.Namespace:
    base: dict[str, object] = {"minus_cd": False, "no_release": False, "order": "oldest-first",
                               "pretokenized": False, "words": False, "pretty": False}
    base.update(kw)
    return argparse.Namespace(**base)


def test_at_a_terminal_no_headers_and_blank_lines_do_not_reset() -> None:
    out, err = io.StringIO(), io.StringIO()
    status = run_loop(["T: what is this?", "", "L: a square.", ":agreed"], out, err,
                      DEFAULT_GRAMMAR, _args(), interactive=True)
    text = out.getvalue()
    assert status == 0 and "T: what" not in text and "new dialogue" not in text
    assert "acts    info(shape=square)" in text and "agreed: [" in text and "square" in text


def test_terminal_lines_prompt_until_end_of_input(monkeypatch: pytest.MonkeyPatch) -> None:
    typed = iter(["T: hi"])

    def fake_input(prompt: str) -> str:
        assert prompt == "> "
        try:
            return next(typed)
        except StopIteration:
            raise EOFError from None

    monkeypatch.setattr("builtins.input", fake_input)
    out = io.StringIO()
    assert list(terminal_lines(out)) == ["T: hi"] and ":help" in out.getvalue()


def test_turn_syntax_and_participants() -> None:
    assert split_turn("T:  what is this?") == ("T", "what is this?")
    assert split_turn("what is this?") is None and split_turn("a b: c") is None
    assert participants(["usr", "sys", "usr"]) == ("usr", "sys")
    assert participants(["a", "b", "c"]) == ("a", "b", "c")


def test_a_megabyte_of_failed_words_is_one_short_line() -> None:
    out, err = io.StringIO(), io.StringIO()
    status = run_loop(["L: " + "blorf " * 100_000 + "."], out, err, DEFAULT_GRAMMAR, _args(),
                      interactive=True)
    failed = [line for line in out.getvalue().splitlines() if line.startswith("   failed")]
    assert status == 1 and failed == ["   failed  blorf (not in the lexicon) (x100000), ."]
