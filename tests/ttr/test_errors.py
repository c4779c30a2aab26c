"""How errors quote the offending line (ttr/errors.py: excerpt, clip, TTRSyntaxError)."""

from __future__ import annotations

import unicodedata

from hypothesis import given
from hypothesis import strategies as st

from ttr.errors import EXCERPT_WIDTH, TTRSyntaxError, clip, excerpt
from ttr.parse import parse

ODD = st.sampled_from(["\t", "\r", "\f", "\v", "\u2028", "\u2029", "\x85", "\x00", "\x1b",
                       "\u4e2d", "\uff21", "e\u0301", "\u200b", "\u202e", "\ud800", "a", " "])
LINES = st.lists(st.one_of(ODD, st.characters(codec="utf-8")), max_size=300).map("".join)


def _columns(text: str) -> int:
    return sum(0 if unicodedata.combining(ch) else
               2 if unicodedata.east_asian_width(ch) in ("W", "F") else 1 for ch in text)


@given(LINES, st.integers(1, 400))
def test_caret_under_the_column(line: str, column: int) -> None:
    shown, caret = excerpt(line, column)
    assert caret.endswith("^") and set(caret[:-1]) <= {" "} and len(shown) <= EXCERPT_WIDTH + 6
    assert not any(unicodedata.category(ch) in ("Cc", "Cf", "Zl", "Zp", "Cs") for ch in shown)
    pad, width, cut = len(caret) - 1, 0, 0
    while cut < len(shown) and width < pad:  # the shown characters the padding stands for
        width += _columns(shown[cut])
        cut += 1
    assert width == pad
    at = min(column, len(line) + 1) - 1
    if at < len(line) and unicodedata.category(line[at])[0] not in "CZM" and line[at] != "\t":
        rest = shown[cut:]
        skipped = len(rest) - len(rest.lstrip("".join(c for c in rest if _columns(c) == 0)))
        assert rest[skipped:skipped + 1] == line[at]


def test_long_lines_are_windowed_and_long_words_clipped() -> None:
    shown, caret = excerpt("x" * 1_000_000 + "$", 1_000_001)
    assert len(shown) < 120 and shown.endswith("$") and caret.index("^") == shown.index("$")
    assert len(clip("y" * 1_000_000)) < 100


def test_syntax_errors_count_lines_as_the_scanner_does() -> None:
    for sep, at in (("\f", "t"), ("\r", "t"), ("\t", "t"), ("\u2028", "␤")):
        try:
            parse(f"[x : e|{sep}p==red(x) t]")
        except TTRSyntaxError as e:
            lines = str(e).split("\n")
            assert lines[1].endswith("t]") and lines[1][lines[2].index("^")] == at
        else:
            raise AssertionError("parsed")
