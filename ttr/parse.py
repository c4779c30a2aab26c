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

import re
import threading
from importlib import resources
from typing import Any

import lark
from lark import Token
from lark.exceptions import LarkError, UnexpectedEOF, UnexpectedToken

from ttr.depth import depth
from ttr.errors import TTRError, TTRSyntaxError
from ttr.lexer import (
    MAX_DEPTH,
    BadCharacter,
    GivenTokens,
    KeepSeparators,
    Scanner,
    StraySeparator,
    TooDeep,
    names_in,
)
from ttr.memo import memoised
from ttr.parse_errors import HINT_BAR, bad_character, explain, syntax_error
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
from ttr.wellformed import check

__all__ = [
    "MAX_DEPTH",
    "PARSE_CACHE_SIZE",
    "is_dylan_variable",
    "parse",
    "parse_field",
    "parse_term",
    "tokenize",
]

PARSE_CACHE_SIZE = 8192
"""How many distinct texts :func:`parse` remembers (values are immutable, so sharing is safe)."""

# DyLan's Formula.VARIABLE_PATTERN: names it reads as variables (labels), not constants.
_DYLAN_VARIABLE = re.compile(r"(?:[a-hj-np-z][0-9]*|R[0-9]*|reftime|head|pred[0-9]*)")


def is_dylan_variable(name: str) -> bool:
    """Does DyLan read ``name`` as a variable (so: a path) rather than a constant?

    >>> [n for n in ("x", "x1", "e5", "head", "pred2", "R1", "o1", "i", "john", "this")
    ...  if is_dylan_variable(n)]
    ['x', 'x1', 'e5', 'head', 'pred2', 'R1']
    """
    return _DYLAN_VARIABLE.fullmatch(name) is not None


# ------------------------------------------------------------------------ transformer state


class _Scope(threading.local):
    """Names the lexer found in the text being parsed (per thread)."""

    labels: frozenset[str] = frozenset()
    binders: frozenset[str] = frozenset()


_scope = _Scope()


class _Located(Exception):
    """An error found while building values, with the token it concerns."""

    def __init__(self, token: Token, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.token = token
        self.message = message
        self.hint = hint


# ------------------------------------------------------------------------ transformer


def _without_lambda_sign(c: list[Any]) -> list[Any]:
    return c[1:] if isinstance(c[0], Token) and c[0].type == "LAMBDA" else c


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
    "→": (1, True, FunctionType),
    "||": (2, False, JoinType),
    "∨": (2, False, JoinType),
    "&&": (3, False, MeetType),
    "∧": (3, False, MeetType),
    "++": (4, False, MergeType),
    "∧.": (4, False, MergeType),
    "@": (5, False, Application),
}


def _climb(c: list[Any]) -> Type:
    """Build ``c`` (operand, operator, operand, ...) by operator precedence, in linear time
    (a shunting-yard pass: an operator waits on a stack until one that binds more loosely
    arrives)."""
    operands: list[Type] = [c[0]]
    waiting: list[str] = []

    def reduce() -> None:
        right, left = operands.pop(), operands.pop()
        operands.append(_BINARY[waiting.pop()][2](left, right))

    for k in range(1, len(c), 2):
        op = str(c[k])
        prec, right_assoc, _ = _BINARY[op]
        while waiting:
            top = _BINARY[waiting[-1]][0]
            if top > prec or (top == prec and not right_assoc):
                reduce()
            else:
                break
        if (k + 1) // 2 > MAX_DEPTH:
            raise TooDeep(c[k])
        waiting.append(op)
        operands.append(c[k + 1])
    while waiting:
        reduce()
    return operands[0]


class _Build(lark.Transformer[Token, Any]):
    """One small method per grammar rule, building frozen values bottom-up."""

    # -- types
    def lambda_plain(self, c: list[Any]) -> Lambda:
        c = _without_lambda_sign(c)
        return Lambda(str(c[0]), None, c[1])

    def lambda_domain(self, c: list[Any]) -> Lambda:
        c = _without_lambda_sign(c)
        return Lambda(str(c[0]), c[1], c[2])

    def binary(self, c: list[Any]) -> Type:
        return _climb(c)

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
        if name in ("Top", "⊤"):
            return TOP
        if name in ("Bot", "⊥"):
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


@memoised(1)
def _parser() -> lark.Lark:
    grammar = resources.files("ttr").joinpath("notation.lark").read_text(encoding="utf-8")
    return lark.Lark(
        grammar,
        parser="lalr",
        lexer=GivenTokens,
        postlex=KeepSeparators(),
        transformer=_Build(),
        start=["start", "term_start", "field_start"],
        maybe_placeholders=True,
    )


@memoised(1)
def _scanner() -> Scanner:
    return Scanner(_parser())


def tokenize(text: str) -> list[Token]:
    """The tokens :func:`parse` reads ``text`` as (separators between fields as ``SEP``)."""
    return _scanner().tokens(text.rstrip())


# ------------------------------------------------------------------------- entry points


def parse(text: str, source: str = "<string>", *, strict: bool = False) -> Type:
    """Read a type in DyLan's notation, the readable notation or Cooper's (see
    :mod:`ttr.parse`).

    With ``strict=True`` the type must also be well-formed (:func:`ttr.wellformed.check`):
    every path bound by a record type or lambda around it, every path's tail a label
    there, no circular manifest fields, no free type variables; otherwise the first problem
    is raised as a :class:`TTRSyntaxError` at the name concerned. Without it, an unbound
    label reads as a reference to an enclosing context (an *open* type), as DyLan's lexical
    entries need.

    Input nested deeper than :data:`MAX_DEPTH` is rejected, and so is a chain of more than
    :data:`~ttr.lexer.MAX_CHAIN` binary operators inside one pair of brackets (before it is
    parsed), so any input is read or rejected in time linear in its length.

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
    >>> parse("[c : man(x)]", strict=True)
    Traceback (most recent call last):
    ...
    ttr.errors.TTRSyntaxError: <string>:1:10: c: the path x is bound by no record type or lambda around it
        [c : man(x)]
                 ^
    hint: define the label in an enclosing record type (read without strict, an unbound label refers to a context)
    """
    t: Type = _parse_cached(text) if source == "<string>" else _parse(text, source, "start")
    if strict:
        _ensure_well_formed(t, text, source)
    return t


@memoised(PARSE_CACHE_SIZE)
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


def _ensure_well_formed(t: Type, text: str, source: str) -> None:
    problems = check(t)
    if not problems:
        return
    first = problems[0]
    line, column = _locate(text, first.name)
    hint = first.hint
    raise syntax_error(text, source, line, column, str(first), hint)


def _locate(text: str, name: str | None) -> tuple[int, int]:
    """Where ``name`` is first read as a term or type (not defined as a label) in ``text``."""
    if name is None:
        return 1, 1
    try:
        tokens = _scanner().tokens(text.rstrip())
    except (BadCharacter, StraySeparator, TooDeep):
        return 1, 1
    for k, tok in enumerate(tokens):
        if tok.type == "NAME" and tok.value == name:
            nxt = tokens[k + 1].value if k + 1 < len(tokens) else ""
            prev = tokens[k - 1] if k else None
            label = (prev is None or prev.value == "[" or prev.type == "SEP") and nxt in (
                ":",
                "==",
                "=",
            )
            binder = nxt == "^" or (prev is not None and prev.type in ("DOT", "LAMBDA"))
            if not (label or binder):
                return tok.line or 1, tok.column or 1
    return 1, 1


def _parse(text: str, source: str, start: str) -> Any:
    if not isinstance(text, str):
        raise TypeError(f"parse() needs a str, not {type(text).__name__}")
    body = text.rstrip()
    try:
        tokens = _scanner().tokens(body)
        _scope.labels, _scope.binders = names_in(tokens)
        value: Any = _parser().parse(tokens, start=start)  # type: ignore[arg-type, unused-ignore]
        if depth(value) > MAX_DEPTH:
            raise TooDeep()
        return value
    except BadCharacter as exc:
        raise bad_character(text, body, source, exc.pos, exc.line, exc.column) from None
    except StraySeparator as exc:
        raise _at(text, source, exc.token, exc.message, HINT_BAR) from None
    except _Located as exc:
        raise _at(text, source, exc.token, exc.message, exc.hint) from None
    except TooDeep as exc:
        raise _at(text, source, exc.token, str(exc), _HINT_DEPTH) from None
    except (UnexpectedToken, UnexpectedEOF) as exc:
        raise explain(text, body, source, exc, _literals()) from None
    except TTRError as exc:
        raise syntax_error(text, source, 1, 1, str(exc), None) from None
    except LarkError as exc:  # anything else Lark may raise on odd input
        raise syntax_error(text, source, 1, 1, f"cannot read this: {exc}", None) from None
    finally:
        _scope.labels = frozenset()
        _scope.binders = frozenset()


_HINT_DEPTH = f"types and terms nest at most {MAX_DEPTH} deep (ttr.parse.MAX_DEPTH)"


def _at(
    text: str, source: str, token: Token | None, message: str, hint: str | None
) -> TTRSyntaxError:
    line = (token.line or 1) if token is not None else 1
    column = (token.column or 1) if token is not None else 1
    return syntax_error(text, source, line, column, message, hint)


@memoised(1)
def _literals() -> dict[str, str]:
    return {t.name: t.pattern.value for t in _parser().terminals if t.pattern.type == "str"}
