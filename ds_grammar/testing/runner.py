"""Running a grammar test file against a grammar folder.

- ``parse:`` items are parsed as ``dsttr parse`` does (one utterance from a fresh state,
  speaker ``usr``): every word must parse, then ``semantics:`` must be equivalent to the
  final record type up to relabelling (each a subtype of the other, labels renamed
  one-to-one: :func:`ttr.subtype.is_subtype` with ``relabel=True``), ``acts:`` must be
  the acts the grammar's rules infer (as a multiset) and ``complete:`` must say whether
  the tree is complete;
- ``fail:`` items must have a word that fails (an unknown word counts);
- a ``dialogue:`` is one :class:`~ds_grammar.dialogue.context.DialogueContext` between
  its speakers, its turns in order: each turn's words must all parse (``ok: no``: some
  must fail), ``agreed:`` is compared with the record type agreed after the turn,
  ``semantics:`` with the turn's semantics, ``acts:`` with the turn's acts.

A failed check is a :class:`Failure` with the place of its line and what went wrong: a
word that failed, or a record type's difference field by field
(:func:`~ds_grammar.testing.diff.field_diff`: missing, extra, different fields).

>>> from ds_grammar.testing.testfile import read_test_text
>>> report = run_tests(read_test_text('''
... parse: this is red .
...   semantics: [x==this : e|y==blue : e|p==color(y) : t|e==eq : es|head==e : es
...              |q==pres(e) : t|r==subj(e, x) : t|s==obj(e, y) : t]
... fail: this are red .
... ''', "t.txt"), DEFAULT_GRAMMAR)
>>> report.passed, len(report.failures)
(2, 1)
>>> print(report.failures[0])
t.txt:3:3: semantics: not the expected record type for 'this is red .'
    different  y==blue : e  (got x2==red : e)
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import attrs

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.dialogue.speech_acts import SpeechAct, acts_of_state
from ds_grammar.engine.compiled import Order
from ds_grammar.engine.parser import Parser as EngineParser
from ds_grammar.grammar.files import LEXICON_FILE
from ds_grammar.grammar.folder import Parser
from ds_grammar.grammar.syntax import Location
from ds_grammar.testing.diff import field_diff
from ds_grammar.testing.testfile import (
    Check,
    DialogueTest,
    FailTest,
    ParseTest,
    TestFile,
    TurnTest,
)
from ttr.errors import TTRError
from ttr.printing import to_dylan
from ttr.subtype import is_subtype
from ttr.types import RecordType, Type

__all__ = ["Failure", "Report", "equivalent", "grammar_of", "run_tests"]


@attrs.frozen
class Failure:
    """One check that did not hold: where its line is, what was checked, the details."""

    where: Location
    title: str
    details: tuple[str, ...] = ()

    def __str__(self) -> str:
        head = f"{self.where.file}:{self.where.line}:{self.where.column}: {self.title}"
        return "\n".join([head, *("    " + d for d in self.details)])


@attrs.frozen
class Report:
    """How a test file went: the number of checks that held and the failures."""

    passed: int
    failures: tuple[Failure, ...]

    @property
    def ok(self) -> bool:
        return not self.failures


def equivalent(a: Type, b: Type) -> bool:
    """Each a subtype of the other up to a one-to-one relabelling (record types), or
    plainly (other types); a relabelling search over its budget counts as not equivalent."""
    try:
        return is_subtype(a, b, relabel=True) and is_subtype(b, a, relabel=True)
    except TTRError:
        return False


def grammar_of(test_file: str | os.PathLike[str]) -> str:
    """The grammar folder a test file is for when none is named: the folder it is in,
    when that is a grammar folder (it has a ``lexicon.txt``), else ``lexicon/english``.

    >>> from ds_grammar import DEFAULT_GRAMMAR
    >>> grammar_of("/nowhere/tests.txt") == DEFAULT_GRAMMAR
    True
    """
    folder = os.path.dirname(os.path.abspath(os.fspath(test_file)))
    if os.path.isfile(os.path.join(folder, LEXICON_FILE)):
        return folder
    return DEFAULT_GRAMMAR


def run_tests(tests: TestFile, grammar: str | os.PathLike[str],
              order: Order = "oldest-first") -> Report:
    """Run every item of ``tests`` against the grammar folder ``grammar``, the parser
    searching in ``order`` (``"dylan"``: DyLan's order among the parses of a word)."""
    parser = Parser(grammar, order=order)
    passed = 0
    failures: list[Failure] = []
    for item in tests.items:
        match item:
            case ParseTest():
                found = _parse_test(item, parser)
            case FailTest():
                found = _fail_test(item, parser)
            case DialogueTest():
                found = _dialogue_test(item, grammar, order)
        failures += [f for f in found if f is not None]
        passed += sum(f is None for f in found)
    return Report(passed, tuple(failures))


# ------------------------------------------------------------------ items


def _failed_words(words: Sequence[str], oks: Sequence[bool]) -> list[str]:
    return [f"word {i} '{w}' does not parse" for i, (w, ok) in enumerate(zip(words, oks), 1)
            if not ok]


def _parse_test(item: ParseTest, parser: EngineParser) -> list[Failure | None]:
    result = parser.parse(item.text, unknown="fail")
    bad = _failed_words(result.tokens, [w.ok for w in result.words])
    if bad or not result.tokens:
        return [Failure(item.where, f"parse: {item.text!r} does not parse", tuple(bad))]
    out: list[Failure | None] = [None]
    what = repr(item.text)
    for check in item.checks:
        match check.key:
            case "semantics":
                out.append(_same_type(check, result.state.semantics(), what))
            case "acts":
                out.append(_same_acts(check, acts_of_state(result.state), what))
            case _:
                out.append(_same_truth(check, result.complete, what, "complete"))
    return out


def _fail_test(item: FailTest, parser: EngineParser) -> list[Failure | None]:
    result = parser.parse(item.text, unknown="fail")
    if result.tokens and result.ok:
        final = result.state.semantics()
        return [Failure(item.where, f"fail: {item.text!r} parses, every word",
                        (f"final: {final}",))]
    return [None]


def _dialogue_test(item: DialogueTest, grammar: str | os.PathLike[str], order: Order
                   ) -> list[Failure | None]:
    speakers = list(dict.fromkeys(t.speaker for t in item.turns))
    while len(speakers) < 2:
        speakers.append("L" if "L" not in speakers else "T")
    ctx = DialogueContext.new(grammar, participants=tuple(speakers), order=order)
    out: list[Failure | None] = []
    for turn in item.turns:
        ctx = ctx.turn(turn.speaker, turn.text)
        out += _turn_checks(turn, ctx)
    return out


def _turn_checks(turn: TurnTest, ctx: DialogueContext) -> list[Failure | None]:
    last = ctx.last
    assert last is not None
    what = f"{turn.speaker}: {turn.text!r}"
    expect_ok = next((c.value for c in turn.checks if c.key == "ok"), True)
    out: list[Failure | None] = []
    if last.ok != expect_ok:
        bad = _failed_words(last.tokens, last.word_ok)
        title = (f"{what} does not parse" if expect_ok
                 else f"ok: no, but every word of {what} parses")
        out.append(Failure(turn.where, title, tuple(bad)))
    else:
        out.append(None)
    for check in turn.checks:
        match check.key:
            case "agreed":
                out.append(_same_type(check, ctx.agreed(), what))
            case "semantics":
                out.append(_same_type(check, last.semantics, what))
            case "acts":
                out.append(_same_acts(check, last.acts, what))
            case _:
                pass
    return out


# ------------------------------------------------------------------ checks


def _same_type(check: Check, actual: Type, what: str) -> Failure | None:
    expected = check.value
    if equivalent(actual, expected):
        return None
    title = f"{check.key}: not the expected record type for {what}"
    if isinstance(expected, RecordType) and isinstance(actual, RecordType):
        details = field_diff(expected, actual).lines()
        if not details:
            details = [f"expected {to_dylan(expected)}", f"got      {to_dylan(actual)}"]
    else:
        details = [f"expected {expected}", f"got      {actual}"]
    return Failure(check.where, title, tuple(details))


def _same_acts(check: Check, actual: Sequence[SpeechAct], what: str) -> Failure | None:
    want = sorted(str(a) for a in check.value)
    got = sorted(str(a) for a in actual)
    if want == got:
        return None
    return Failure(check.where, f"acts: not the expected acts for {what}",
                   (f"expected {', '.join(want) or 'none'}", f"got      {', '.join(got) or 'none'}"))


def _same_truth(check: Check, actual: Any, what: str, name: str) -> Failure | None:
    if bool(actual) == check.value:
        return None
    said = "yes" if check.value else "no"
    return Failure(check.where, f"{name}: {said}, but {what} is "
                   f"{'' if actual else 'not '}{name}")
