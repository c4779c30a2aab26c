"""The one exception tree of ``ttr``: :class:`TTRError` and its syntax-error subclass."""

from __future__ import annotations

__all__ = ["TTRError", "TTRSyntaxError"]


class TTRError(Exception):
    """Root of every error ``ttr`` raises on purpose (bad input, ill-formed types)."""


class TTRSyntaxError(TTRError):
    """Malformed TTR notation, with its place: ``source:line:col``, the line and a caret.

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
        lines = self.text.splitlines()
        return lines[self.line - 1] if 0 < self.line <= len(lines) else ""

    def _render(self) -> str:
        out = [f"{self.source}:{self.line}:{self.column}: {self.message}"]
        if self.offending_line:
            out.append("    " + self.offending_line)
            out.append("    " + " " * (self.column - 1) + "^")
        if self.hint:
            out.append(f"hint: {self.hint}")
        return "\n".join(out)
