r"""Reading a DyLan grammar folder into a :class:`~ds_grammar.syntax.Grammar`.

A folder holds ``lexicon.txt`` (``word template arg...``), ``lexical-actions.txt``
(templates ``name(PLACEHOLDER,...)`` followed by IF/THEN/ELSE lines), ``lexical-macros.txt``,
``computational-actions.txt`` and optionally ``speech-act-inference-grammar.txt``.

The files are read the way DyLan reads them, quirks included:

- comments: ``//`` to the end of the line, ``//* ... *//`` across lines (a line that is
  only comment is skipped and does not end a block; an empty line ends a block);
- a template is instantiated per lexicon line by plain text substitution of its
  placeholders, in order, and only as many as the line has arguments (fewer arguments than
  placeholders is allowed: the rest stay as literal text);
- a template whose name starts with ``*`` is an action without left adjustment (no
  computational actions before it); the lexicon names it without the ``*``;
- a lexical action is split into several IF/THEN/ELSE actions at every line that starts
  with ``IF``; a nested IF is written after ``THEN``/``ELSE`` and runs to its own ELSE
  branch's end (DyLan's ``findEndIndexOfEmbeddedITE``), so nothing follows a nested IF in
  the same branch;
- a macro without placeholders is called by its whole head (``event_restrictor(past)``),
  one with placeholders (``v_tran_content(PRED)``) by name with arguments substituted;
- computational action names may carry the ``*`` (non-optional) and ``+`` (exhaustive)
  prefixes.

- repeated ``ELSE`` (or ``THEN``) lines of one IF add to its ELSE (THEN) branch.

Where DyLan crashes or silently drops an entry it cannot build (more arguments than
placeholders, a macro call it cannot expand, an unknown label or action, a syntax error),
we report a :class:`~ds_grammar.errors.GrammarError` with ``file:line:col``, the line and
a caret. What DyLan leaves out on purpose is kept as a *warning* on ``Grammar.warnings``
(a lexicon line whose template is commented out or missing, a duplicate lexicon line,
problems in templates no lexicon line uses, an indented ``IF`` that DyLan splits off).
:func:`load_grammar` collects every error and raises them together
(:class:`~ds_grammar.errors.GrammarErrors`); :func:`read_grammar` returns them instead.
Every TTR formula is parsed once with ``ttr.parse`` (``check_formulas=False`` skips it).

>>> a = parse_actions("IF ?ty(e)\nTHEN put(ty(e))\n     delete(?ty(e))\nELSE abort")
>>> print(a[0])
IF      ?ty(e)
THEN    put(ty(e))
        delete(?ty(e))
ELSE    abort
>>> parse_label("¬<\\/1>Ex.x")
NegatedLabel(label=ModalLabel(modality=Modality(ops=(Op(up=False, path='1'),)), label=ExistentialLabel(variable='x', label=BoundVariable(name='x')), universal=False))
>>> parse_label("tyy(e)")
Traceback (most recent call last):
...
ds_grammar.errors.GrammarSyntaxError: <string>:1:1: unknown label 'tyy'
    tyy(e)
    ^
hint: labels are ty(..), fo(..), tn(..), +FEATURE, !, person/class/tense(..), Speaker(..), sa:ACT(..), complete, subsumes(..), ?L, ¬L, Ex.L, <M>L, (A & B), (A || B)
"""

from __future__ import annotations

import itertools
import re
import threading
from collections.abc import Iterator, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import attrs
import lark
from lark import Lark, Token, Transformer, v_args

from ds_grammar.errors import GrammarError, GrammarErrors, GrammarSyntaxError
from ds_grammar.modality import Modality
from ds_grammar.syntax import (
    Abort,
    Action,
    AddAxiom,
    AddresseeLabel,
    AssertionLabel,
    BasicDSType,
    BetaReduce,
    BottomLabel,
    BoundVariable,
    CompleteTreeLabel,
    ComputationalAction,
    Conjoin,
    Const,
    CopyContent,
    Delete,
    DoNothing,
    ExistentialLabel,
    FeatureLabel,
    FormulaEqualityLabel,
    FormulaLabel,
    FreshPut,
    FunctionDSType,
    Go,
    GoFirst,
    Grammar,
    GroundToRoot,
    IfThenElse,
    InferSpeechAct,
    Label,
    LabelConjunction,
    LabelDisjunction,
    LexicalAction,
    LexicalMacro,
    LexicalTemplate,
    LexiconEntry,
    Location,
    MacroCall,
    Make,
    Merge,
    MetaVariable,
    ModalLabel,
    NegatedLabel,
    PredicateLabel,
    PrevSpeakerLabel,
    Put,
    Requirement,
    SpeakerLabel,
    SpeechActLabel,
    SubsumesLabel,
    SubtypeLabel,
    TreeNodeLabel,
    TTRFormula,
    TTRPut,
    TypeLabel,
    Unreduce,
    walk_actions,
    walk_labels,
)

__all__ = [
    "BASIC_DS_TYPES",
    "COMPUTATIONAL_ACTIONS_FILE",
    "GRAMMAR_FILES",
    "LEXICAL_ACTIONS_FILE",
    "LEXICAL_MACROS_FILE",
    "LEXICON_FILE",
    "SPEECH_ACT_FILE",
    "load_grammar",
    "load_grammar_texts",
    "parse_action",
    "parse_actions",
    "parse_label",
    "read_grammar",
    "read_grammar_texts",
]

LEXICON_FILE = "lexicon.txt"
LEXICAL_ACTIONS_FILE = "lexical-actions.txt"
LEXICAL_MACROS_FILE = "lexical-macros.txt"
COMPUTATIONAL_ACTIONS_FILE = "computational-actions.txt"
SPEECH_ACT_FILE = "speech-act-inference-grammar.txt"
GRAMMAR_FILES = (LEXICON_FILE, LEXICAL_ACTIONS_FILE, LEXICAL_MACROS_FILE,
                 COMPUTATIONAL_ACTIONS_FILE, SPEECH_ACT_FILE)

#: DS basic types DyLan knows (``cnev``: event-restrictor nominals of the 2017 grammars).
BASIC_DS_TYPES = frozenset({"e", "t", "es", "cn", "cnev"})

_LABEL_HINT = (
    "labels are ty(..), fo(..), tn(..), +FEATURE, !, person/class/tense(..), Speaker(..), "
    "sa:ACT(..), complete, subsumes(..), ?L, ¬L, Ex.L, <M>L, (A & B), (A || B)"
)
_ACTION_HINT = (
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
        text = resources.files("ds_grammar").joinpath("grammar_files.lark").read_text("utf-8")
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


@attrs.frozen
class _Span:
    """Where a formula sits in the parsed text (0-based, end exclusive)."""

    start: int
    end: int


@attrs.frozen
class _MacroRef:
    """A macro call as parsed, before expansion (never leaves this module)."""

    name: str
    args: str | None
    text: str


@v_args(inline=True)
class _Build(Transformer[Token, Any]):
    """Parse tree of one line -> syntax values (one small method per rule)."""

    def __init__(self, text: str, where: Location) -> None:
        super().__init__()
        self.text = text
        self.where = where
        self.placed = False

    # labels
    def negated(self, _neg: Token, label: Label) -> Label:
        return NegatedLabel(label)

    def requirement(self, label: Label) -> Label:
        return Requirement(label)

    def existential(self, tok: Token, label: Label) -> Label:
        return ExistentialLabel(str(tok)[1], label)

    def modal(self, modality: Modality, label: Label) -> Label:
        return ModalLabel(modality, label)

    def modal_var(self, var: Token, label: Label) -> Label:
        return ModalLabel(MetaVariable(str(var)), label)

    def modal_universal(self, modality: Modality, label: Label) -> Label:
        return ModalLabel(modality, label, universal=True)

    def conjunction(self, *labels: Label) -> Label:
        return LabelConjunction(tuple(labels))

    def disjunction(self, *labels: Label) -> Label:
        return LabelDisjunction(tuple(labels))

    def type_label(self, _ty: Token, t: Any) -> Label:
        return TypeLabel(t)

    def formula_label(self, _fo: Token, f: _Span) -> Label:
        return FormulaLabel(self._formula(f))

    def tree_node_label(self, _tn: Token, a: Any) -> Label:
        return TreeNodeLabel(a)

    def feature_label(self, name: Token) -> Label:
        return FeatureLabel(str(name))

    def bottom_label(self) -> Label:
        return BottomLabel()

    def predicate_label(self, functor: Token, arg: Token) -> Label:
        f = str(functor)
        name = f[0].upper() + f[1:]
        return PredicateLabel(name, _argument(str(arg)))  # type: ignore[arg-type]

    def participant_label(self, who: Token, span: _Span) -> Label:
        f = self._formula(span)
        match str(who):
            case "Speaker":
                return SpeakerLabel(f)
            case "PrevSpeaker":
                return PrevSpeakerLabel(f)
            case "Addressee":
                return AddresseeLabel(f)
            case _:
                return AssertionLabel(f)

    def speech_act_label(self, name: Token, *args: Any) -> Label:
        return SpeechActLabel(str(name), tuple(a for a in args if a is not None))

    def sa_value(self, value: Token) -> Any:
        return (None, _argument(str(value)))

    def sa_slot(self, slot: Token, value: Token) -> Any:
        return (str(slot), _argument(str(value)))

    def complete_label(self) -> Label:
        return CompleteTreeLabel()

    def subsumes_label(self, target: Any) -> Label:
        return SubsumesLabel(target)

    def equality_label(self, a: Token, b: Token) -> Label:
        return FormulaEqualityLabel(MetaVariable(str(a)), MetaVariable(str(b)))

    def subtype_label(self, a: Token, f: _Span) -> Label:
        return SubtypeLabel(MetaVariable(str(a)), self._formula(f))

    def meta_label(self, a: Token) -> Label:
        return MetaVariable(str(a))

    def bound_label(self, a: Token) -> Label:
        return BoundVariable(str(a))

    # DS types
    def function_type(self, a: Any, b: Any) -> Any:
        return FunctionDSType(a, b)

    def basic_type(self, tok: Token) -> Any:
        name = str(tok)
        if re.fullmatch(r"[x-z]", name):
            return BoundVariable(name)
        if name not in BASIC_DS_TYPES:
            raise _LineProblem(
                f"unknown DS type '{name}'",
                tok.column or 1,
                hint="DS basic types are " + ", ".join(sorted(BASIC_DS_TYPES)),
            )
        return BasicDSType(name)

    def type_var(self, tok: Token) -> Any:
        return MetaVariable(str(tok))

    def address_const(self, tok: Token) -> Any:
        return str(tok)

    def address_var(self, tok: Token) -> Any:
        return MetaVariable(str(tok))

    def address_bound(self, tok: Token) -> Any:
        return BoundVariable(str(tok))

    def formula(self, *parts: Any) -> _Span:
        spans: list[tuple[int, int]] = [
            (p.start_pos or 0, p.end_pos or 0) if isinstance(p, Token) else (p.start, p.end)
            for p in parts
            if p is not None
        ]
        return _Span(min(a for a, _ in spans), max(b for _, b in spans))

    def _formula(self, span: _Span) -> Any:
        text = self.text[span.start : span.end]
        if re.fullmatch(r"[A-Z]", text):
            return MetaVariable(text)
        if re.fullmatch(r"[x-z]", text):
            return BoundVariable(text)
        w = self.where
        self.placed = True
        return TTRFormula(
            text,
            location=Location(w.file, w.line, w.column + span.start, w.text),
        )

    # modalities
    def modality_ops(self, *ops: Token) -> Modality:
        return Modality.parse("".join(str(o) for o in ops))

    def modality_var(self, tok: Token) -> MetaVariable:
        return MetaVariable(str(tok))

    # actions
    def make(self, m: Modality) -> Action:
        return Make(m)

    def go(self, m: Any) -> Action:
        return Go(m)

    def gofirst(self, label: Label) -> Action:
        return GoFirst(label)

    def put(self, label: Label) -> Action:
        return Put(label)

    def delete(self, label: Label) -> Action:
        return Delete(label)

    def freshput(self, label: Label) -> Action:
        return FreshPut(label)

    def ttrput(self, f: _Span) -> Action:
        return TTRPut(self._formula(f))

    def conjoin(self, f: _Span) -> Action:
        return Conjoin(self._formula(f))

    def merge(self, m: Any) -> Action:
        return Merge(m)

    def copy_content(self, m: Any) -> Action:
        return CopyContent(m)

    def abort(self) -> Action:
        return Abort()

    def do_nothing(self) -> Action:
        return DoNothing()

    def beta_reduce(self) -> Action:
        return BetaReduce()

    def addaxiom(self) -> Action:
        return AddAxiom()

    def unreduce(self) -> Action:
        return Unreduce()

    def ground(self) -> Action:
        return GroundToRoot()

    def infer_sa(self) -> Action:
        return InferSpeechAct()

    def macro_call(self, name: Token, args: Token | None) -> Any:
        return _MacroRef(str(name), None if args is None else str(args), self.text.strip())

    def macro_call_bare(self, name: Token) -> Any:
        return _MacroRef(str(name), None, self.text.strip())


def _argument(a: str) -> Any:
    """A predicate argument: metavariable ``V``..``Z``, bound ``x``..``z``, else a constant."""
    if re.fullmatch(r"[V-Z]", a):
        return MetaVariable(a)
    if re.fullmatch(r"[x-z]", a):
        return BoundVariable(a)
    return Const(a)


class _LineProblem(Exception):
    """A problem found while building one line (column relative to the parsed text)."""

    def __init__(self, message: str, column: int, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.column = column
        self.hint = hint


_BUILD = _Build("", Location("<string>", 1))

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")
_LABEL_WORDS = frozenset(
    ["ty", "Ty", "fo", "Fo", "tn", "Tn", "person", "Person", "class", "Class", "tense", "Tense", "accept", "Accept", "Speaker", "PrevSpeaker", "Addressee", "Assert", "complete", "subsumes", "sa"]
)
_ACTION_WORDS = frozenset(
    ["make", "go", "gofirst", "put", "delete", "freshput", "ttrput", "conjoin", "merge", "copy_content", "abort", "do_nothing", "beta-reduce", "addaxiom", "unreduce", "ground", "infer-sa"]
)
_KNOWN_WORDS = _LABEL_WORDS | _ACTION_WORDS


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
            _LABEL_HINT if start == "label" else _ACTION_HINT
        )
    begin = col - 1
    while begin > 0 and (text[begin - 1].isalnum() or text[begin - 1] in "_-"):
        begin -= 1
    m = _IDENT.match(text, begin)
    if m and m.end() >= col - 1 and m.group(0) not in _KNOWN_WORDS:
        word = m.group(0)
        prefix = text[begin : col - 1]
        if prefix in _LABEL_WORDS or (not prefix and expected & _LABEL_STARTS):
            return f"unknown label '{word}'", begin + 1, _LABEL_HINT
        if prefix in _ACTION_WORDS or (not prefix and expected & _ACTION_STARTS):
            return f"unknown action '{word}'", begin + 1, _ACTION_HINT
    if start == "action":
        m = _IDENT.match(text)
        if m and m.group(0) not in _KNOWN_WORDS and text[m.end() : m.end() + 1] == "(":
            return f"unknown action '{m.group(0)}'", 1, (
                _ACTION_HINT + " (macro arguments cannot contain brackets)"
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


_LINE_CACHE: dict[tuple[Any, ...], Any] = {}
_LINE_CACHE_SIZE = 50_000


def _parse_text(text: str, start: str, where: Location) -> Any:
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
        _remember((start, text), hit)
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
        _remember(key, value)
    return value


def _remember(key: tuple[Any, ...], value: Any) -> None:
    if len(_LINE_CACHE) >= _LINE_CACHE_SIZE:
        _LINE_CACHE.clear()
    _LINE_CACHE[key] = value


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
        except _LineProblem as problem:
            message, col, hint = problem.message, problem.column, problem.hint or ""
        except lark.exceptions.VisitError as exc:
            inner = exc.orig_exc
            if not isinstance(inner, _LineProblem):
                raise
            message, col, hint = inner.message, inner.column, inner.hint or ""
    raise _Failure(message, col, hint)


def _parses(start: str, text: str) -> bool:
    try:
        _parse_text(text, start, Location("<string>", 1, 1, text))
    except GrammarError:
        return False
    return True


def parse_label(text: str) -> Label:
    """One label in DyLan notation (``?ty(e)``, ``<\\/0>Ex.x``, ``(ty(t) || ty(e>t))``)."""
    return _parse_text(text, "label", Location("<string>", 1, 1, text))  # type: ignore[no-any-return]


def parse_action(text: str) -> Action:
    """One atomic action (``put(ty(e))``, ``go(/\\1)``); macro calls are not allowed."""
    value = _parse_text(text, "action", Location("<string>", 1, 1, text))
    if isinstance(value, _MacroRef):
        raise GrammarError(
            f"unknown action '{value.name}'", file="<string>", line=1, column=1, text=text,
            hint=_ACTION_HINT,
        )
    return value  # type: ignore[no-any-return]


def parse_actions(text: str, file: str = "<string>") -> tuple[Action, ...]:
    """An action text (one or more IF/THEN/ELSE blocks, as in a lexical action body).

    No macros are known here; a macro call is an error.
    """
    reader = _Reader(Path("."), file_prefix="")
    lines = [
        _Line(i, len(raw) - len(raw.lstrip()) + 1, raw.strip(), raw)
        for i, raw in enumerate(text.splitlines(), start=1)
        if raw.strip()
    ]
    actions = reader.lexical_body(lines, file, None)
    if reader.errors:
        if len(reader.errors) == 1:
            raise reader.errors[0]
        raise GrammarErrors(reader.errors)
    return actions


# --------------------------------------------------------------------------- file reading


@attrs.frozen
class _Line:
    """One non-comment line: number, 1-based column of ``text`` in ``raw``, text, raw line."""

    number: int
    column: int
    text: str
    raw: str

    def at(self, file: str, offset: int = 0) -> Location:
        return Location(file, self.number, self.column + offset, self.raw)

    def with_text(self, text: str, offset: int) -> _Line:
        return _Line(self.number, self.column + offset, text, self.raw)


_BEGIN, _END, _LINE = "//*", "*//", "//"
_INLINE_BLOCK = re.compile(re.escape(_BEGIN) + ".*?" + re.escape(_END))


def _blank(s: str) -> str:
    return " " * len(s)


def _read_lines(
    content: str, file: str, errors: list[GrammarError], comments: list[str] | None = None
) -> list[_Line | None]:
    """DyLan's line reading: None for an empty line (ends a block), comment lines dropped.

    Comment text is blanked with spaces (columns stay right); the text is stripped. The
    comment text itself is appended to ``comments`` when given.
    """
    keep = comments if comments is not None else []
    out: list[_Line | None] = []
    content = content.removeprefix("\ufeff")
    commented = False
    opened_at: tuple[int, int, str] | None = None
    for number, raw in enumerate(content.splitlines(), start=1):
        raw = raw.rstrip("\r")
        if not raw.strip():
            if not commented:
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
        out.append(_Line(number, col, line.strip(), raw))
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


def _blocks(lines: list[_Line | None]) -> Iterator[list[_Line]]:
    """Blocks of lines separated by empty lines (DyLan: an empty line ends an entry)."""
    block: list[_Line] = []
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
_TEMPLATE_HEAD = re.compile(r"(.+?)\((.+)\)")


def _keyword(text: str) -> tuple[str | None, str, int]:
    """Leading IF/THEN/ELSE keyword, the rest, and the rest's offset in ``text``."""
    m = _KEYWORD.match(text)
    if not m:
        return None, text, 0
    return m.group(1), text[m.end() :], m.end()


def _starts_if(text: str) -> bool:
    return _keyword(text)[0] == "IF"


def _has_else(text: str) -> bool:
    return _keyword(text)[0] == "ELSE"


def _has_if(text: str) -> bool:
    kw, rest, _ = _keyword(text)
    return kw == "IF" or (kw is not None and _keyword(rest)[0] == "IF")


class _Reader:
    """State while reading one folder: macros, a parse cache, and every problem found.

    With ``texts`` the files are read from that mapping (file name -> text) instead of
    ``folder``, and problems are reported under the file names as given.
    """

    def __init__(self, folder: Path, file_prefix: str | None = None,
                 texts: Mapping[str, str] | None = None) -> None:
        self.folder = folder
        self.texts = texts
        self.errors: list[GrammarError] = []
        self._seen: set[tuple[str, int, int, str]] = set()
        self.macros: dict[str, LexicalMacro] = {}
        self._cache: dict[tuple[str, str], Any] = {}
        self._expanding: list[str] = []
        self.prefix = file_prefix
        self.disabled: set[str] = set()
        self.called: set[str] = set()
        self._split_warned: set[tuple[str, int]] = set()
        self.lenient = False
        self.warnings: list[GrammarError] = []

    def file(self, name: str) -> str:
        return str(self.folder / name) if self.prefix is None else name

    def exists(self, name: str) -> bool:
        return name in self.texts if self.texts is not None else (self.folder / name).exists()

    def lines(self, name: str, comments: list[str] | None = None) -> list[_Line | None]:
        """The lines of grammar file ``name`` (:func:`_read_lines`)."""
        if self.texts is not None:
            content = self.texts[name]
        else:
            try:
                content = (self.folder / name).read_text(encoding="utf-8-sig")
            except UnicodeDecodeError as exc:
                self.errors.append(
                    GrammarError(f"not UTF-8 text: {exc.reason}", file=self.file(name))
                )
                return []
        return _read_lines(content, self.file(name), self.errors, comments)

    def problem(self, err: GrammarError) -> None:
        key = (err.file, err.line, err.column, err.message)
        if key not in self._seen:
            self._seen.add(key)
            self.errors.append(err)

    def warn(self, message: str, ln: _Line, file: str, offset: int = 0,
             note: str | None = None) -> None:
        self.warnings.append(
            GrammarError(
                message, file=file, line=ln.number, column=ln.column + offset, text=ln.raw,
                note=note, severity="warning",
            )
        )

    def error(
        self, message: str, ln: _Line, file: str, offset: int = 0, hint: str | None = None,
        note: str | None = None,
    ) -> None:
        self.problem(
            GrammarError(
                message, file=file, line=ln.number, column=ln.column + offset, text=ln.raw,
                hint=hint, note=note,
            )
        )

    # ---- one line

    def parse(self, start: str, ln: _Line, file: str, note: str | None) -> Any:
        key = (start, ln.text)
        if key in self._cache:
            return self._cache[key]
        try:
            value = _parse_text(ln.text, start, ln.at(file))
        except GrammarError as err:
            if note:
                err = GrammarSyntaxError(
                    err.message, file=err.file, line=err.line, column=err.column,
                    text=err.text, hint=err.hint, note=note,
                )
            self.problem(err)
            value = None
        self._cache[key] = value
        return value

    def action(self, ln: _Line, file: str, note: str | None) -> Action | None:
        value = self.parse("action", ln, file, note)
        if isinstance(value, _MacroRef):
            return self.expand(value, ln, file, note)
        return value  # type: ignore[no-any-return]

    def label(self, ln: _Line, file: str, note: str | None) -> Label | None:
        return self.parse("label", ln, file, note)  # type: ignore[no-any-return]

    # ---- macros

    def expand(self, ref: _MacroRef, ln: _Line, file: str, note: str | None) -> Action | None:
        text = ln.text.strip()
        if self.lenient and (
            text in self.macros
            or ref.name in self.macros
            or any(k.startswith(ref.name + "(") for k in self.macros)
        ):
            # an unused template: placeholders are not filled, so only the name is checked
            return MacroCall(ref.name, (), (), location=ln.at(file))
        macro = self.macros.get(text)
        args: tuple[str, ...] = ()
        if macro is None or macro.parameters:
            macro = self.macros.get(ref.name)
            if macro is None or not macro.parameters:
                self.error(
                    f"unknown action or macro '{text}'", ln, file,
                    hint=_ACTION_HINT, note=note,
                )
                return None
            args = tuple((ref.args or "").split(","))
            if ref.args is None or len(args) < len(macro.parameters):
                self.error(
                    f"macro '{macro.name}' takes {len(macro.parameters)} argument(s) "
                    f"({','.join(macro.parameters)}), given {0 if ref.args is None else len(args)}",
                    ln, file, note=note,
                )
                return None
            if len(args) > len(macro.parameters):
                self.error(
                    f"macro '{macro.name}' takes {len(macro.parameters)} argument(s) "
                    f"({','.join(macro.parameters)}), given {len(args)}",
                    ln, file, note=note,
                )
                return None
        if macro.name in self._expanding:
            self.error(f"macro '{macro.name}' calls itself", ln, file, note=note)
            return None
        self._expanding.append(macro.name)
        self.called.add(macro.name)
        try:
            mfile = self.file(LEXICAL_MACROS_FILE)
            where = f"in macro '{macro.name}' called at {file}:{ln.number}"
            body: list[Action] = []
            ok = True
            for mln in _instantiate(macro.lines, macro.parameters, args):
                if _keyword(mln.text)[0] is not None:
                    self.error(
                        "IF/THEN/ELSE cannot be used in a macro (each macro line is one action)",
                        mln, mfile, note=where,
                    )
                    ok = False
                    continue
                a = self.action(mln, mfile, where)
                if a is None:
                    ok = False
                else:
                    body.append(a)
        finally:
            self._expanding.pop()
        if not ok:
            return None
        return MacroCall(
            macro.name if macro.parameters else macro.name.split("(")[0],
            args if macro.parameters else _call_args(macro.name),
            tuple(body),
            location=ln.at(file),
        )

    def read_macros(self) -> tuple[LexicalMacro, ...]:
        if not self.exists(LEXICAL_MACROS_FILE):
            return ()
        file = self.file(LEXICAL_MACROS_FILE)
        out: list[LexicalMacro] = []
        for block in _blocks(self.lines(LEXICAL_MACROS_FILE)):
            head, body = block[0], block[1:]
            m = re.fullmatch(r"([^()]+?)(\((.*)\))?", head.text)
            if not m:
                self.error(f"bad macro head '{head.text}'", head, file,
                           hint="a macro starts with name or name(PARAM,...)")
                continue
            params: tuple[str, ...] = ()
            if m.group(3):
                parts = m.group(3).split(",")
                metas = [p for p in parts if re.fullmatch(r"[A-Z]+", p)]
                if metas and len(metas) != len(parts):
                    self.error(
                        "cannot mix placeholders and values in a macro head", head, file,
                        hint="DyLan allows name(A,B) (placeholders) or name(value) (a fixed call)",
                    )
                    continue
                if metas:
                    params = tuple(parts)
            name = m.group(1).strip() if params else head.text.strip()
            if not body:
                self.error(f"macro '{name}' has no body", head, file)
                continue
            if name in self.macros:
                self.error(f"macro '{name}' is defined twice", head, file,
                           note=f"first defined at {self.macros[name].location}")
                continue
            lines = tuple((ln.at(file), ln.text) for ln in body)
            macro = LexicalMacro(name, params, lines, location=head.at(file))
            self.macros[name] = macro
            out.append(macro)
        return tuple(out)

    # ---- IF/THEN/ELSE structure (DyLan's line algorithm)

    def ite(self, lines: list[_Line], file: str, note: str | None) -> IfThenElse | None:
        conds: list[Label] = []
        then: list[Action] = []
        orelse: list[Action] = []
        mode = "IF"
        ok = True
        i = 0
        first = lines[0]
        while i < len(lines):
            ln = lines[i]
            kw, rest, off = _keyword(ln.text)
            if kw == "THEN":
                if mode == "IF":
                    mode = "THEN"
                elif mode == "ELSE":
                    self.error("THEN after ELSE", ln, file, note=note,
                               hint="a nested IF goes after THEN or ELSE on the same line")
                    ok = False
            elif kw == "ELSE":
                if mode == "THEN":
                    mode = "ELSE"
                elif mode == "IF":
                    self.error("ELSE before THEN", ln, file, note=note)
                    ok = False
            elif kw == "IF" and mode == "IF" and i > 0:
                self.error("IF inside the conditions of an IF", ln, file, note=note)
                ok = False
            body_text, body_off = (ln.text, 0) if kw == "IF" else (rest, off)
            if kw is not None and not body_text.strip():
                self.error(f"nothing after {kw}", ln, file, offset=len(ln.text), note=note,
                           hint=f"write the first {'condition' if kw == 'IF' else 'action'} "
                           f"on the {kw} line")
                ok = False
                i += 1
                continue
            if mode == "IF":
                if kw == "IF":
                    body_text, body_off = rest, off
                cond = ln.with_text(body_text, body_off)
                try:
                    label = _parse_text(cond.text, "label", cond.at(file))
                except GrammarError:
                    label = None
                    if _parses("action", cond.text):
                        self.error(
                            f"action '{cond.text}' among the conditions of an IF", cond, file,
                            note=note, hint="THEN goes before the first action",
                        )
                    else:
                        self.label(cond, file, note)  # records the error (with the note)
                if label is None:
                    ok = False
                else:
                    conds.append(label)
                i += 1
                continue
            target = then if mode == "THEN" else orelse
            if _starts_if(body_text):
                j = _end_of_nested(lines, i)
                sub = [ln.with_text(body_text, body_off)] + lines[i + 1 : j]
                nested = self.ite(sub, file, note)
                if nested is None:
                    ok = False
                else:
                    target.append(nested)
                i = j
                continue
            a = self.action(ln.with_text(body_text, body_off), file, note)
            if a is None:
                ok = False
            else:
                target.append(a)
            i += 1
        if mode == "IF":
            self.error("IF without THEN", first, file, note=note)
            return None
        if not ok:
            return None
        return IfThenElse(tuple(conds), tuple(then), tuple(orelse), location=first.at(file))

    def lexical_body(
        self, lines: list[_Line], file: str, note: str | None
    ) -> tuple[Action, ...]:
        """A lexical action: one IF/THEN/ELSE per line starting with IF (DyLan)."""
        if not lines:
            return ()
        starts = [i for i, ln in enumerate(lines) if _starts_if(ln.text)]
        if not starts or starts[0] != 0:
            self.error("a lexical action must start with IF", lines[0], file, note=note)
            return ()
        for i in starts[1:]:
            ln = lines[i]
            if ln.column > lines[0].column and (file, ln.number) not in self._split_warned:
                self._split_warned.add((file, ln.number))
                elses = [x for x in lines[i + 1 :] if _has_else(x.text)]
                self.warn(
                    "this indented IF starts a new top-level IF/THEN/ELSE: DyLan splits a "
                    "lexical action at every line that starts with IF"
                    + (f", so the ELSE at line {elses[-1].number} belongs to it" if elses else ""),
                    ln, file,
                    note="to nest it, write it after THEN or ELSE on the same line",
                )
        out: list[Action] = []
        bounds = starts + [len(lines)]
        for a, b in itertools.pairwise(bounds):
            ite = self.ite(lines[a:b], file, note)
            if ite is not None:
                out.append(ite)
        return tuple(out)

    def computational_body(
        self, lines: list[_Line], file: str, note: str | None
    ) -> tuple[Action, ...]:
        """A computational action: one atomic action, or one IF/THEN/ELSE over all lines."""
        if len(lines) == 1 and not _starts_if(lines[0].text):
            a = self.action(lines[0], file, note)
            return () if a is None else (a,)
        if not _starts_if(lines[0].text):
            self.error("a computational action must start with IF", lines[0], file, note=note)
            return ()
        ite = self.ite(lines, file, note)
        return () if ite is None else (ite,)

    # ---- files

    def read_templates(self) -> dict[str, LexicalTemplate]:
        file = self.file(LEXICAL_ACTIONS_FILE)
        out: dict[str, LexicalTemplate] = {}
        if not self.exists(LEXICAL_ACTIONS_FILE):
            self.problem(GrammarError(f"missing file {LEXICAL_ACTIONS_FILE}", file=file))
            return out
        comments: list[str] = []
        lines = self.lines(LEXICAL_ACTIONS_FILE, comments)
        for c in comments:
            m = re.match(r"[\s/*]*([A-Za-z_][\w\-]*)\(", c)
            if m:
                self.disabled.add(m.group(1))
        for block in _blocks(lines):
            head, body = block[0], block[1:]
            m = _TEMPLATE_HEAD.fullmatch(head.text.rstrip())
            if not m:
                self.error(f"bad lexical action head '{head.text}'", head, file,
                           hint="a lexical action starts with name(PLACEHOLDER,...)")
                continue
            name = m.group(1)
            star = name.startswith("*")
            if star:
                name = name[1:]
            params = tuple(m.group(2).split(","))
            if not body:
                self.error(f"lexical action '{name}' has no body", head, file)
                continue
            if name in out:
                self.error(f"lexical action '{name}' is defined twice", head, file,
                           note=f"first defined at {out[name].location}")
                continue
            out[name] = LexicalTemplate(
                name,
                params,
                tuple((ln.at(file), ln.text) for ln in body),
                left_adjustment=not star,
                location=head.at(file),
            )
        return out

    def read_lexicon(
        self, templates: dict[str, LexicalTemplate]
    ) -> tuple[tuple[LexiconEntry, ...], tuple[LexicalAction, ...]]:
        file = self.file(LEXICON_FILE)
        entries: list[LexiconEntry] = []
        actions: list[LexicalAction] = []
        if not self.exists(LEXICON_FILE):
            self.problem(GrammarError(f"missing file {LEXICON_FILE}", file=file))
            return (), ()
        afile = self.file(LEXICAL_ACTIONS_FILE)
        seen: dict[tuple[str, str, tuple[str, ...]], LexiconEntry] = {}
        for ln in self.lines(LEXICON_FILE):
            if ln is None:
                continue
            fields = ln.text.split()
            if len(fields) < 2:
                self.error("a lexicon line is 'word action-name argument...'", ln, file,
                           offset=len(ln.text))
                continue
            word, template_name, args = fields[0], fields[1], tuple(fields[2:])
            tcol = ln.text.index(template_name, len(word))
            entry = LexiconEntry(word, template_name, args, location=ln.at(file))
            template = templates.get(template_name)
            if template is None and template_name in self.disabled:
                self.warn(
                    f"'{word}' left out: lexical action '{template_name}' is commented out "
                    f"in {LEXICAL_ACTIONS_FILE}", ln, file, offset=tcol,
                )
                continue
            if template is None:
                close = [n for n in templates if n.lower() == template_name.lower()]
                self.warn(
                    f"'{word}' left out: no lexical action '{template_name}' in "
                    f"{LEXICAL_ACTIONS_FILE} (DyLan skips such lines)", ln, file, offset=tcol,
                    note=f"did you mean '{close[0]}'?" if close else None,
                )
                continue
            if len(args) > len(template.parameters):
                self.error(
                    f"'{template_name}' takes {len(template.parameters)} argument(s) "
                    f"({','.join(template.parameters)}), given {len(args)}",
                    ln, file, offset=tcol,
                )
                continue
            key = (word, template_name, args)
            if key in seen:
                self.warn(f"duplicate lexicon line for '{word}' (read once)", ln, file,
                          note=f"first at {seen[key].location}")
                continue
            seen[key] = entry
            entries.append(entry)
            note = f"instantiated for '{word}' ({file}:{ln.number})"
            body_lines = _instantiate(template.lines, template.parameters, args)
            n_errors = len(self.errors)
            body = self.lexical_body(body_lines, afile, note)
            if len(self.errors) > n_errors or not body:
                continue
            actions.append(
                LexicalAction(
                    word, template_name, args, body,
                    left_adjustment=template.left_adjustment,
                    location=template.location, entry_location=ln.at(file),
                )
            )
        return tuple(entries), tuple(actions)

    def check_unused(
        self, templates: dict[str, LexicalTemplate], entries: tuple[LexiconEntry, ...]
    ) -> None:
        """Parse templates no lexicon line uses, and macros nothing calls, as written.

        DyLan only reads them when used; we check them anyway so that no error hides in
        an unused entry (placeholders stay literal, as with a lexicon line giving no
        arguments).
        """
        used = {e.template for e in entries}
        afile = self.file(LEXICAL_ACTIONS_FILE)
        kept, self.errors = self.errors, []
        self.lenient = True
        try:
            for name, template in templates.items():
                if name not in used:
                    note = f"in '{name}', which no lexicon line uses (DyLan never reads it)"
                    self.lexical_body(_instantiate(template.lines, (), ()), afile, note)
        finally:
            self.lenient = False
            for err in self.errors:
                err.severity = "warning"
                err.args = (err._render(),)
                self.warnings.append(err)
            self.errors = kept
        mfile = self.file(LEXICAL_MACROS_FILE)
        for macro in self.macros.values():
            if macro.name in self.called:
                continue
            note = f"in macro '{macro.name}', which nothing calls"
            for mln in _instantiate(macro.lines, (), ()):
                if _keyword(mln.text)[0] is not None:
                    self.error(
                        "IF/THEN/ELSE cannot be used in a macro (each macro line is one action)",
                        mln, mfile, note=note,
                    )
                    continue
                self.action(mln, mfile, note)

    def read_computational(self, name: str, required: bool) -> tuple[ComputationalAction, ...]:
        file = self.file(name)
        if not self.exists(name):
            if required:
                self.problem(GrammarError(f"missing file {name}", file=file))
            return ()
        out: list[ComputationalAction] = []
        names: dict[str, ComputationalAction] = {}
        for block in _blocks(self.lines(name)):
            head, body = block[0], block[1:]
            text = head.text
            optional = not text.startswith("*")
            text = text if optional else text[1:]
            exhaustive = text.startswith("+")
            text = text[1:] if exhaustive else text
            if not re.fullmatch(r"[A-Za-z0-9_\-*]+", text):
                self.error(f"bad computational action name '{head.text}'", head, file,
                           hint="a computational action starts with its name, optionally "
                           "prefixed by * (non-optional) and/or + (exhaustive)")
                continue
            if not body:
                self.error(f"computational action '{text}' has no body", head, file)
                continue
            if text in names:
                self.error(f"computational action '{text}' is defined twice", head, file,
                           note=f"first defined at {names[text].location}")
                continue
            n_errors = len(self.errors)
            actions = self.computational_body(body, file, None)
            if len(self.errors) > n_errors or not actions:
                continue
            ca = ComputationalAction(text, actions, optional, exhaustive, location=head.at(file))
            names[text] = ca
            out.append(ca)
        return tuple(out)


def _end_of_nested(lines: list[_Line], i: int) -> int:
    """Index after the nested IF starting at line ``i`` (DyLan's ELSE/IF counting)."""
    level = 1
    j = i + 1
    while j < len(lines):
        text = lines[j].text
        if _has_else(text):
            level -= 1
        if level < 0:
            break
        if _has_if(text):
            level += 1
        j += 1
    return j


def _instantiate(
    lines: tuple[tuple[Location, str], ...], params: tuple[str, ...], args: tuple[str, ...]
) -> list[_Line]:
    """DyLan's placeholder substitution (in order, only for the arguments given) as lines."""
    pairs = [(p, a) for p, a in zip(params, args) if p]
    out = []
    for where, orig in lines:
        text = orig
        for p, a in pairs:
            text = text.replace(p, a)
        raw = where.text if text == orig else _resubstituted(where.text, orig, text)
        out.append(_Line(where.line, where.column, text, raw))
    return out


def _resubstituted(raw: str, orig: str, new: str) -> str:
    """The raw line with its content replaced by the substituted content (for carets)."""
    at = raw.find(orig)
    return raw if at < 0 else raw[:at] + new + raw[at + len(orig) :]


def _call_args(key: str) -> tuple[str, ...]:
    m = re.fullmatch(r"[^()]+\((.*)\)", key)
    return tuple(m.group(1).split(",")) if m else ()


def _check_formulas(grammar: Grammar, reader: _Reader) -> None:
    """Parse every TTR formula once with ``ttr.parse`` (when it exists)."""
    try:
        import ttr.parse  # noqa: F401
    except ImportError:
        return
    done: set[str] = set()

    def visit(actions: tuple[Action, ...]) -> None:
        for a in walk_actions(actions):
            for f in _formulas_of(a):
                if f.text in done:
                    continue
                done.add(f.text)
                try:
                    f.value()
                except GrammarError as err:
                    reader.problem(err)

    for la in grammar.lexical_actions:
        visit(la.body)
    for ca in grammar.computational_actions + grammar.speech_act_rules:
        visit(ca.body)


def _formulas_of(a: Action) -> Iterator[TTRFormula]:
    labels: list[Label] = []
    match a:
        case IfThenElse(conditions=conds):
            labels.extend(conds)
        case Put(label) | Delete(label) | FreshPut(label) | GoFirst(label):
            labels.append(label)
        case TTRPut(f) | Conjoin(f):
            if isinstance(f, TTRFormula):
                yield f
        case _:
            pass
    for label in labels:
        for sub in walk_labels(label):
            for f in _label_formulas(sub):
                if isinstance(f, TTRFormula):
                    yield f


def _label_formulas(label: Label) -> Iterator[Any]:
    match label:
        case FormulaLabel(f):
            yield f
        case SpeakerLabel(f) | PrevSpeakerLabel(f) | AddresseeLabel(f) | AssertionLabel(f):
            yield f
        case SubtypeLabel(left, right) | FormulaEqualityLabel(left, right):
            yield left
            yield right
        case _:
            pass


# --------------------------------------------------------------------------- entry points


def read_grammar(
    folder: str | Path, *, check_formulas: bool = True
) -> tuple[Grammar, list[GrammarError]]:
    """Read a grammar folder; return the grammar and every problem found (maybe none).

    Entries with problems are left out of the returned grammar; the list says which.
    """
    root = Path(folder)
    reader = _Reader(root)
    if not root.is_dir():
        err = GrammarError(f"not a grammar folder: {root}", file=str(root))
        return Grammar(root.name, (), ()), [err]
    return _read(reader, root.name, check_formulas)


def read_grammar_texts(
    texts: Mapping[str, str], name: str = "<texts>", *, check_formulas: bool = True
) -> tuple[Grammar, list[GrammarError]]:
    """Like :func:`read_grammar`, from the texts of the files (``{"lexicon.txt": ...}``).

    Problems are reported under the file names as given (``lexicon.txt:3:1``); a key that
    is not a grammar file name is an error.
    """
    reader = _Reader(Path("."), file_prefix="", texts=texts)
    for key in texts:
        if key not in GRAMMAR_FILES:
            reader.problem(GrammarError(
                f"not a grammar file name: {key!r} (expected one of {', '.join(GRAMMAR_FILES)})",
                file=key,
            ))
    return _read(reader, name, check_formulas)


def _read(reader: _Reader, name: str, check_formulas: bool) -> tuple[Grammar, list[GrammarError]]:
    macros = reader.read_macros()
    templates = reader.read_templates()
    entries, lexical = reader.read_lexicon(templates)
    reader.check_unused(templates, entries)
    computational = reader.read_computational(COMPUTATIONAL_ACTIONS_FILE, required=True)
    speech_acts = reader.read_computational(SPEECH_ACT_FILE, required=False)
    grammar = Grammar(
        name,
        lexical,
        computational,
        templates=tuple(templates.values()),
        macros=macros,
        entries=entries,
        speech_act_rules=speech_acts,
    )
    if check_formulas:
        _check_formulas(grammar, reader)
    grammar = attrs.evolve(grammar, warnings=tuple(reader.warnings))
    return grammar, reader.errors


def load_grammar(folder: str | Path, *, check_formulas: bool = True) -> Grammar:
    """Read a DyLan grammar folder; raise :class:`GrammarErrors` listing every problem.

    >>> import os
    >>> g = load_grammar(os.devnull)
    Traceback (most recent call last):
    ...
    ds_grammar.errors.GrammarErrors: /dev/null: not a grammar folder: /dev/null
    """
    grammar, errors = read_grammar(folder, check_formulas=check_formulas)
    if errors:
        raise GrammarErrors(errors)
    return grammar


def load_grammar_texts(
    texts: Mapping[str, str], name: str = "<texts>", *, check_formulas: bool = True
) -> Grammar:
    r"""A grammar from the texts of its files (keys ``lexicon.txt`` and so on), in memory.

    Same reading and errors as :func:`load_grammar`; locations use the keys as file names.

    >>> g = load_grammar_texts({
    ...     "lexicon.txt": "john proper john",
    ...     "lexical-actions.txt": "proper(NAME)\nIF ?ty(e)\nTHEN put(ty(e))\nELSE abort",
    ...     "computational-actions.txt": ""}, name="tiny")
    >>> g.name, [la.word for la in g.lexical_actions]
    ('tiny', ['john'])
    >>> load_grammar_texts({"lexicon.txt": "john proper john",
    ...     "lexical-actions.txt": "proper(NAME)\nIF ?ty(e)\nTHEN put(tyy(e))\nELSE abort",
    ...     "computational-actions.txt": ""})
    Traceback (most recent call last):
    ...
    ds_grammar.errors.GrammarErrors: lexical-actions.txt:3:10: unknown label 'tyy'...
    """
    grammar, errors = read_grammar_texts(texts, name, check_formulas=check_formulas)
    if errors:
        raise GrammarErrors(errors)
    return grammar
