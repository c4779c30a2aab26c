"""The one exception tree of ``ds_grammar``: :class:`GrammarError` and its subclasses.

Every problem found in a grammar folder (syntax error, unknown label, unknown action,
unknown lexical template, argument-count mismatch, bad macro call) is a
:class:`GrammarError` carrying ``file:line:col``, the offending line and a caret.

>>> err = GrammarError("unknown action 'pot'", file="lexical-actions.txt", line=3, column=9,
...                    text="THEN    pot(ty(e))", hint="did you mean put(...)?")
>>> print(err)
lexical-actions.txt:3:9: unknown action 'pot'
    THEN    pot(ty(e))
            ^
hint: did you mean put(...)?
>>> isinstance(GrammarSyntaxError("x"), GrammarError)
True
"""

from __future__ import annotations

from ttr.errors import clip, excerpt

__all__ = ["GrammarError", "GrammarErrors", "GrammarSyntaxError"]


class GrammarError(Exception):
    """Root of every error ``ds_grammar`` raises on purpose.

    ``text`` is the offending line itself (not the whole file); ``column`` is 1-based. The
    message quotes at most a window of the line, with the caret under the column whatever
    tabs, control or wide characters come before it (:func:`ttr.errors.excerpt`); a
    megabyte-long word in the message is cut (:func:`ttr.errors.clip`).
    ``note`` says where the line came from when it was produced by substitution (a lexicon
    entry instantiating a template, a macro call). ``severity`` is ``"error"`` or
    ``"warning"`` (something DyLan skips on purpose, e.g. a lexicon line whose template is
    commented out: reported, never silently dropped, but the grammar still loads).
    """

    def __init__(
        self,
        message: str,
        *,
        file: str = "<string>",
        line: int = 0,
        column: int = 0,
        text: str = "",
        hint: str | None = None,
        note: str | None = None,
        severity: str = "error",
    ) -> None:
        self.message = message
        self.severity = severity
        self.file = file
        self.line = line
        self.column = column
        self.text = text
        self.hint = hint
        self.note = note
        super().__init__(self._render())

    @property
    def location(self) -> str:
        """``file:line:col`` (``file`` alone when the problem has no line)."""
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{max(self.column, 1)}"

    def _render(self) -> str:
        tag = "" if self.severity == "error" else f"{self.severity}: "
        out = [f"{clip(self.location)}: {tag}{clip(self.message)}"]
        if self.text:
            out.extend("    " + part for part in excerpt(self.text, self.column))
        if self.note:
            out.append(f"note: {clip(self.note)}")
        if self.hint:
            out.append(f"hint: {clip(self.hint)}")
        return "\n".join(out)


class GrammarSyntaxError(GrammarError):
    """Malformed text in a grammar file (the Lark grammar rejected it)."""


class GrammarErrors(GrammarError):
    """Several problems at once (raised by :func:`ds_grammar.grammar.loader.load_grammar`).

    ``errors`` holds every problem; the message shows the first and counts the rest.

    >>> e = GrammarErrors([GrammarError("a", file="f", line=1), GrammarError("b")])
    >>> str(e).splitlines()[0], len(e.errors)
    ('f:1:1: a (and 1 more problem)', 2)
    """

    def __init__(self, errors: list[GrammarError]) -> None:
        self.errors = list(errors)
        first = self.errors[0]
        more = len(self.errors) - 1
        super().__init__(
            first.message + (f" (and {more} more problem{'s' if more > 1 else ''})" if more else ""),
            file=first.file,
            line=first.line,
            column=first.column,
            text=first.text,
            hint=first.hint,
            note=first.note,
        )
