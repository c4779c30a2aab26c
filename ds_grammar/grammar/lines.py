r"""One line of a grammar file parsed with the Lark grammar (``grammar_files.lark``): a
label or an atomic action, cached per text, every Lark error turned into a
:class:`~ds_grammar.errors.GrammarSyntaxError` with the place, a caret and a hint.

>>> parse_label("¬<\\/1>Ex.x")
NegatedLabel(label=ModalLabel(modality=Modality(ops=(Op(up=False, path='1'),)), label=ExistentialLabel(variable='x', label=BoundVariable(name='x')), universal=False))
>>> parse_label("tyy(e)")
Traceback (most recent call last):
...
ds_grammar.errors.GrammarSyntaxError: <string>:1:1: unknown label 'tyy'
    tyy(e)
    ^
hint: did you mean 'ty'?
>>> try:
...     parse_label("xyzzy(e)")
... except GrammarSyntaxError as e:
...     print(e.hint)
labels are ty(..), fo(..), tn(..), +FEATURE, !, person/class/tense(..), Speaker(..), sa:ACT(..), complete, subsumes(..), ?L, ¬L, Ex.L, <M>L, (A & B), (A || B)
"""

from __future__ import annotations

import re
import threading
from importlib import resources
from typing import Any

import lark
from lark import Lark

from ds_grammar.errors import GrammarError, GrammarSyntaxError
from ds_grammar.grammar.build import Build, LineProblem, MacroRef
from ds_grammar.grammar.suggest import did_you_mean
from ds_grammar.grammar.syntax import Action, Label, Location
from ttr.memo import Memo

__all__ = ["ACTION_HINT", "ACTION_WORDS", "LABEL_HINT", "parse_action", "parse_label", "parse_text", "parses"]

LABEL_HINT = (
    "labels are ty(..), fo(..), tn(..), +FEATURE, !, person/class/tense(..), Speaker(..), "
    "sa:ACT(..), complete, subsumes(..), ?L, ¬L, Ex.L, <M>L, (A & B), (A || B)"
)
ACTION_HINT = (
    "actions are make/go/put/delete/freshput/ttrput/conjoin/merge/copy_content/gofirst(..), "
    "abort, do_nothing, beta-reduce, addaxiom, unreduce, ground, infer-sa, or a macro call"
)

# --------------------------------------------------------------------------- Lark parser

_LARK: Lark | None = None
_LOCK = threading.Lock()


def _lark() -> Lark:
    """The line parser, built once per process from the packaged ``grammar_files.lark``.

    The transformer runs inside the LALR parser (no parse tree is built); it reads the
    line being parsed from :data:`_BUILD`, which :func:`_parse_uncached` sets under a lock.
    """
    global _LARK
    if _LARK is None:
        text = resources.files("ds_grammar.grammar").joinpath("grammar_files.lark").read_text("utf-8")
        _LARK = Lark(
            text,
            parser="lalr",
            lexer="contextual",
            start=["label", "action"],
            propagate_positions=True,
            maybe_placeholders=True,
            transformer=_BUILD,
        )
    return _LARK


_BUILD = Build("", Location("<string>", 1))

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")
_LABEL_WORDS = frozenset(
    ["ty", "Ty", "fo", "Fo", "tn", "Tn", "person", "Person", "class", "Class", "tense", "Tense", "accept", "Accept", "Speaker", "PrevSpeaker", "Addressee", "Assert", "complete", "subsumes", "sa"]
)
_ACTION_WORDS = frozenset(
    ["make", "go", "gofirst", "put", "delete", "freshput", "ttrput", "conjoin", "merge", "copy_content", "abort", "do_nothing", "beta-reduce", "addaxiom", "unreduce", "ground", "infer-sa"]
)
_KNOWN_WORDS = _LABEL_WORDS | _ACTION_WORDS
ACTION_WORDS = _ACTION_WORDS
"""The names of the atomic actions."""


def _bracket_problem(text: str) -> tuple[str, int] | None:
    """The first unbalanced or mismatched bracket: message and 1-based column."""
    pairs = {")": "(", "]": "["}
    stack: list[tuple[str, int]] = []
    for i, ch in enumerate(text):
        if ch in "([":
            stack.append((ch, i))
        elif ch in ")]":
            if not stack:
                return f"'{ch}' without an opening '{pairs[ch]}'", i + 1
            opener, at = stack.pop()
            if opener != pairs[ch]:
                return f"'{ch}' closes the '{opener}' opened at column {at + 1}", i + 1
    if stack:
        opener, at = stack[-1]
        return f"'{opener}' is never closed", at + 1
    return None


_LABEL_STARTS = frozenset({"TY", "FO", "TN", "PREDICATE", "COMPLETE", "SUBSUMES"})


def _hint(word: str, known: frozenset[str], general: str) -> str:
    """"did you mean ...?" for a misspelt keyword, else the general hint."""
    return did_you_mean(word, known) or general
_ACTION_STARTS = frozenset({"PUT", "MAKE", "GO", "ACTION_NAME"})


def _explain(exc: lark.exceptions.UnexpectedInput, text: str, start: str) -> tuple[str, int, str]:
    """Message, column (1-based, in ``text``) and hint for a Lark error."""
    bracket = _bracket_problem(text)
    if bracket is not None:
        return f"unbalanced brackets: {bracket[0]}", bracket[1], (
            "every ( and [ needs its own closing ) or ]"
        )
    col = getattr(exc, "column", None)
    if not isinstance(col, int) or col < 1:
        col = len(text.rstrip()) + 1
    expected: set[str] = set(getattr(exc, "expected", None) or getattr(exc, "allowed", None) or ())
    if isinstance(exc, lark.exceptions.UnexpectedEOF) or (
        isinstance(exc, lark.exceptions.UnexpectedToken) and exc.token.type == "$END"
    ):
        return "unexpected end of line", len(text.rstrip()) + 1, (
            LABEL_HINT if start == "label" else ACTION_HINT
        )
    begin = col - 1
    while begin > 0 and (text[begin - 1].isalnum() or text[begin - 1] in "_-"):
        begin -= 1
    m = _IDENT.match(text, begin)
    if m and m.end() >= col - 1 and m.group(0) not in _KNOWN_WORDS:
        word = m.group(0)
        prefix = text[begin : col - 1]
        if prefix in _LABEL_WORDS or (not prefix and expected & _LABEL_STARTS):
            return f"unknown label '{word}'", begin + 1, _hint(word, _LABEL_WORDS, LABEL_HINT)
        if prefix in _ACTION_WORDS or (not prefix and expected & _ACTION_STARTS):
            return f"unknown action '{word}'", begin + 1, _hint(word, _ACTION_WORDS, ACTION_HINT)
    if start == "action":
        m = _IDENT.match(text)
        if m and m.group(0) not in _KNOWN_WORDS and text[m.end() : m.end() + 1] == "(":
            return f"unknown action '{m.group(0)}'", 1, _hint(
                m.group(0), _ACTION_WORDS, ACTION_HINT + " (macro arguments cannot contain brackets)"
            )
    bad = text[col - 1] if col - 1 < len(text) else "end of line"
    shown = ", ".join(sorted({_nice(e) for e in expected})[:8])
    return f"unexpected {bad!r}", col, (f"expected one of: {shown}" if shown else "")


_NICE = {
    "LPAR": "'('",
    "RPAR": "')'",
    "LSQB": "'['",
    "RSQB": "']'",
    "LESSTHAN": "'<'",
    "MORETHAN": "'>'",
    "COMMA": "','",
    "QMARK": "'?'",
    "PLUS": "'+'",
    "BANG": "'!'",
}


def _nice(name: str) -> str:
    return _NICE.get(name, name.lower())


_LINE_CACHE: Memo[tuple[Any, ...], Any] = Memo(50_000)


def parse_text(text: str, start: str, where: Location) -> Any:
    """Parse one line's content; raise GrammarSyntaxError located at ``where``.

    Results (and errors) are cached per text, so reading a folder again (lint, then parse;
    the mutation tests) only parses lines that changed. A value holding a TTR formula
    remembers its place, so for those the place is part of the key.
    """
    hit: tuple[Any, ...] | None = _LINE_CACHE.get((start, text))
    if hit is None:
        try:
            value, placed = _parse_uncached(text, start, where)
            hit = ("ok", value, placed)
        except _Failure as exc:
            hit = ("err", exc)
        _LINE_CACHE.put((start, text), hit)
    if hit[0] == "err":
        fail: _Failure = hit[1]
        raise GrammarSyntaxError(
            fail.message,
            file=where.file,
            line=where.line,
            column=where.column + fail.column - 1,
            text=where.text,
            hint=fail.hint or None,
        )
    if not hit[2]:
        return hit[1]
    key = (start, text, where.file, where.line, where.column, where.text)
    value = _LINE_CACHE.get(key)
    if value is None:
        value = _parse_uncached(text, start, where)[0]
        _LINE_CACHE.put(key, value)
    return value


class _Failure(Exception):
    def __init__(self, message: str, column: int, hint: str) -> None:
        super().__init__(message)
        self.message = message
        self.column = column
        self.hint = hint


def _parse_uncached(text: str, start: str, where: Location) -> tuple[Any, bool]:
    """The value and whether it holds a located TTR formula; raise _Failure."""
    with _LOCK:
        parser = _lark()
        _BUILD.text, _BUILD.where, _BUILD.placed = text, where, False
        try:
            return parser.parse(text, start=start), _BUILD.placed
        except lark.exceptions.UnexpectedInput as exc:
            message, col, hint = _explain(exc, text, start)
        except LineProblem as problem:
            message, col, hint = problem.message, problem.column, problem.hint or ""
        except lark.exceptions.VisitError as exc:
            inner = exc.orig_exc
            if not isinstance(inner, LineProblem):
                raise
            message, col, hint = inner.message, inner.column, inner.hint or ""
    raise _Failure(message, col, hint)


def parses(start: str, text: str) -> bool:
    try:
        parse_text(text, start, Location("<string>", 1, 1, text))
    except GrammarError:
        return False
    return True


def parse_label(text: str) -> Label:
    """One label in DyLan notation (``?ty(e)``, ``<\\/0>Ex.x``, ``(ty(t) || ty(e>t))``)."""
    return parse_text(text, "label", Location("<string>", 1, 1, text))  # type: ignore[no-any-return]


def parse_action(text: str) -> Action:
    """One atomic action (``put(ty(e))``, ``go(/\\1)``); macro calls are not allowed."""
    value = parse_text(text, "action", Location("<string>", 1, 1, text))
    if isinstance(value, MacroRef):
        raise GrammarError(
            f"unknown action '{value.name}'", file="<string>", line=1, column=1, text=text,
            hint=ACTION_HINT,
        )
    return value  # type: ignore[no-any-return]
