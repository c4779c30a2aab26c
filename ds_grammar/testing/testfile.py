r"""Reading a grammar test file (docs/grammar-tests.md) into values.

The file's lines are parsed with its Lark grammar (``grammar_tests.lark``); each record
type with ``ttr.parse`` and each act list with
:meth:`~ds_grammar.dialogue.speech_acts.SpeechAct.from_text`. Every problem is a
:class:`~ds_grammar.errors.GrammarSyntaxError` at ``file:line:col`` with the line and a
caret (:func:`read_test_text` raises the first, :class:`~ds_grammar.errors.GrammarErrors`
when there are several).

>>> tests = read_test_text('''
... parse: this is red .
...   semantics: [x==this : e|y==red : e|p==color(y) : t]
...   acts: info(colour=red)
... fail: this are red .
... dialogue: a short answer
...   T: what is this ?
...   L: a square .
...     acts: info(shape=square)
... ''')
>>> [type(t).__name__ for t in tests.items]
['ParseTest', 'FailTest', 'DialogueTest']
>>> [str(a) for a in tests.items[0].checks[1].value]
['info(colour=red)']
>>> read_test_text("parse: it is red\n  semantic: [x : e]", "t.txt")
Traceback (most recent call last):
...
ds_grammar.errors.GrammarSyntaxError: t.txt:2:3: unknown key 'semantic:'
      semantic: [x : e]
      ^
hint: did you mean 'semantics:'?
"""

from __future__ import annotations

import threading
from importlib import resources
from pathlib import Path
from typing import Any

import attrs
import lark
from lark import Lark

from ds_grammar.dialogue.speech_acts import SpeechAct
from ds_grammar.errors import GrammarError, GrammarErrors, GrammarSyntaxError
from ds_grammar.grammar.files import text_lines
from ds_grammar.grammar.suggest import did_you_mean
from ds_grammar.grammar.syntax import Location
from ttr.errors import TTRError
from ttr.parse import parse as parse_ttr
from ttr.types import Type

__all__ = [
    "CHECKS",
    "Check",
    "DialogueTest",
    "FailTest",
    "ParseTest",
    "TestFile",
    "TurnTest",
    "read_test_file",
    "read_test_text",
]

CHECKS = {
    "parse": ("semantics", "acts", "complete"),
    "fail": (),
    "turn": ("agreed", "semantics", "acts", "ok"),
}
"""The checks each kind of line may have."""

_KEYS = ("semantics", "agreed", "acts", "complete", "ok")
_ITEMS = ("parse", "fail", "dialogue")


@attrs.frozen
class Check:
    """One check: ``key`` (``semantics``, ``agreed``, ``acts``, ``complete``, ``ok``) and
    its value (a record type, a tuple of speech acts, a truth value)."""

    key: str
    value: Any
    where: Location = attrs.field(eq=False)


@attrs.frozen
class ParseTest:
    """``parse: UTTERANCE``: every word must parse; then each check must hold."""

    text: str
    checks: tuple[Check, ...]
    where: Location = attrs.field(eq=False)


@attrs.frozen
class FailTest:
    """``fail: UTTERANCE``: some word of it must fail to parse."""

    text: str
    where: Location = attrs.field(eq=False)


@attrs.frozen
class TurnTest:
    """``SPEAKER: UTTERANCE`` in a dialogue, with its checks."""

    speaker: str
    text: str
    checks: tuple[Check, ...]
    where: Location = attrs.field(eq=False)


@attrs.frozen
class DialogueTest:
    """``dialogue: TITLE`` and its turns, parsed in one shared context in order."""

    title: str
    turns: tuple[TurnTest, ...]
    where: Location = attrs.field(eq=False)


@attrs.frozen
class TestFile:
    """The items of one test file, in order."""

    __test__ = False  # not a pytest test class

    file: str
    items: tuple[ParseTest | FailTest | DialogueTest, ...]


_LARK: Lark | None = None
_LOCK = threading.Lock()


def _lark() -> Lark:
    global _LARK
    with _LOCK:
        if _LARK is None:
            text = resources.files("ds_grammar.testing").joinpath("grammar_tests.lark")
            _LARK = Lark(text.read_text("utf-8"), parser="lalr", lexer="contextual",
                         propagate_positions=True)
        return _LARK


def read_test_file(path: str | Path) -> TestFile:
    """The test file at ``path`` (UTF-8); a file that cannot be read is a GrammarError."""
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise GrammarError(f"cannot read the test file: {exc}", file=str(path)) from exc
    return read_test_text(text, str(path))


def read_test_text(text: str, file: str = "<string>") -> TestFile:
    """The test file whose text is ``text`` (problems located in ``file``)."""
    lines = text_lines(text)
    try:
        tree = _lark().parse("\n" + "\n".join(lines) + "\n")
    except lark.exceptions.UnexpectedInput as exc:
        raise _syntax_error(exc, lines, file) from None
    reader = _Reader(file, lines)
    items = tuple(reader.item(node) for node in tree.children)
    if reader.errors:
        raise reader.errors[0] if len(reader.errors) == 1 else GrammarErrors(reader.errors)
    return TestFile(file, items)


def _syntax_error(exc: lark.exceptions.UnexpectedInput, lines: list[str], file: str
                  ) -> GrammarSyntaxError:
    line = max(getattr(exc, "line", 2) - 1, 1)
    column = max(getattr(exc, "column", 1), 1)
    raw = lines[line - 1] if line - 1 < len(lines) else ""
    word = raw[column - 1:].split(" ")[0].split("\t")[0]
    at_start = not raw[:column - 1].strip()
    name = word[:-1]
    if at_start and word.endswith(":") and name in _KEYS + _ITEMS:
        message = f"'{word}' cannot come here"
        hint = "a check goes after the parse: item or the turn it checks"
    elif at_start and word.endswith(":") and name[:1].isupper():
        message = f"a turn '{word}' outside a dialogue"
        hint = did_you_mean(word.lower(), [k + ":" for k in _KEYS + _ITEMS]) or (
            "a dialogue: line goes before its turns")
    elif at_start and word.endswith(":"):
        message = f"unknown key '{word}'"
        hint = did_you_mean(word, [k + ":" for k in _KEYS + _ITEMS])
    elif at_start:
        message = "a line starts with parse:, fail:, dialogue:, a check or a speaker"
        hint = ("checks: " + ", ".join(k + ":" for k in _KEYS)
                + "; a speaker is a name starting with a capital letter, then ':'")
    else:
        key = raw[:column - 1].split()[-1] if raw[:column - 1].split() else ""
        message = (f"nothing after '{key}'" if not raw[column - 1:].strip()
                   else "unexpected text")
        hint = "an utterance goes there" if key in ("parse:", "fail:") else None
    return GrammarSyntaxError(message, file=file, line=line, column=column, text=raw,
                              hint=hint or None)


class _Reader:
    """Parse tree -> test values, every problem kept with its place."""

    def __init__(self, file: str, lines: list[str]) -> None:
        self.file = file
        self.lines = lines
        self.errors: list[GrammarError] = []

    def where(self, tok: lark.Token) -> Location:
        line = (tok.line or 2) - 1
        raw = self.lines[line - 1] if 0 < line <= len(self.lines) else ""
        return Location(self.file, line, tok.column or 1, raw)

    def error(self, tok: lark.Token, message: str, *, column: int | None = None,
              line: int | None = None, hint: str | None = None) -> None:
        w = self.where(tok)
        at = w.line if line is None else line
        raw = self.lines[at - 1] if 0 < at <= len(self.lines) else ""
        self.errors.append(GrammarSyntaxError(
            message, file=self.file, line=at, column=w.column if column is None else column,
            text=raw, hint=hint))

    def item(self, node: lark.Tree[lark.Token]) -> ParseTest | FailTest | DialogueTest:
        kw, *rest = node.children
        assert isinstance(kw, lark.Token)
        match node.data:
            case "parse_item":
                text = self.text(kw, rest[0])
                return ParseTest(text, self.checks(rest[1:], "parse", kw), self.where(kw))
            case "fail_item":
                text = self.text(kw, rest[0])
                self.checks(rest[1:], "fail", kw)
                return FailTest(text, self.where(kw))
            case _:
                title = str(rest[0]).strip() if isinstance(rest[0], lark.Token) else ""
                turns = tuple(self.turn(t) for t in rest[1:] if isinstance(t, lark.Tree))
                if not turns:
                    self.error(kw, "a dialogue needs turns: lines 'SPEAKER: utterance'")
                return DialogueTest(title, turns, self.where(kw))

    def text(self, kw: lark.Token, tok: Any) -> str:
        text = str(tok).strip() if isinstance(tok, lark.Token) else ""
        if not text:
            self.error(kw, f"nothing after '{kw}': an utterance goes there")
        return text

    def turn(self, node: lark.Tree[lark.Token]) -> TurnTest:
        who, text, *checks = node.children
        assert isinstance(who, lark.Token)
        return TurnTest(str(who)[:-1], self.text(who, text), self.checks(checks, "turn", who),
                        self.where(who))

    def checks(self, nodes: list[Any], kind: str, owner: lark.Token) -> tuple[Check, ...]:
        out = []
        for node in nodes:
            key, value = node.children
            name = str(key)[:-1]
            if name not in CHECKS[kind]:
                allowed = ", ".join(k + ":" for k in CHECKS[kind]) or "no check"
                what = {"parse": "a parse: item", "fail": "a fail: item", "turn": "a turn"}[kind]
                self.error(key, f"'{name}:' is not a check of {what}", hint=f"{what} takes {allowed}")
                continue
            if any(c.key == name for c in out):
                self.error(key, f"'{name}:' given twice for the line {self.where(owner).line}")
                continue
            parsed = self.value(name, key, value)
            if parsed is not None:
                out.append(Check(name, parsed[0], self.where(key)))
        return tuple(out)

    def value(self, name: str, key: lark.Token, tok: Any) -> tuple[Any] | None:
        text = str(tok) if isinstance(tok, lark.Token) else ""
        if name == "acts":
            return (self.acts(text, tok, key),)
        if not text.strip():
            self.error(key, f"nothing after '{name}:'", column=(key.end_column or 1))
            return None
        if name in ("complete", "ok"):
            word = text.strip().lower()
            if word not in ("yes", "no"):
                self.error(tok, f"'{name}:' is yes or no, not {text.strip()!r}")
                return None
            return (word == "yes",)
        return self.record_type(text, tok)

    def record_type(self, text: str, tok: lark.Token) -> tuple[Type] | None:
        try:
            return (parse_ttr(text),)
        except TTRError as exc:
            line = (tok.line or 2) - 1 + (getattr(exc, "line", 1) or 1) - 1
            col = getattr(exc, "column", 1) or 1
            column = (tok.column or 1) + col - 1 if line == (tok.line or 2) - 1 else col
            message = getattr(exc, "message", str(exc))
            self.error(tok, f"bad record type: {message}", line=line, column=column,
                       hint=getattr(exc, "hint", None))
            return None

    def acts(self, text: str, tok: Any, key: lark.Token) -> tuple[SpeechAct, ...]:
        if text.strip().lower() in ("", "none"):
            return ()
        out = []
        start, depth = 0, 0
        for i, ch in enumerate(text + ","):
            depth += {"(": 1, ")": -1}.get(ch, 0)
            if ch == "," and depth == 0:
                part = text[start:i]
                if part.strip():
                    try:
                        out.append(SpeechAct.from_text(part))
                    except ValueError:
                        col = (tok.column or 1) + start + len(part) - len(part.lstrip())
                        self.error(tok, f"not a speech act: {part.strip()!r}", column=col,
                                   hint="an act is name or name(slot=value, ...)")
                start = i + 1
        if depth != 0:
            self.error(tok, f"unbalanced brackets in the acts {text.strip()!r}",
                       hint="an act is name or name(slot=value, ...)")
        return tuple(out)
