"""GrammarError messages (ds_grammar/errors.py): a window of the line, the caret in place."""

from __future__ import annotations

from ds_grammar.errors import GrammarError


def test_a_megabyte_line_gives_a_short_message_with_the_caret_in_place() -> None:
    line = "foo " + "x" * 1_000_000 + " $"
    err = GrammarError("unknown word " + "x" * 1_000_000, file="lexicon.txt", line=3,
                       column=len(line), text=line, hint="did you mean " + "y" * 5000 + "?")
    text = str(err)
    assert len(text) < 1000
    _, shown, caret, _ = text.split("\n")
    assert caret.index("^") == shown.index("$")


def test_the_caret_stays_under_the_column_after_tabs_and_control_characters() -> None:
    err = GrammarError("bad", file="f", line=1, column=7, text="a\tb\r\f\u2028X")
    _, shown, caret = str(err).split("\n")
    assert shown[caret.index("^")] == "X"
