r"""LaTeX for types and records, in the seed paper's own macros (``\ttrnode``, as its
``dsttr`` package).

A record type is ``\ttrnode{}{label & type\\ ...}``; a manifest field ``x==o1 : e`` is
written ``x_{=o1} & e`` and a ptype field ``p2==red(x) : t`` as ``p2 & red(x)``, as in the
paper. Names of more than one letter (predicates, labels, constants, basic types) are set
as words, ``\mathit{red}``, not as products of italic letters:

>>> from ttr.parse import parse
>>> print(to_latex(parse("[x==o1 : e|p2==red(x) : t]")))
\ttrnode{}{x_{=\mathit{o1}} & e\\ \mathit{p2} & \mathit{red}(x)}
>>> print(to_latex(parse("R^(R ++ [p==red(R.head) : t])")))
\lambda R.\,(R \mathbin{+\!\!+} \ttrnode{}{p & \mathit{red}(R.\mathit{head})})

With ``macros=False`` record types are plain ``array`` s in brackets, which MathJax (and so
Jupyter, through ``_repr_latex_``) renders without the paper's style file:

>>> print(to_latex(parse("[x : e|p==man(x) : t]"), macros=False))
\left[\begin{array}{@{}l@{\ :\ }l@{}} x & e\\ p & \mathit{man}(x)\end{array}\right]

A record is an array of ``label = value`` rows:

>>> from ttr.records import Record
>>> print(to_latex(Record.of(x="o1", r=Record.of(y="o2"))))
\left[\begin{array}{@{}l@{\ =\ }l@{}} x & \mathit{o1}\\ r & \left[\begin{array}{@{}l@{\ =\ }l@{}} y & \mathit{o2}\end{array}\right]\end{array}\right]

:data:`TTRNODE_DEFINITION` is a stand-in definition of ``\ttrnode`` for documents that do
not load the paper's ``dsttr.sty``.
"""

from __future__ import annotations

from typing import assert_never

from ttr.records import Proof, Record, Value
from ttr.types import (
    Application,
    Apply,
    BasicType,
    Bottom,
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
    Top,
    Type,
    Var,
)

__all__ = ["TTRNODE_DEFINITION", "to_latex"]

TTRNODE_DEFINITION = (
    r"\providecommand{\ttrnode}[2]{#1\left[\begin{array}{@{}l@{\ :\ }l@{}}#2\end{array}\right]}"
)

_SPECIAL = {
    "\\": r"\textbackslash{}",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "#": r"\#",
    "$": r"\$",
    "%": r"\%",
    "&": r"\&",
    "^": r"\^{}",
    "~": r"\~{}",
    " ": r"\ ",
}


def _name(name: str) -> str:
    r"""A name as a word: one letter as it is (italic), longer names in ``\mathit``."""
    escaped = "".join(_SPECIAL.get(ch, ch) for ch in name)
    return escaped if len(name) <= 1 else f"\\mathit{{{escaped}}}"


def _term(t: Term) -> str:
    match t:
        case Const(name):
            return _name(name)
        case Path(labels):
            return ".".join(_name(x) for x in labels)
        case Apply(functor, args):
            return f"{_name(functor)}({', '.join(_term(a) for a in args)})"
        case _:
            assert_never(t)


def _binary(op: str, a: Type, b: Type, macros: bool) -> str:
    return f"({_type(a, macros)} {op} {_type(b, macros)})"


def _field(f: Field, macros: bool) -> str:
    label = _name(f.label)
    match f.type:
        case Singleton(base, value):
            return f"{label}_{{={_term(value)}}} & {_type(base, macros)}"
        case _:
            return f"{label} & {_type(f.type, macros)}"


def _type(t: Type, macros: bool) -> str:
    match t:
        case BasicType(name):
            return _name(name)
        case PType(pred, args):
            return f"{_name(pred)}({', '.join(_term(a) for a in args)})"
        case Singleton(base, value):
            return f"{{{_type(base, macros)}}}_{{{_term(value)}}}"
        case RecordType():
            body = "\\\\ ".join(_field(f, macros) for f in t.fields)
            if macros:
                return f"\\ttrnode{{}}{{{body}}}"
            return (
                r"\left[\begin{array}{@{}l@{\ :\ }l@{}}"
                + (f" {body}" if body else r"\ ")
                + r"\end{array}\right]"
            )
        case FunctionType(domain, codomain):
            return _binary(r"\rightarrow", domain, codomain, macros)
        case Lambda(var, domain, body):
            head = _name(var) if domain is None else f"{_name(var)}{{:}}{_type(domain, macros)}"
            return f"\\lambda {head}.\\,{_type(body, macros)}"
        case Var(name):
            return _name(name)
        case MergeType(left, right):
            return _binary(r"\mathbin{+\!\!+}", left, right, macros)
        case Application(functor, argument):
            return f"{_type(functor, macros)}({_type(argument, macros)})"
        case ListType(element):
            return f"\\mathit{{list}}({_type(element, macros)})"
        case MeetType(left, right):
            return _binary(r"\wedge", left, right, macros)
        case JoinType(left, right):
            return _binary(r"\vee", left, right, macros)
        case Top():
            return r"\top"
        case Bottom():
            return r"\bot"
        case _:
            assert_never(t)


_RECORD_OPEN = r"\left[\begin{array}{@{}l@{\ =\ }l@{}}"
_RECORD_CLOSE = r"\end{array}\right]"


def _value(v: Value) -> str:
    if isinstance(v, Record):
        rows = "\\\\ ".join(f"{_name(label)} & {_value(x)}" for label, x in v.fields)
        return _RECORD_OPEN + (f" {rows}" if rows else r"\ ") + _RECORD_CLOSE
    if isinstance(v, tuple):
        return "(" + ", ".join(_value(x) for x in v) + ")"
    if isinstance(v, Proof):
        return f"{_name(v.pred)}({', '.join(_value(x) for x in v.args)})"
    return _name(str(v))


def to_latex(value: Type | Term | Field | Record, macros: bool = True) -> str:
    r"""LaTeX (math mode) for a type, a term, a field or a record.

    ``macros=True`` uses the paper's ``\ttrnode{}{...}`` for record types; ``False`` spells
    them out as bracketed arrays. Nested record types nest:

    >>> from ttr.parse import parse
    >>> print(to_latex(parse("[r : [x : e]|p==big(r.x) : t]")))
    \ttrnode{}{r & \ttrnode{}{x & e}\\ p & \mathit{big}(r.x)}
    >>> print(to_latex(parse("[]")))
    \ttrnode{}{}
    """
    if isinstance(value, Record):
        return _value(value)
    if isinstance(value, Field):
        return _field(value, macros)
    if isinstance(value, (Const, Path, Apply)):
        return _term(value)
    return _type(value, macros)
