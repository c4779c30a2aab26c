"""The one exception tree of ``ttr``: :class:`TTRError`, its syntax-error subclass and the
relabelling search's :class:`RelabellingBudgetExceeded`, and :func:`excerpt`, how an error quotes
the offending line under a caret (shared by every package's syntax errors)."""

from __future__ import annotations

import re
import unicodedata

__all__ = [
    "EXCERPT_WIDTH",
    "RelabellingBudgetExceeded",
    "TTRError",
    "TTRSyntaxError",
    "clip",
    "excerpt",
]

EXCERPT_WIDTH = 100
"""Characters of the offending line an error message quotes at most."""

_LONG_RUN = re.compile(r"\S{121,}")


class TTRError(Exception):
    """Root of every error ``ttr`` raises on purpose (bad input, ill-formed types)."""


def _visible(ch: str) -> str:
    """``ch`` as one visible character: a tab is a space, a control character its Unicode
    control picture, a line or paragraph separator ``␤``, an invisible format character
    (or a lone surrogate) ``�``."""
    if ch == "\t":
        return " "
    category = unicodedata.category(ch)
    if category == "Cc":
        code = ord(ch)
        return chr(0x2400 + code) if code < 0x20 else "␡" if code == 0x7F else "␤"
    if category in ("Zl", "Zp"):
        return "␤"
    if category in ("Cf", "Cs", "Co", "Cn"):
        return "�"
    return ch


def _width(ch: str) -> int:
    """Terminal columns ``ch`` takes: 2 for wide characters, 0 for combining ones."""
    if unicodedata.combining(ch) or unicodedata.category(ch) == "Me":
        return 0
    return 2 if unicodedata.east_asian_width(ch) in ("W", "F") else 1


def excerpt(line: str, column: int, width: int = EXCERPT_WIDTH) -> tuple[str, str]:
    """The offending ``line`` as an error shows it, and the caret line under ``column``
    (1-based, counted in characters).

    At most ``width`` characters around the column are shown (``...`` where the line is
    cut); every character that would move the caret or hide itself (a tab, ``\\r``,
    ``\\f``, ``\\u2028``, other control and format characters) is shown as one visible
    character; the caret is padded by the display width of what precedes it (two
    columns for a wide character, none for a combining one).

    Law ``caret_under_the_column``: the caret stands under the shown character that was
    at ``column`` in ``line``.

    >>> shown, caret = excerpt("a\\tb\\f\\u4e2dc", 6)
    >>> print(shown); print(caret)
    a b␌中c
          ^
    >>> shown, caret = excerpt("x" * 1000 + "$", 1001)
    >>> len(shown) <= 106, shown.endswith("x$"), caret.endswith(" ^"), len(caret) == len(shown)
    (True, True, True, True)
    """
    at = min(max(column, 1), len(line) + 1) - 1
    start, end = 0, len(line)
    if end > width:
        start = max(0, min(at - width // 2, end - width))
        end = start + width
    shown = "".join(_visible(ch) for ch in line[start:end])
    pad = sum(_width(_visible(ch)) for ch in line[start:at])
    if start > 0:
        shown, pad = "..." + shown, pad + 3
    if end < len(line):
        shown += "..."
    return shown, " " * pad + "^"


def clip(text: str) -> str:
    """``text`` with every run of more than 120 non-space characters cut to its first and
    last ten, and then, if it is still longer than 600 characters, its middle cut (an
    error message quoting a megabyte of input stays short).

    >>> clip("the word " + "x" * 500 + " is unknown")
    'the word xxxxxxxxxx...(480 more characters)...xxxxxxxxxx is unknown'
    >>> len(clip("a " * 100_000)) < 700
    True
    """
    def cut(m: re.Match[str]) -> str:
        run = m.group()
        return f"{run[:10]}...({len(run) - 20} more characters)...{run[-10:]}"

    text = _LONG_RUN.sub(cut, text)
    if len(text) > 600:
        text = f"{text[:400]}...({len(text) - 500} more characters)...{text[-100:]}"
    return text


class RelabellingBudgetExceeded(TTRError):
    """The relabelling search visited more nodes than its budget allowed."""


class TTRSyntaxError(TTRError):
    """Malformed TTR notation, with its place: ``source:line:col``, the line and a caret.

    Lines are counted as the notation's scanner counts them (``\\n`` or ``\\r\\n`` ends a
    line) and the line is quoted through :func:`excerpt`.

    >>> err = TTRSyntaxError("expected ':'", text="[x e]", line=1, column=4, hint="a field is label : type")
    >>> print(err)
    <string>:1:4: expected ':'
        [x e]
           ^
    hint: a field is label : type
    """

    def __init__(
        self,
        message: str,
        *,
        text: str = "",
        line: int = 1,
        column: int = 1,
        source: str = "<string>",
        hint: str | None = None,
    ) -> None:
        self.message = message
        self.text = text
        self.line = line
        self.column = column
        self.source = source
        self.hint = hint
        super().__init__(self._render())

    @property
    def offending_line(self) -> str:
        lines = self.text.split("\n")
        return lines[self.line - 1].removesuffix("\r") if 0 < self.line <= len(lines) else ""

    def _render(self) -> str:
        out = [f"{self.source}:{self.line}:{self.column}: {clip(self.message)}"]
        if self.offending_line:
            out.extend("    " + part for part in excerpt(self.offending_line, self.column))
        if self.hint:
            out.append(f"hint: {clip(self.hint)}")
        return "\n".join(out)
