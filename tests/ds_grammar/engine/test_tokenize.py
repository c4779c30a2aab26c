"""DyLan's (PTB) tokenisation."""

from __future__ import annotations

import pytest

from ds_grammar.engine.tokenize import tokenize


@pytest.mark.parametrize(
    "text, tokens",
    [
        ("This is a red square.", ["this", "is", "a", "red", "square", "."]),
        ("what is it?", ["what", "is", "it", "?"]),
        ("no.", ["no", "."]),
        ("I don't know", ["i", "do", "n't", "know"]),
        ("what's this colour", ["what", "'s", "this", "color"]),
        ("yes, it's red!", ["yes", ",", "it", "'s", "red", "!"]),
        ("  ", []),
    ],
)
def test_tokenize(text: str, tokens: list[str]) -> None:
    assert tokenize(text) == tokens


def test_tokens_are_lower_case_and_idempotent() -> None:
    toks = tokenize("It IS Red.")
    assert toks == [t.lower() for t in toks]
    assert tokenize(" ".join(toks)) == toks
