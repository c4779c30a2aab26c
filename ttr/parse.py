r"""Reading TTR notation: DyLan's one-line form and dsttr's readable multi-line form.

Both notations go through one Lark grammar, ``ttr/notation.lark`` (LALR(1), loaded once).

**DyLan notation** is what DyLan prints and its grammar files contain, read exactly:

>>> print(parse("[x==john : e|head==x : e|p==man(x) : t]"))
[x==john : e|head==x : e|p==man(x) : t]
>>> parse("R1^(R1 ++ [p==red(R1.head):t])")
Lambda(var='R1', domain=None, body=MergeType(left=Var(name='R1'), right=RecordType(...)))
>>> parse("([x : e] || [])") == JoinType(RecordType.of(("x", BasicType("e"))), RecordType.EMPTY)
True

- a field is ``label : type``; a manifest field ``label==value : type`` (the singleton type
  ``type_value``); ``label==pred(a, b) : t`` is DyLan's way of writing the ptype field
  ``label : pred(a, b)``, and both are read as that;
- fields are separated by ``|``; ``[]`` is the empty record type;
- ``R^body`` is a lambda abstract over record types (``R:dom^body`` with a domain),
  ``A ++ B`` DyLan's asymmetric merge, ``A || B`` a join (DyLan's disjunction),
  ``A && B`` a meet, ``F @ A`` an unevaluated application, ``A -> B`` a function type,
  ``list(T)`` a list type, ``T_{a}`` a singleton type outside a field, ``Top`` and
  ``Bot`` the top and bottom types (reserved: ``Top``, ``Bot`` and ``list(``);
- a field ``l : t_{f(x)}`` (a singleton of ``t`` holding an application) is kept apart
  from the ptype field ``l==f(x) : t``;
- DyLan's epsilon terms ``(iota, r.head, r)`` are tuples: an :class:`Apply` with the empty
  functor, ``Apply("", (Const("iota"), Path.of("r.head"), Path.of("r")))``.

**The readable notation** is the same language laid out for people: one field per line
(a line break inside ``[...]`` separates fields just as ``|`` does), ``=`` may stand for
``==``, a ptype field may be written ``p : man(x)``, and ``#`` starts a comment:

>>> text = '''
... [ x    = john : e       # a manifest field
...   head = x : e          # dependent: the value is the path x
...   p    : man(x)         # a ptype field
...   r    : [ y : e
...            q : near(x, y) ]
... ]'''
>>> print(parse(text))
[x==john : e|head==x : e|p==man(x) : t|r : [y : e|q==near(x, y) : t]]

A line break ends a field only where ``[...]`` is the innermost open bracket; inside
``(...)`` line breaks are free, so a long type can be wrapped there.
:func:`ttr.pretty.to_readable` prints this form.

**Names.** A bare name in a term (a manifest value or a ptype argument) is a
:class:`Path` when it is a field label anywhere in the text, a lambda's variable, or looks
like a DyLan variable (DyLan's own rule: one letter other than ``i``/``o`` with optional
digits, ``R``-digits, ``head``, ``reftime``, ``pred``-digits); otherwise it is a
:class:`Const` (``john``, ``this``, ``o1``, ``eq``). In a type position a bare name is a
lambda's :class:`Var` when some lambda in the text binds it, ``Top``/``Bot``, or else a
:class:`BasicType`. Two escapes, which DyLan never needs, make every value printable:
``"name"`` is always a constant (or a basic type, or a functor), ``@name`` always a path
(or a type variable).

>>> parse_term("subj(e5, x1)")
Apply(functor='subj', args=(Path(labels=('e5',)), Path(labels=('x1',))))
>>> parse_term('"x"'), parse_term("@john"), parse_term("this")
(Const(name='x'), Path(labels=('john',)), Const(name='this'))
>>> parse_field("p==red(R.head) : t")
Field(label='p', type=PType(pred='red', args=(Path(labels=('R', 'head')),)))

Malformed input raises :class:`~ttr.errors.TTRSyntaxError` with the place, the line, a caret
and a hint:

>>> parse("[x==john : e|p==man(x)]")
Traceback (most recent call last):
...
ttr.errors.TTRSyntaxError: <string>:1:23: expected ':' and a type after the manifest value
    [x==john : e|p==man(x)]
                          ^
hint: a manifest field is written label==value : type, e.g. x==john : e

Law (``test_parse_raises_only_syntax_errors``): any text either parses or raises
``TTRSyntaxError``; no other exception escapes.
"""

from __future__ import annotations

import functools
import re
import threading
from collections.abc import Iterator, Sequence
from importlib import resources
from typing import Any

import lark
from lark import Token
from lark.exceptions import LarkError, UnexpectedEOF, UnexpectedToken

from ttr.errors import TTRError, TTRSyntaxError
from ttr.types import (
    BOTTOM,
    TOP,
    Application,
    Apply,
    BasicType,
    Const,
    Field,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Type,
    Var,
)

__all__ = ["PARSE_CACHE_SIZE", "is_dylan_variable", "parse", "parse_field", "parse_term"]

PARSE_CACHE_SIZE = 8192
"""How many distinct texts :func:`parse` remembers (values are immutable, so sharing is safe)."""

# DyLan's Formula.VARIABLE_PATTERN: names it reads as variables (labels), not constants.
_DYLAN_VARIABLE = re.compile(r"(?:[a-hj-np-z][0-9]*|R[0-9]*|reftime|head|pred[0-9]*)")

_OPENERS = {"[": "]", "(": ")", "list(": ")", "_{": "}"}
_CLOSERS = {"]", ")", "}"}
_TYPE_STARTERS = {":", "^", "(", "->", "||", "&&", "++"}


def is_dylan_variable(name: str) -> bool:
    """Does DyLan read ``name`` as a variable (so: a path) rather than a constant?

    >>> [n for n in ("x", "x1", "e5", "head", "pred2", "R1", "o1", "i", "john", "this")
    ...  if is_dylan_variable(n)]
    ['x', 'x1', 'e5', 'head', 'pred2', 'R1']
    """
    return _DYLAN_VARIABLE.fullmatch(name) is not None


# ------------------------------------------------------------------------------ lexer


class _Scope(threading.local):
    """Names the lexer found in the text being parsed (per thread)."""

    labels: frozenset[str] = frozenset()
    binders: frozenset[str] = frozenset()


_scope = _Scope()


class _StraySeparator(Exception):
    def __init__(self, token: Token, message: str) -> None:
        super().__init__(message)
        self.token = token
        self.message = message


class _Located(Exception):
    """An error found while building values, with the token it concerns."""

    def __init__(self, token: Token, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.token = token
        self.message = message
        self.hint = hint


class _BadCharacter(Exception):
    def __init__(self, pos: int, line: int, column: int) -> None:
        super().__init__(f"unexpected character at {line}:{column}")
        self.pos, self.line, self.column = pos, line, column


class _Scanner:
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
        self.regex = re.compile("|".join(f"(?P<{t.name}>{t.pattern.to_regexp()})"
                                         for t in ordered))
        self.ignore = frozenset(parser.lexer_conf.ignore)

    def tokens(self, text: str) -> list[Token]:
        out: list[Token] = []
        pending: list[Token] = []
        stack: list[str] = []
        match, ignore = self.regex.match, self.ignore
        pos, line, line_start, n = 0, 1, 0, len(text)
        while pos < n:
            m = match(text, pos)
            if m is None or m.end() == pos:
                raise _BadCharacter(pos, line, pos - line_start + 1)
            kind, end = m.lastgroup, m.end()
            assert kind is not None
            if kind in ignore:
                pos = end
                continue
            value = m.group()
            tok = Token(kind, value, pos, line, pos - line_start + 1)
            pos = end
            if kind == "BAR" or kind == "NL":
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
            if kind == "NAME" or kind == "STRING":
                pass
            elif value in _OPENERS or kind == "LIST_OPEN":
                stack.append(value)
            elif value in _CLOSERS and stack:
                stack.pop()
            out.append(tok)
        return out

    @staticmethod
    def _separator(out: list[Token], pending: list[Token], tok: Token) -> None:
        bars = [t for t in pending if t.type == "BAR"]
        if (out and out[-1].value == "[") or tok.value == "]":
            if bars:
                where = "after the last" if tok.value == "]" else "before the first"
                raise _StraySeparator(bars[0], f"stray '|' {where} field")
        elif len(bars) > 1:
            raise _StraySeparator(bars[1], "stray '|': two separators in a row")
        else:
            first = bars[0] if bars else pending[0]
            out.append(Token.new_borrow_pos("SEP", first.value, first))


class _KeepSeparators:
    """(Only makes Lark keep the BAR and NL terminals, which no rule uses, for the scanner.)"""

    always_accept = ("BAR", "NL")

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        return stream


class _GivenTokens(lark.lexer.Lexer):
    """Lark's side of :class:`_Scanner`: the parser is handed the token list."""

    def __init__(self, lexer_conf: Any) -> None:
        pass

    def lex(self, data: Any) -> Iterator[Token]:  # type: ignore[override]
        return iter(data)


def _names(tokens: Sequence[Token]) -> tuple[frozenset[str], frozenset[str]]:
    labels: set[str] = set()
    binders: set[str] = set()
    for i, tok in enumerate(tokens):
        if tok.type != "NAME" or i + 1 >= len(tokens):
            continue
        nxt = tokens[i + 1]
        prev = tokens[i - 1] if i else None
        if prev is not None and prev.type in ("AT", "DOT"):
            continue
        if nxt.value == "^":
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


# ------------------------------------------------------------------------ transformer


def _unquote(token: str) -> str:
    return re.sub(r"\\(.)", r"\1", token[1:-1])


def _term_name(name: str) -> Term:
    if name in _scope.labels or name in _scope.binders or is_dylan_variable(name):
        return Path((name,))
    return Const(name)


def _args(children: list[Any], at: int) -> tuple[Term, ...]:
    terms = children[at] if len(children) > at else None
    return tuple(terms) if terms is not None else ()


def _functor(child: Any) -> str:
    return str(child)


# Binary operators: precedence (higher binds tighter), right associativity, constructor.
_BINARY: dict[str, tuple[int, bool, Any]] = {
    "->": (1, True, FunctionType),
    "||": (2, False, JoinType),
    "&&": (3, False, MeetType),
    "++": (4, False, MergeType),
    "@": (5, False, Application),
}


def _climb(c: list[Any], lo: int, hi: int) -> Type:
    """Build ``c[lo:hi]`` (operand, operator, operand, ...) by operator precedence: split at
    the loosest operator (the last one for left-associative, the first for right)."""
    if hi - lo == 1:
        return c[lo]  # type: ignore[no-any-return]
    split, best = -1, 99
    for i in range(lo + 1, hi, 2):
        prec, right, _ = _BINARY[c[i]]
        if prec < best or (prec == best and not right):
            split, best = i, prec
    make = _BINARY[c[split]][2]
    return make(_climb(c, lo, split), _climb(c, split + 1, hi))  # type: ignore[no-any-return]


class _Build(lark.Transformer[Token, Any]):
    """One small method per grammar rule, building frozen values bottom-up."""

    # -- types
    def lambda_plain(self, c: list[Any]) -> Lambda:
        return Lambda(str(c[0]), None, c[1])

    def lambda_domain(self, c: list[Any]) -> Lambda:
        return Lambda(str(c[0]), c[1], c[2])

    def binary(self, c: list[Any]) -> Type:
        return _climb(c, 0, len(c))

    def singleton_type(self, c: list[Any]) -> Singleton:
        return Singleton(c[0], c[1])

    def empty_record(self, c: list[Any]) -> RecordType:
        return RecordType.EMPTY

    def record_type(self, c: list[Any]) -> RecordType:
        pairs: list[tuple[Token, Field]] = c[0]
        seen: set[str] = set()
        for tok, f in pairs:
            if f.label in seen:
                raise _Located(
                    tok,
                    f"duplicate label {f.label!r} in a record type",
                    "every field of a record type needs its own label",
                )
            seen.add(f.label)
        return RecordType(tuple(f for _, f in pairs))

    def name_type(self, c: list[Any]) -> Type:
        name = str(c[0])
        if name == "Top":
            return TOP
        if name == "Bot":
            return BOTTOM
        if name in _scope.binders:
            return Var(name)
        return BasicType(name)

    def quoted_type(self, c: list[Any]) -> BasicType:
        return BasicType(_unquote(c[0]))

    def var_type(self, c: list[Any]) -> Var:
        return Var(str(c[-1]))

    def ptype(self, c: list[Any]) -> PType:
        return PType(c[0], _args(c, 1))

    def list_type(self, c: list[Any]) -> ListType:
        return ListType(c[1])

    # -- fields
    def fields(self, c: list[Any]) -> list[tuple[Token, Field]]:
        return [x for x in c if not isinstance(x, Token)]

    def plain_field(self, c: list[Any]) -> tuple[Token, Field]:
        return c[0], Field(str(c[0]), c[1])

    def manifest_field(self, c: list[Any]) -> tuple[Token, Field]:
        label, value, base = str(c[0]), c[2], c[3]
        if isinstance(value, Apply) and base == BasicType("t"):
            return c[0], Field(label, PType(value.functor, value.args))
        return c[0], Field(label, Singleton(base, value))

    # -- terms
    def path(self, c: list[Any]) -> Term:
        if len(c) == 1:
            return _term_name(str(c[0]))
        return Path(tuple(str(t) for t in c))

    def quoted_const(self, c: list[Any]) -> Const:
        return Const(_unquote(c[0]))

    def at_path(self, c: list[Any]) -> Path:
        return Path((str(c[-1]),))

    def apply(self, c: list[Any]) -> Apply:
        return Apply(c[0], _args(c, 1))

    def tuple_term(self, c: list[Any]) -> Apply:
        return Apply("", _args(c, 0))

    def terms(self, c: list[Any]) -> list[Term]:
        return c

    def functor(self, c: list[Any]) -> str:
        tok = c[0]
        return _unquote(tok) if tok.type == "STRING" else str(tok)

    # -- entry points
    def term_start(self, c: list[Any]) -> Term:
        return c[0]  # type: ignore[no-any-return]

    def field_start(self, c: list[Any]) -> Field:
        return c[0][1]  # type: ignore[no-any-return]


@functools.cache
def _parser() -> lark.Lark:
    grammar = resources.files("ttr").joinpath("notation.lark").read_text(encoding="utf-8")
    return lark.Lark(
        grammar,
        parser="lalr",
        lexer=_GivenTokens,
        postlex=_KeepSeparators(),
        transformer=_Build(),
        start=["start", "term_start", "field_start"],
        maybe_placeholders=True,
    )


@functools.cache
def _scanner() -> _Scanner:
    return _Scanner(_parser())


# ------------------------------------------------------------------------- entry points


def parse(text: str, source: str = "<string>") -> Type:
    """Read a type in DyLan's notation or the readable notation (see :mod:`ttr.parse`).

    Laws: ``parse(str(T)) == T`` and ``parse(to_readable(T)) == T`` for every type ``T``
    (``test_dylan_round_trip``, ``test_readable_round_trip``); any text parses or raises
    :class:`TTRSyntaxError` (``test_parse_raises_only_syntax_errors``).

    >>> parse("[x : e|p==red(x) : t]") == RecordType.of(
    ...     ("x", BasicType("e")), ("p", PType("red", (Path.of("x"),))))
    True
    >>> parse("[x : e")
    Traceback (most recent call last):
    ...
    ttr.errors.TTRSyntaxError: <string>:1:1: unclosed '['
        [x : e
        ^
    hint: unbalanced brackets: '[' needs a matching ']'
    """
    if source == "<string>":
        return _parse_cached(text)
    return _parse(text, source, "start")  # type: ignore[no-any-return]


@functools.lru_cache(maxsize=PARSE_CACHE_SIZE)
def _parse_cached(text: str) -> Type:
    return _parse(text, "<string>", "start")  # type: ignore[no-any-return]


def parse_term(text: str, source: str = "<string>") -> Term:
    """Read a term: a constant, a path or an application.

    >>> parse_term("r.l1.l2"), parse_term("shape(x11)")
    (Path(labels=('r', 'l1', 'l2')), Apply(functor='shape', args=(Path(labels=('x11',)),)))
    """
    return _parse(text, source, "term_start")  # type: ignore[no-any-return]


def parse_field(text: str, source: str = "<string>") -> Field:
    """Read one field: ``label : type`` or ``label==value : type``.

    >>> parse_field("x==john : e")
    Field(label='x', type=Singleton(base=BasicType(name='e'), value=Const(name='john')))
    """
    return _parse(text, source, "field_start")  # type: ignore[no-any-return]


def _parse(text: str, source: str, start: str) -> Any:
    if not isinstance(text, str):
        raise TypeError(f"parse() needs a str, not {type(text).__name__}")
    body = text.rstrip()
    try:
        tokens = _scanner().tokens(body)
        _scope.labels, _scope.binders = _names(tokens)
        return _parser().parse(tokens, start=start)  # type: ignore[arg-type, unused-ignore]
    except _BadCharacter as exc:
        raise _bad_character(text, body, source, exc) from None
    except _StraySeparator as exc:
        raise _error(text, source, exc.token.line or 1, exc.token.column or 1, exc.message,
                     _HINT_BAR) from None
    except _Located as exc:
        raise _error(text, source, exc.token.line or 1, exc.token.column or 1, exc.message,
                     exc.hint) from None
    except UnexpectedInput_ as exc:
        raise _explain(text, body, source, exc) from None
    except TTRError as exc:
        raise _error(text, source, 1, 1, str(exc), None) from None
    except LarkError as exc:  # anything else Lark may raise on odd input
        raise _error(text, source, 1, 1, f"cannot read this: {exc}", None) from None
    except RecursionError:
        raise _error(text, source, 1, 1, "nested too deeply", None) from None
    finally:
        _scope.labels = frozenset()
        _scope.binders = frozenset()


UnexpectedInput_ = (UnexpectedToken, UnexpectedEOF)

# ------------------------------------------------------------------------------ errors

_HINT_BAR = (
    "fields are separated by a single '|' (or a line break); "
    "no '|' before the first field or after the last"
)
_HINT_FIELD = "a field is written label : type, or label==value : type, e.g. x==john : e"
_HINT_TYPE = "a type is e.g. e, red(x), [x : e], R^(R ++ [...]), ([...] || [...]) or Top"
_TYPE_START = {"LSQB", "NAME", "LPAR"}
_HINT_MANIFEST = "a manifest field is written label==value : type, e.g. x==john : e"

_NICE = {
    "LSQB": "'['",
    "RSQB": "']'",
    "LPAR": "'('",
    "RPAR": "')'",
    "COLON": "':'",
    "COMMA": "','",
    "DOT": "'.'",
    "CIRCUMFLEX": "'^'",
    "MANIFEST": "'=='",
    "NAME": "a name",
    "STRING": "a quoted name",
    "SEP": "'|'",
    "BAR": "'|'",
    "LIST_OPEN": "'list('",
    "$END": "end of input",
}


def _nice(name: str) -> str:
    if name in _NICE:
        return _NICE[name]
    for term in _parser().terminals:
        if term.name == name and term.pattern.type == "str":
            return repr(term.pattern.value)
    return name


def _error(
    text: str, source: str, line: int, column: int, message: str, hint: str | None
) -> TTRSyntaxError:
    return TTRSyntaxError(message, text=text, line=line, column=column, source=source, hint=hint)


def _bracket_problem(text: str) -> tuple[int, int, str] | None:
    """The first unmatched bracket as ``(line, column, message)``, if any."""
    stack: list[tuple[str, int, int]] = []
    line, col = 1, 0
    in_string = in_comment = False
    prev = ""
    for ch in text:
        col += 1
        if ch == "\n":
            line, col, in_comment = line + 1, 0, False
            prev = ch
            continue
        if in_comment:
            continue
        if in_string:
            if ch == '"' and prev != "\\":
                in_string = False
            prev = ch
            continue
        if ch == '"':
            in_string = True
        elif ch == "#":
            in_comment = True
        elif ch in "[({":
            stack.append((ch, line, col))
        elif ch in "])}":
            want = {"]": "[", ")": "(", "}": "{"}[ch]
            if not stack:
                return line, col, f"unmatched {ch!r}"
            if stack[-1][0] != want:
                o, ol, oc = stack[-1]
                return ol, oc, f"{o!r} closed by {ch!r} at {line}:{col}"
            stack.pop()
        prev = ch
    if stack:
        o, ol, oc = stack[-1]
        return ol, oc, f"unclosed {o!r}"
    return None


def _bad_character(text: str, body: str, source: str, exc: _BadCharacter) -> TTRSyntaxError:
    problem = _bracket_problem(body)
    if problem is not None:
        return _unbalanced(text, source, *problem)
    ch = body[exc.pos]
    hint = None
    if ch in "<>-":
        hint = "'->' is the function type arrow; DS types such as e>t are not TTR types"
    elif ch in "{":
        hint = "a singleton type is written T_{a}; braces appear only there"
    elif ch in "&+":
        hint = "the operators are '&&' (meet), '++' (merge) and '||' (join)"
    elif ch == '"':
        hint = 'a quoted name ends on the same line: "name"'
    return _error(text, source, exc.line, exc.column, f"unexpected character {ch!r}", hint)


def _unbalanced(text: str, source: str, line: int, column: int, message: str) -> TTRSyntaxError:
    first = message[message.index("'") + 1]
    want = {"[": "]", "]": "[", "(": ")", ")": "(", "{": "}", "}": "_{"}[first]
    hint = f"unbalanced brackets: {first!r} needs a matching {want!r}"
    return _error(text, source, line, column, message, hint)


def _explain(text: str, body: str, source: str, exc: Exception) -> TTRSyntaxError:
    problem = _bracket_problem(body)
    if problem is not None:
        return _unbalanced(text, source, *problem)
    if isinstance(exc, UnexpectedToken) and exc.token.type != "$END":
        tok = exc.token
        expected = set(exc.expected)
        got = repr(str(tok.value)) if tok.type != "SEP" else "'|'"
        message = f"unexpected {got}, expected " + _expected(expected)
        hint: str | None = None
        if expected >= _TYPE_START:
            message = f"expected a type, got {got}"
            hint = _HINT_TYPE
        if tok.type == "BAR":
            hint = "'|' separates fields inside [...]; the join of two types is (A || B)"
        elif tok.type == "SEP":
            hint = _HINT_BAR
        elif _after_double_bar_in_record(body, tok):
            message = "'||' inside a record type: a field cannot start here"
            hint = _HINT_BAR + "; '||' is the join of two types"
        elif tok.type == "MANIFEST":
            message = f"unexpected {got}"
            hint = ("'==' (or '=') goes right after the label: label==value : type"
                    if tok.value != "=" else
                    "write '==' (or '=' in the readable notation) right after the label: "
                    "label==value : type")
        elif expected >= {"COLON", "MANIFEST"}:
            message = f"expected ':' after the label, got {got}"
            hint = _HINT_FIELD
        elif "COLON" in expected and not expected & {"SEP", "RSQB"}:
            message = "expected ':' and a type after the manifest value"
            hint = _HINT_MANIFEST
        elif "SEP" in expected and tok.type == "NAME":
            message = f"expected '|' or ']' before {got}"
            hint = _HINT_BAR
        return _error(text, source, tok.line, tok.column, message, hint)
    # end of input
    lines = body.splitlines() or [""]
    line, column = len(lines), len(lines[-1]) + 1
    expected = set(getattr(exc, "expected", ()) or ())
    hint = None
    if expected >= {"COLON", "MANIFEST"}:
        hint = _HINT_FIELD
    elif "COLON" in expected:
        hint = _HINT_MANIFEST
    elif "CIRCUMFLEX" in expected:
        hint = ("a record type is written in brackets: [x : e]; "
                "NAME:T^body is a lambda with a domain")
    message = "unexpected end of input" + (", expected " + _expected(expected) if expected else "")
    if expected >= _TYPE_START:
        message, hint = "unexpected end of input, expected a type", _HINT_TYPE
    if not body.strip():
        message, hint = "empty input: expected a type", "for example [x : e]"
    return _error(text, source, line, column, message, hint)


def _after_double_bar_in_record(body: str, tok: Token) -> bool:
    """Is ``tok`` right after a ``||`` written where fields are separated (``[a:e||b:e]``)?"""
    lines = body.splitlines()
    line = tok.line or 0
    if not 0 < line <= len(lines):
        return False
    before = lines[line - 1][: (tok.column or 1) - 1]
    if "||" not in before:
        return False
    depth = before.count("[") - before.count("]")
    return depth > 0 and before.rfind("||") > before.rfind("[")


def _expected(names: set[str]) -> str:
    nice = sorted({_nice(n) for n in names})
    if len(nice) > 6:
        nice = nice[:6] + ["..."]
    return "one of " + ", ".join(nice) if len(nice) > 1 else (nice[0] if nice else "nothing")
