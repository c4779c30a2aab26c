"""The lexer of the TTR notation: one regular expression made from the grammar's terminals.

Besides cutting the text into tokens, :class:`Scanner` turns the separators between the
fields of a record type into ``SEP`` tokens and rejects input nested deeper than
:data:`MAX_DEPTH`; :func:`names_in` finds the labels and lambda variables a text defines,
which decide whether a bare name is a path or a constant (see :mod:`ttr.parse`).

>>> from ttr.parse import tokenize
>>> [t.type for t in tokenize("[x : e, y : e]")]
['LSQB', 'NAME', 'COLON', 'NAME', 'SEP', 'NAME', 'COLON', 'NAME', 'RSQB']
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from typing import Any

import lark
from lark import Token

__all__ = [
    "MAX_CHAIN",
    "MAX_DEPTH",
    "BadCharacter",
    "GivenTokens",
    "KeepSeparators",
    "Scanner",
    "StraySeparator",
    "TooDeep",
    "names_in",
]

MAX_DEPTH = 100
"""The deepest nesting :func:`parse` accepts: types and terms inside types and terms
(brackets, operators, lambdas, function applications), counted along the deepest branch.
Every operation of the package handles values this deep; deeper input is rejected with a
:class:`~ttr.errors.TTRSyntaxError` rather than accepted and left to overflow the stack."""

MAX_CHAIN = 10 * MAX_DEPTH
"""The most binary operators one bracket (or one field) may hold in a row. The scanner
rejects a longer chain before it is parsed, so that rejecting a long chain (which nests as
deep as it is long when its operators share a precedence) stays linear in its length."""

_OPENERS = {"[": "]", "(": ")", "list(": ")", "_{": "}"}
_CLOSERS = {"]", ")", "}"}
_TYPE_STARTERS = {":", "^", "(", "->", "||", "&&", "++", "→", "∨", "∧", "∧.", "."}


class StraySeparator(Exception):
    def __init__(self, token: Token, message: str) -> None:
        super().__init__(message)
        self.token = token
        self.message = message


class TooDeep(Exception):
    """The input nests deeper than :data:`MAX_DEPTH` (at ``token``, when known)."""

    def __init__(self, token: Token | None = None) -> None:
        super().__init__(f"nested too deeply: at most {MAX_DEPTH} levels")
        self.token = token


class BadCharacter(Exception):
    def __init__(self, pos: int, line: int, column: int) -> None:
        super().__init__(f"unexpected character at {line}:{column}")
        self.pos, self.line, self.column = pos, line, column


class Scanner:
    """The lexer: one regular expression made from the grammar's own terminals.

    Besides cutting the text into tokens it turns ``|`` and line breaks between the fields
    of a record type into ``SEP``: a separator counts only where ``[`` is the innermost open
    bracket; a run of separators (``|`` and line breaks, with comments) is one ``SEP``
    holding at most one ``|``; separators right after ``[`` or right before ``]`` are
    dropped (line breaks) or rejected (``|``); line breaks anywhere else are dropped. (A
    hand-rolled scanner over Lark's terminal definitions is about twice as fast as Lark's
    own lexer, and lexing was half the parsing time.)
    """

    def __init__(self, parser: lark.Lark) -> None:
        ordered = sorted(
            (t for t in parser.terminals if t.name != "SEP"),
            key=lambda t: (-t.priority, -t.pattern.max_width, -len(t.pattern.value), t.name),
        )
        self.regex = re.compile("|".join(f"(?P<{t.name}>{t.pattern.to_regexp()})" for t in ordered))
        self.ignore = frozenset(parser.lexer_conf.ignore)

    def tokens(self, text: str) -> list[Token]:
        out: list[Token] = []
        pending: list[Token] = []
        stack: list[str] = []
        operators = [0]  # binary operators in the chain being read, per open bracket
        match, ignore = self.regex.match, self.ignore
        pos, line, line_start, n = 0, 1, 0, len(text)
        while pos < n:
            m = match(text, pos)
            if m is None or m.end() == pos:
                raise BadCharacter(pos, line, pos - line_start + 1)
            kind, end = m.lastgroup, m.end()
            assert kind is not None
            if kind in ignore:
                pos = end
                continue
            value = m.group()
            tok = Token(kind, value, pos, line, pos - line_start + 1)
            pos = end
            if kind == "BAR" or kind == "NL" or (kind == "COMMA" and stack and stack[-1] == "["):
                if kind == "NL":
                    line, line_start = line + 1, end
                if stack and stack[-1] == "[":
                    pending.append(tok)
                elif kind == "BAR":
                    out.append(tok)
                continue
            if pending:
                self._separator(out, pending, tok)
                pending = []
                operators[-1] = 0  # a new field: a new chain of operators
            if kind == "NAME" or kind == "STRING":
                pass
            elif kind == "BINOP" or kind == "AT":
                operators[-1] += 1
                if operators[-1] > MAX_CHAIN:
                    raise TooDeep(tok)
            elif value in _OPENERS or kind == "LIST_OPEN":
                stack.append(value)
                operators.append(0)
                if len(stack) > MAX_DEPTH:
                    raise TooDeep(tok)
            elif value in _CLOSERS and stack:
                stack.pop()
                operators.pop()
            out.append(tok)
        return out

    @staticmethod
    def _separator(out: list[Token], pending: list[Token], tok: Token) -> None:
        bars = [t for t in pending if t.type in ("BAR", "COMMA")]
        if (out and out[-1].value == "[") or tok.value == "]":
            if bars:
                where = "after the last" if tok.value == "]" else "before the first"
                raise StraySeparator(bars[0], f"stray {bars[0].value!r} {where} field")
        elif len(bars) > 1:
            raise StraySeparator(bars[1], f"stray {bars[1].value!r}: two separators in a row")
        else:
            first = bars[0] if bars else pending[0]
            out.append(Token.new_borrow_pos("SEP", first.value, first))


class KeepSeparators:
    """(Only makes Lark keep the BAR and NL terminals, which no rule uses, for the scanner.)"""

    always_accept = ("BAR", "NL")

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        return stream


class GivenTokens(lark.lexer.Lexer):
    """Lark's side of :class:`Scanner`: the parser is handed the token list."""

    def __init__(self, lexer_conf: Any) -> None:
        pass

    def lex(self, data: Any) -> Iterator[Token]:  # type: ignore[override]
        return iter(data)


def names_in(tokens: Sequence[Token]) -> tuple[frozenset[str], frozenset[str]]:
    labels: set[str] = set()
    binders: set[str] = set()
    for i, tok in enumerate(tokens):
        if tok.type != "NAME" or i + 1 >= len(tokens):
            continue
        nxt = tokens[i + 1]
        prev = tokens[i - 1] if i else None
        if prev is not None and prev.type in ("AT", "DOT"):
            continue
        if prev is not None and prev.type == "LAMBDA":
            binders.add(tok.value)
        elif nxt.value == "^":
            if not (prev is not None and prev.value == ":" and _lambda_head(tokens, i - 2)):
                binders.add(tok.value)  # (else it is the domain of `R:dom^body`)
        elif nxt.type == "MANIFEST":
            labels.add(tok.value)
        elif nxt.value == ":":
            if prev is None:  # `x : e` (a field) or `R:T^body` (a lambda): either
                labels.add(tok.value)
                binders.add(tok.value)
            elif prev.type == "SEP" or prev.value == "[":
                labels.add(tok.value)
            elif prev.type == "LIST_OPEN" or prev.value in _TYPE_STARTERS:
                binders.add(tok.value)
    return frozenset(labels), frozenset(binders)


def _lambda_head(tokens: Sequence[Token], i: int) -> bool:
    """Is ``tokens[i]`` a name that starts a type (so ``NAME :`` there heads a lambda)?"""
    if i < 0 or tokens[i].type != "NAME":
        return False
    if i == 0:
        return True
    prev = tokens[i - 1]
    return prev.type == "LIST_OPEN" or prev.value in _TYPE_STARTERS and prev.type != "SEP"
