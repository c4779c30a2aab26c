"""Multi-line forms of types: the readable notation, and a Unicode box display.

:func:`to_readable` prints the readable notation of :mod:`ttr.parse` (one field per line,
labels aligned), which :func:`ttr.parse` reads back:

>>> from ttr.parse import parse
>>> t = parse("[x==john : e|head==x : e|p==man(x) : t|r : [y : e|q==near(x, y) : t]]")
>>> print(to_readable(t))
[ x    = john : e
  head = x : e
  p    : man(x)
  r    : [ y : e
           q : near(x, y) ] ]
>>> parse(to_readable(t)) == t
True

:func:`to_pretty` draws record types as the boxes of the TTR literature, for reading only:

>>> print(to_pretty(t))
⎡ x    = john : e           ⎤
⎢ head = x : e              ⎥
⎢ p    : man(x)             ⎥
⎢ r    : ⎡ y : e          ⎤ ⎥
⎣        ⎣ q : near(x, y) ⎦ ⎦
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar, assert_never

from ttr.printing import Names, functor_text, leaf_text, operand_needs_parens, term_text
from ttr.records import Record, Value
from ttr.types import (
    Application,
    Apply,
    BasicType,
    Bottom,
    Field,
    FunctionType,
    JoinType,
    Lambda,
    ListType,
    MeetType,
    MergeType,
    PType,
    RecordType,
    Singleton,
    Top,
    Type,
    Var,
)

__all__ = ["to_pretty", "to_readable"]

_Lines = list[str]
_T = BasicType("t")


def _cat(*parts: str | _Lines) -> _Lines:
    """Concatenate like a text cursor: a block continues where the text stands, and its
    later lines are indented to the column where it began."""
    lines: _Lines = [""]
    for part in parts:
        block = [part] if isinstance(part, str) else part
        column = len(lines[-1])
        lines[-1] += block[0]
        lines.extend(" " * column + line for line in block[1:])
    return lines


def _side(*parts: str | _Lines) -> _Lines:
    """Put blocks side by side, each centred vertically on the tallest (box display)."""
    blocks = [[part] if isinstance(part, str) else part for part in parts]
    height = max(len(b) for b in blocks)
    columns = []
    for b in blocks:
        width = max(len(line) for line in b)
        top = (height - len(b)) // 2
        padded = [""] * top + b + [""] * (height - len(b) - top)
        columns.append([line.ljust(width) for line in padded])
    return ["".join(row).rstrip() for row in zip(*columns, strict=True)]


class _Style:
    """The readable notation (parseable); :class:`_Box` overrides the record layout."""

    arrows: ClassVar[Mapping[str, str]] = {"->": "->", "||": "||", "&&": "&&", "++": "++", "@": "@"}
    top, bottom = "Top", "Bot"

    def __init__(self, names: Names) -> None:
        self.names = names

    def record(self, rows: list[_Lines]) -> _Lines:
        if not rows:
            return ["[]"]
        lines: _Lines = []
        for i, row in enumerate(rows):
            lines.extend(_cat("[ " if i == 0 else "  ", row))
        lines[-1] += " ]"
        return lines

    def lam(self, var: str, domain: _Lines | None, body: _Lines) -> _Lines:
        if domain is None:
            return _cat(var, "^", body)
        return _cat(var, ":", domain, "^", body)

    def field(self, f: Field, width: int) -> _Lines:
        label = f.label.ljust(width)
        match f.type:
            case Singleton(base, value) if not (isinstance(value, Apply) and base == _T):
                return _cat(label, " = ", term_text(value, self.names), " : ", self.type(base))
            case _:
                return _cat(label, " : ", self.type(f.type))

    def operand(self, t: Type) -> _Lines:
        block = self.type(t)
        return _cat("(", block, ")") if operand_needs_parens(t) else block

    def type(self, t: Type) -> _Lines:
        match t:
            case RecordType():
                width = max((len(f.label) for f in t.fields), default=0)
                return self.record([self.field(f, width) for f in t.fields])
            case Singleton(base, value):
                return _cat(self.operand(base), "_{", term_text(value, self.names), "}")
            case Lambda(var, domain, body):
                return self.lam(
                    var, None if domain is None else self.operand(domain), self.type(body)
                )
            case FunctionType(a, b):
                return self.binary("->", a, b)
            case MergeType(a, b):
                return self.binary("++", a, b)
            case Application(a, b):
                return self.binary("@", a, b)
            case MeetType(a, b):
                return self.binary("&&", a, b)
            case JoinType(a, b):
                return self.binary("||", a, b)
            case ListType(element):
                return _cat("list(", self.type(element), ")")
            case Top():
                return [self.top]
            case Bottom():
                return [self.bottom]
            case BasicType() | PType() | Var():
                return [leaf_text(t, self.names)]
            case _:
                assert_never(t)

    def binary(self, op: str, a: Type, b: Type) -> _Lines:
        return _cat("(", self.operand(a), f" {self.arrows[op]} ", self.operand(b), ")")


class _Box(_Style):
    arrows: ClassVar[Mapping[str, str]] = {"->": "→", "||": "∨", "&&": "∧", "++": "++", "@": "@"}
    top, bottom = "⊤", "⊥"

    def record(self, rows: list[_Lines]) -> _Lines:
        if not rows:
            return ["[ ]"]
        body = [line for row in rows for line in row]
        width = max(len(line) for line in body)
        if len(body) == 1:
            return [f"[ {body[0]} ]"]
        out = []
        for i, line in enumerate(body):
            if i == 0:
                left, right = "⎡", "⎤"
            elif i == len(body) - 1:
                left, right = "⎣", "⎦"
            else:
                left, right = "⎢", "⎥"
            out.append(f"{left} {line.ljust(width)} {right}")
        return out

    def lam(self, var: str, domain: _Lines | None, body: _Lines) -> _Lines:
        if domain is None:
            return _side(f"λ{var} . ", body)
        return _side(f"λ{var} : ", domain, " . ", body)

    def binary(self, op: str, a: Type, b: Type) -> _Lines:
        return _side("(", self.operand(a), f" {self.arrows[op]} ", self.operand(b), ")")

    def field(self, f: Field, width: int) -> _Lines:
        label = f.label.ljust(width)
        match f.type:
            case PType(pred, args):
                args_text = ", ".join(term_text(a, self.names) for a in args)
                return [f"{label} : {functor_text(pred)}({args_text})"]
            case _:
                return super().field(f, width)


def to_readable(t: Type) -> str:
    """The readable notation of ``t``: one field per line, labels aligned.

    Law (``test_readable_round_trip``): ``parse(to_readable(T)) == T`` for every type ``T``.

    >>> from ttr.parse import parse
    >>> print(to_readable(parse("R^(R ++ [head==R.head : e|p==red(head) : t])")))
    R^(R ++ [ head = R.head : e
              p    : red(head) ])
    >>> print(to_pretty(parse("R^(R ++ [head==R.head : e|p==red(head) : t])")))
    λR . (R ++ ⎡ head = R.head : e ⎤)
               ⎣ p    : red(head)  ⎦
    """
    return "\n".join(_Style(Names(t)).type(t))


def to_pretty(t: Type | Record) -> str:
    """``t`` with record types drawn as boxes (``⎡ ⎤``), lambdas as ``λR . body``, meet and
    join as ``∧`` and ``∨``; a record as a box of ``label = value`` rows. For display;
    :func:`to_readable` is the form that parses.

    >>> from ttr.parse import parse
    >>> print(to_pretty(parse("[x==o1 : e|p2==red(x) : t]")))
    ⎡ x  = o1 : e ⎤
    ⎣ p2 : red(x) ⎦
    >>> print(to_pretty(Record.of(x="o1", p2="e1", r=Record.of(y="o2"))))
    ⎡ x  = o1         ⎤
    ⎢ p2 = e1         ⎥
    ⎣ r  = [ y = o2 ] ⎦
    """
    if isinstance(t, Record):
        return "\n".join(_record_box(t))
    return "\n".join(_Box(Names(t)).type(t))


def _record_box(r: Record) -> _Lines:
    width = max((len(label) for label in r.labels), default=0)
    rows = [_cat(label.ljust(width), " = ", _value_box(v)) for label, v in r.fields]
    return _Box.record(_Box.__new__(_Box), rows)


def _value_box(v: Value) -> _Lines:
    if isinstance(v, Record):
        return _record_box(v)
    if isinstance(v, tuple):
        return [str(v) if not v else "(" + ", ".join(str(x) for x in v) + ")"]
    return [str(v)]
