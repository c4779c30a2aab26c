"""The files of a grammar folder read as DyLan reads them: their names, comments, lines,
blocks separated by empty lines, the IF/THEN/ELSE keywords of a line, and placeholder
substitution in template and macro lines.

>>> [ln.text for ln in read_lines("a // note\\n\\n//* x\\ny *// b\\n", "f.txt", []) if ln]
['a', 'b']

Lines end at ``\\n``, ``\\r\\n`` or a lone ``\\r`` only, as Java's ``readLine`` (DyLan),
Python's text files and the grammar test files' parser count them (:func:`text_lines`): a
form feed, a vertical tab or a ``\\u2028`` stays inside its line, so every line number an
error gives is the one an editor shows (and the caret stands under the column:
:func:`ttr.errors.excerpt`).
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import attrs

from ds_grammar.errors import GrammarError, GrammarSyntaxError
from ds_grammar.grammar.syntax import Location

__all__ = [
    "COMPUTATIONAL_ACTIONS_FILE",
    "GRAMMAR_FILES",
    "LEXICAL_ACTIONS_FILE",
    "LEXICAL_MACROS_FILE",
    "LEXICON_FILE",
    "SPEECH_ACT_FILE",
    "TEMPLATE_HEAD",
    "Line",
    "blocks",
    "call_args",
    "end_of_nested",
    "has_else",
    "has_if",
    "instantiate",
    "keyword",
    "read_lines",
    "starts_if",
    "text_lines",
]

LEXICON_FILE = "lexicon.txt"
LEXICAL_ACTIONS_FILE = "lexical-actions.txt"
LEXICAL_MACROS_FILE = "lexical-macros.txt"
COMPUTATIONAL_ACTIONS_FILE = "computational-actions.txt"
SPEECH_ACT_FILE = "speech-act-inference-grammar.txt"
GRAMMAR_FILES = (LEXICON_FILE, LEXICAL_ACTIONS_FILE, LEXICAL_MACROS_FILE,
                 COMPUTATIONAL_ACTIONS_FILE, SPEECH_ACT_FILE)

@attrs.frozen
class Line:
    """One non-comment line: number, 1-based column of ``text`` in ``raw``, text, raw line."""

    number: int
    column: int
    text: str
    raw: str

    def at(self, file: str, offset: int = 0) -> Location:
        return Location(file, self.number, self.column + offset, self.raw)

    def with_text(self, text: str, offset: int) -> Line:
        return Line(self.number, self.column + offset, text, self.raw)


_BEGIN, _END, _LINE = "//*", "*//", "//"
_LINE_END = re.compile(r"\r\n|\r|\n")
_INLINE_BLOCK = re.compile(re.escape(_BEGIN) + ".*?" + re.escape(_END))


def _blank(s: str) -> str:
    return " " * len(s)


def text_lines(text: str) -> list[str]:
    """The lines of a file's ``text``: split at ``\\n``, ``\\r\\n`` and a lone ``\\r``, with
    no empty line after a final line end. Unlike :meth:`str.splitlines`, no other
    character (``\\f``, ``\\v``, ``\\x1c``-``\\x1e``, ``\\x85``, ``\\u2028``, ``\\u2029``)
    ends a line.

    >>> text_lines("a\\r\\nb\\fc\\u2028d\\n\\ne\\rf\\n")
    ['a', 'b\\x0cc\\u2028d', '', 'e', 'f']
    >>> text_lines(""), text_lines("x")
    ([], ['x'])
    """
    lines = _LINE_END.split(text)
    if lines[-1] == "":
        lines.pop()
    return lines


def read_lines(
    content: str, file: str, errors: list[GrammarError], comments: list[str] | None = None,
    whitespace: list[tuple[int, int]] | None = None,
) -> list[Line | None]:
    """DyLan's line reading: None for an empty line (ends a block), comment lines dropped.

    Comment text is blanked with spaces (columns stay right); the text is stripped. The
    comment text itself is appended to ``comments`` when given; a line of only spaces or
    tabs (not empty) that ends a block is appended to ``whitespace`` when given, as its
    number and the index of its None in the result.
    """
    keep = comments if comments is not None else []
    out: list[Line | None] = []
    content = content.removeprefix("\ufeff")
    commented = False
    opened_at: tuple[int, int, str] | None = None
    for number, raw in enumerate(text_lines(content), start=1):
        if not raw.strip():
            if not commented:
                if raw and whitespace is not None:
                    whitespace.append((number, len(out)))
                out.append(None)
            continue
        line = _INLINE_BLOCK.sub(lambda m: _blank(m.group(0)), raw)
        if commented:
            end = line.find(_END)
            if end < 0:
                keep.append(raw)
                continue
            keep.append(line[:end])
            commented = False
            opened_at = None
            line = _blank(line[: end + len(_END)]) + line[end + len(_END) :]
        begin = line.find(_BEGIN)
        if begin >= 0:
            commented = True
            opened_at = (number, begin + 1, raw)
            keep.append(line[begin + len(_BEGIN) :])
            line = line[:begin]
        cut = line.find(_LINE)
        if cut >= 0:
            keep.append(line[cut + len(_LINE) :])
            line = line[:cut]
        if not line.strip():
            continue  # a comment-only line: skipped, does not end a block
        col = len(line) - len(line.lstrip()) + 1
        out.append(Line(number, col, line.strip(), raw))
    if commented and opened_at is not None:
        n, c, raw = opened_at
        errors.append(
            GrammarSyntaxError(
                "block comment '//*' is never closed with '*//'",
                file=file,
                line=n,
                column=c,
                text=raw,
            )
        )
    return out


def blocks(lines: list[Line | None]) -> Iterator[list[Line]]:
    """Blocks of lines separated by empty lines (DyLan: an empty line ends an entry)."""
    block: list[Line] = []
    for ln in lines:
        if ln is None:
            if block:
                yield block
                block = []
        else:
            block.append(ln)
    if block:
        yield block


_KEYWORD = re.compile(r"(IF|THEN|ELSE)(?![A-Za-z0-9_\-])\s*")
TEMPLATE_HEAD = re.compile(r"(.+?)\((.+)\)")
"""A lexical action's head: ``name(PLACEHOLDER,...)``."""


def keyword(text: str) -> tuple[str | None, str, int]:
    """Leading IF/THEN/ELSE keyword, the rest, and the rest's offset in ``text``."""
    m = _KEYWORD.match(text)
    if not m:
        return None, text, 0
    return m.group(1), text[m.end() :], m.end()


def starts_if(text: str) -> bool:
    return keyword(text)[0] == "IF"


def has_else(text: str) -> bool:
    return keyword(text)[0] == "ELSE"


def has_if(text: str) -> bool:
    kw, rest, _ = keyword(text)
    return kw == "IF" or (kw is not None and keyword(rest)[0] == "IF")


def end_of_nested(lines: list[Line], i: int) -> int:
    """Index after the nested IF starting at line ``i`` (DyLan's ELSE/IF counting)."""
    level = 1
    j = i + 1
    while j < len(lines):
        text = lines[j].text
        if has_else(text):
            level -= 1
        if level < 0:
            break
        if has_if(text):
            level += 1
        j += 1
    return j


def instantiate(
    lines: tuple[tuple[Location, str], ...], params: tuple[str, ...], args: tuple[str, ...]
) -> list[Line]:
    """DyLan's placeholder substitution (in order, only for the arguments given) as lines."""
    pairs = [(p, a) for p, a in zip(params, args) if p]
    out = []
    for where, orig in lines:
        text = orig
        for p, a in pairs:
            text = text.replace(p, a)
        raw = where.text if text == orig else _resubstituted(where.text, orig, text)
        out.append(Line(where.line, where.column, text, raw))
    return out


def _resubstituted(raw: str, orig: str, new: str) -> str:
    """The raw line with its content replaced by the substituted content (for carets)."""
    at = raw.find(orig)
    return raw if at < 0 else raw[:at] + new + raw[at + len(orig) :]


def call_args(key: str) -> tuple[str, ...]:
    m = re.fullmatch(r"[^()]+\((.*)\)", key)
    return tuple(m.group(1).split(",")) if m else ()
